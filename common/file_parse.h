#pragma once
// Parsing plumbing shared by the file readers (scans, meshes): whole-file reads with clear
// errors, ascii number tokens through std::from_chars (CRLF-safe, no streams), error
// locations ("file: line N" / "file: byte N"), and fixed-stride binary records (PLY binary,
// PCD binary) decoded column by column.

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/number_format.h"  // AppendDouble, AppendFixed: the writers' side
#include "common/status.h"

namespace cadinspect {

// Reads the whole file into *bytes. kInvalidInput naming the path for a missing path, a
// directory, an unreadable file or an empty file.
Status ReadFileBytes(const std::string& path, std::string* bytes);
// Reads at most max_bytes from the start of the file (format sniffing) and its total size;
// the same errors as ReadFileBytes.
Status ReadFilePrefix(const std::string& path, size_t max_bytes, std::string* bytes,
                      size_t* file_size);

// A whole file mapped read-only into memory (mmap, pages populated up front); falls back to
// reading it into a buffer where mapping is impossible. Movable, not copyable.
class MappedFile {
 public:
  MappedFile() = default;
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view view() const { return {data_, size_}; }
  size_t size() const { return size_; }

 private:
  friend Status MapFile(const std::string& path, MappedFile* file);
  const char* data_ = nullptr;
  size_t size_ = 0;
  bool mapped_ = false;
  std::string buffer_;  // the fallback copy
};
// Maps path; the same errors as ReadFileBytes (missing, directory, unreadable, empty).
Status MapFile(const std::string& path, MappedFile* file);

// Asks the kernel to back [data, data + bytes) with transparent huge pages (Linux madvise):
// call it on a large, not yet touched allocation before filling it. Page faults on 4 KiB
// pages otherwise dominate reading a multi-million-point file. No effect elsewhere.
void AdviseHugePages(void* data, size_t bytes);
// AdviseHugePages, then the first write to every page of [data, data + bytes) from all cores
// (TBB): for a large allocation about to be filled by a serial loop (a std::vector's resize),
// whose page faults would otherwise come one at a time (0.2 s per 120 MB here). Nothing for
// less than 2 MiB (one huge page).
void TouchPagesInParallel(void* data, size_t bytes);
// Room for n elements in *v, its fresh pages first touched from all cores
// (TouchPagesInParallel); the elements already there are kept.
template <class T>
void ReservePrefaulted(std::vector<T>* v, size_t n) {
  if (v->capacity() >= n) return;
  std::vector<T> fresh;
  fresh.reserve(n);
  TouchPagesInParallel(fresh.data(), n * sizeof(T));
  fresh.insert(fresh.end(), std::make_move_iterator(v->begin()), std::make_move_iterator(v->end()));
  v->swap(fresh);
}

// Lower-case extension without the dot ("scan.PLY" -> "ply"); "" when there is none.
std::string LowerExtension(const std::string& path);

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

// Scalar types of binary point/mesh files (PLY char..double, PCD I1..F8).
enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };
size_t ScalarSize(ScalarType type);
// Reads one scalar at p (unaligned) of the given type; swap_bytes for the other endianness.
double LoadScalar(const char* p, ScalarType type, bool swap_bytes);
// Writes v as the given type at p (integers rounded to nearest and saturated).
void StoreScalar(char* p, ScalarType type, double v, bool swap_bytes);
// True when this machine stores numbers little-endian.
bool HostIsLittleEndian();

// One column of fixed-stride binary records: the scalar at byte `offset` of each record,
// multiplied by scale, goes to out[i * out_stride] for record i.
struct BinaryColumn {
  size_t offset = 0;
  ScalarType type = ScalarType::kFloat32;
  double* out = nullptr;
  size_t out_stride = 1;
  double scale = 1.0;
};
// Decodes count records of stride bytes starting at data (the caller has checked that
// count * stride bytes exist). Runs over blocks of records in parallel (TBB).
void DecodeBinaryColumns(const char* data, size_t count, size_t stride, bool swap_bytes,
                         std::span<const BinaryColumn> columns);

}  // namespace cadinspect
