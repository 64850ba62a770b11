#include "common/text_parse.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

namespace cadinspect {

size_t LineNumberAt(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + static_cast<ptrdiff_t>(offset), '\n'));
}

Status ErrorAtLine(const std::string& path, std::string_view text, size_t offset,
                   const std::string& message) {
  return Status::InvalidInput(path + ": line " + std::to_string(LineNumberAt(text, offset)) +
                              ": " + message);
}

Status ErrorAtByte(const std::string& path, size_t offset, const std::string& message) {
  return Status::InvalidInput(path + ": byte " + std::to_string(offset) + ": " + message);
}

std::string DescribeTokenAt(std::string_view text, size_t pos) {
  if (pos >= text.size()) return "end of file";
  if (text[pos] == '\n' || text[pos] == '\r') return "end of line";
  size_t end = pos;
  while (end < text.size() && !IsSpace(text[end]) && end - pos < 24) ++end;
  std::string token(text.substr(pos, end - pos));
  for (char& c : token) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  return "'" + token + "'";
}

void SkipBlanks(std::string_view text, size_t* pos) {
  size_t p = *pos;
  while (p < text.size() && IsBlank(text[p])) ++p;
  *pos = p;
}

void SkipWhitespace(std::string_view text, size_t* pos) {
  size_t p = *pos;
  while (p < text.size() && IsSpace(text[p])) ++p;
  *pos = p;
}

bool AtLineEnd(std::string_view text, size_t pos) {
  SkipBlanks(text, &pos);
  return pos >= text.size() || text[pos] == '\n' || text[pos] == '\r';
}

std::string_view NextLine(std::string_view text, size_t* pos) {
  const size_t begin = std::min(*pos, text.size());
  size_t end = begin;
  while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
  size_t next = end;
  if (next < text.size() && text[next] == '\r') ++next;
  if (next < text.size() && text[next] == '\n') ++next;
  *pos = next;
  return text.substr(begin, end - begin);
}

std::string_view NextToken(std::string_view text, size_t* pos) {
  SkipWhitespace(text, pos);
  const size_t begin = *pos;
  size_t end = begin;
  while (end < text.size() && !IsSpace(text[end])) ++end;
  *pos = end;
  return text.substr(begin, end - begin);
}

size_t FindBinaryByte(std::string_view text, size_t limit) {
  for (size_t i = 0; i < std::min(text.size(), limit); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0 || (c < 0x20 && !IsSpace(static_cast<char>(c)))) return i;
  }
  return std::string_view::npos;
}

std::string_view Trim(std::string_view text) {
  size_t b = 0;
  size_t e = text.size();
  while (b < e && IsSpace(text[b])) ++b;
  while (e > b && IsSpace(text[e - 1])) --e;
  return text.substr(b, e - b);
}

std::vector<size_t> SplitAtLineStarts(std::string_view text, size_t begin, size_t end, size_t pieces) {
  std::vector<size_t> bounds = {begin};
  const size_t step = std::max<size_t>(1, (end - begin) / std::max<size_t>(1, pieces));
  for (size_t k = 1; k < pieces; ++k) {
    const size_t target = begin + k * step;
    if (target <= bounds.back() || target >= end) continue;
    const void* nl = std::memchr(text.data() + target, '\n', end - target);
    if (!nl) break;
    const size_t cut = static_cast<size_t>(static_cast<const char*>(nl) - text.data()) + 1;
    if (cut < end && cut > bounds.back()) bounds.push_back(cut);
  }
  bounds.push_back(end);
  return bounds;
}

bool ParseDouble(std::string_view text, size_t* pos, double* value) {
  const char* first = text.data() + *pos;
  const char* last = text.data() + text.size();
  if (first < last && *first == '+') {
    ++first;
    if (first == last || *first == '-' || *first == '+') return false;
  }
  const auto [ptr, ec] = std::from_chars(first, last, *value, std::chars_format::general);
  if (ec != std::errc() || ptr == first) return false;
  *pos = static_cast<size_t>(ptr - text.data());
  return true;
}

bool ParseDoubleToken(std::string_view token, double* value) {
  size_t pos = 0;
  return !token.empty() && ParseDouble(token, &pos, value) && pos == token.size();
}

bool ParseUint64Token(std::string_view token, uint64_t* value) {
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), *value);
  return !token.empty() && ec == std::errc() && ptr == token.data() + token.size();
}

bool ParseInt64Token(std::string_view token, int64_t* value) {
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), *value);
  return !token.empty() && ec == std::errc() && ptr == token.data() + token.size();
}

}  // namespace cadinspect
