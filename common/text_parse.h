#pragma once
// Parsing plumbing of the text file readers (scans, meshes, result files): error locations
// ("file: line N" / "file: byte N"), ascii scanning (CRLF-safe, no streams) and number tokens
// through std::from_chars.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace cadinspect {

// 1-based line number of byte `offset` of text (counts '\n' before it).
size_t LineNumberAt(std::string_view text, size_t offset);
// kInvalidInput "path: line N: message", N computed from the byte offset into text.
Status ErrorAtLine(const std::string& path, std::string_view text, size_t offset,
                   const std::string& message);
// kInvalidInput "path: byte N: message" (binary data).
Status ErrorAtByte(const std::string& path, size_t offset, const std::string& message);
// The token at text[pos] quoted for a message ("'1.2.3'", at most 24 characters), or
// "end of line" / "end of file".
std::string DescribeTokenAt(std::string_view text, size_t pos);

// Ascii scanning. Blanks are spaces and tabs; a line ends at "\n" or "\r\n" (a lone '\r' is
// also accepted as a line end).
inline bool IsBlank(char c) { return c == ' ' || c == '\t'; }
inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
void SkipBlanks(std::string_view text, size_t* pos);
// Skips blanks and line ends.
void SkipWhitespace(std::string_view text, size_t* pos);
// True when only blanks remain before the end of the line (or of the text).
bool AtLineEnd(std::string_view text, size_t pos);
// The line starting at *pos without its line end; *pos moves to the start of the next line.
std::string_view NextLine(std::string_view text, size_t* pos);
// Skips whitespace, returns the next whitespace-delimited token (empty at end of text).
std::string_view NextToken(std::string_view text, size_t* pos);
inline bool StartsWith(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}
// Offset of the first byte among the first `limit` that no text file holds (NUL or a control
// character other than whitespace), or npos: tells a binary file under a text extension.
size_t FindBinaryByte(std::string_view text, size_t limit = 1 << 16);
// Line without leading/trailing whitespace.
std::string_view Trim(std::string_view text);

// Splits [begin, end) of text into at most `pieces` ranges that each start at a line start
// (just after a '\n'), for parsing line-based text in parallel. Returns the boundaries:
// front() == begin, back() == end, strictly increasing.
std::vector<size_t> SplitAtLineStarts(std::string_view text, size_t begin, size_t end, size_t pieces);

// Parses a number at text[*pos] (no blanks skipped): std::from_chars general format, plus a
// leading '+'; "nan" and "inf" are accepted (readers decide what a non-finite value means).
// On success *pos moves past the number. False for a non-numeric token or a value out of
// the range of double.
bool ParseDouble(std::string_view text, size_t* pos, double* value);
// Whole-token forms: the entire token must be the number.
bool ParseDoubleToken(std::string_view token, double* value);
bool ParseUint64Token(std::string_view token, uint64_t* value);
bool ParseInt64Token(std::string_view token, int64_t* value);
// a * b without overflow; false when it overflows.
inline bool CheckedMul(uint64_t a, uint64_t b, uint64_t* out) { return !__builtin_mul_overflow(a, b, out); }

}  // namespace cadinspect
