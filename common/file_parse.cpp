#include "common/file_parse.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace cadinspect {
namespace {

// Opens path for reading and checks it is a regular file; returns the descriptor or -1.
int OpenRegularFile(const std::string& path, size_t* size, Status* status) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    *status = Status::InvalidInput(path + ": cannot open: " + std::strerror(errno));
    return -1;
  }
  if (S_ISDIR(st.st_mode)) {
    *status = Status::InvalidInput(path + ": is a directory, not a file");
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    *status = Status::InvalidInput(path + ": not a regular file");
    return -1;
  }
  if (st.st_size == 0) {
    *status = Status::InvalidInput(path + ": empty file (0 bytes)");
    return -1;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    *status = Status::InvalidInput(path + ": cannot open: " + std::strerror(errno));
    return -1;
  }
  *size = static_cast<size_t>(st.st_size);
  return fd;
}

// Reads exactly n bytes (or until end of file) into dst; returns bytes read or -1.
ssize_t ReadFully(int fd, char* dst, size_t n) {
  size_t done = 0;
  while (done < n) {
    const ssize_t r = ::read(fd, dst + done, n - done);
    if (r < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (r == 0) break;
    done += static_cast<size_t>(r);
  }
  return static_cast<ssize_t>(done);
}

template <typename T>
T LoadAs(const char* p, bool swap_bytes) {
  using U = std::conditional_t<sizeof(T) == 1, uint8_t,
            std::conditional_t<sizeof(T) == 2, uint16_t,
            std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  U u;
  std::memcpy(&u, p, sizeof(U));
  if (swap_bytes) {
    if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
  }
  return std::bit_cast<T>(u);
}

template <typename T>
void StoreAs(char* p, T v, bool swap_bytes) {
  using U = std::conditional_t<sizeof(T) == 1, uint8_t,
            std::conditional_t<sizeof(T) == 2, uint16_t,
            std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  U u = std::bit_cast<U>(v);
  if (swap_bytes) {
    if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
  }
  std::memcpy(p, &u, sizeof(U));
}

template <typename T>
T SaturatedRound(double v) {
  if (std::is_floating_point_v<T>) return static_cast<T>(v);
  if (!(v == v)) return T(0);
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(std::clamp(std::nearbyint(v), lo, hi));
}

// One column over records [begin, end): the switch on the type is outside the loop.
template <typename T>
void DecodeColumn(const char* data, size_t begin, size_t end, size_t stride, bool swap_bytes,
                  const BinaryColumn& c) {
  const char* p = data + begin * stride + c.offset;
  double* out = c.out + begin * c.out_stride;
  const double scale = c.scale;
  if (!swap_bytes) {
    for (size_t i = begin; i < end; ++i, p += stride, out += c.out_stride) {
      *out = static_cast<double>(LoadAs<T>(p, false)) * scale;
    }
  } else {
    for (size_t i = begin; i < end; ++i, p += stride, out += c.out_stride) {
      *out = static_cast<double>(LoadAs<T>(p, true)) * scale;
    }
  }
}

}  // namespace

Status ReadFileBytes(const std::string& path, std::string* bytes) {
  Status status;
  size_t size = 0;
  const int fd = OpenRegularFile(path, &size, &status);
  if (fd < 0) return status;
  if (bytes->capacity() < size) {  // a fresh buffer on huge pages (resize's zeroing faults it in)
    std::string fresh;
    fresh.reserve(size);
    AdviseHugePages(fresh.data(), size);
    bytes->swap(fresh);
  }
  bytes->resize(size);
  const ssize_t got = ReadFully(fd, bytes->data(), size);
  const int read_errno = errno;
  ::close(fd);
  if (got < 0) return Status::InvalidInput(path + ": read failed: " + std::strerror(read_errno));
  bytes->resize(static_cast<size_t>(got));
  if (bytes->empty()) return Status::InvalidInput(path + ": empty file (0 bytes)");
  return Status::Ok();
}

Status ReadFilePrefix(const std::string& path, size_t max_bytes, std::string* bytes,
                      size_t* file_size) {
  Status status;
  size_t size = 0;
  const int fd = OpenRegularFile(path, &size, &status);
  if (fd < 0) return status;
  bytes->resize(std::min(size, max_bytes));
  const ssize_t got = ReadFully(fd, bytes->data(), bytes->size());
  const int read_errno = errno;
  ::close(fd);
  if (got < 0) return Status::InvalidInput(path + ": read failed: " + std::strerror(read_errno));
  bytes->resize(static_cast<size_t>(got));
  *file_size = size;
  return Status::Ok();
}

MappedFile::~MappedFile() {
  if (mapped_) ::munmap(const_cast<char*>(data_), size_);
}

MappedFile::MappedFile(MappedFile&& other) noexcept { *this = std::move(other); }

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this == &other) return *this;
  if (mapped_) ::munmap(const_cast<char*>(data_), size_);
  mapped_ = other.mapped_;
  size_ = other.size_;
  buffer_ = std::move(other.buffer_);
  data_ = mapped_ ? other.data_ : buffer_.data();
  other.mapped_ = false;
  other.data_ = nullptr;
  other.size_ = 0;
  return *this;
}

Status MapFile(const std::string& path, MappedFile* file) {
  *file = MappedFile();
  Status status;
  size_t size = 0;
  const int fd = OpenRegularFile(path, &size, &status);
  if (fd < 0) return status;
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) {  // e.g. a file system without mmap: read it instead
    status = ReadFileBytes(path, &file->buffer_);
    if (!status.ok()) return status;
    file->data_ = file->buffer_.data();
    file->size_ = file->buffer_.size();
    return Status::Ok();
  }
  ::madvise(p, size, MADV_SEQUENTIAL);
  file->data_ = static_cast<const char*>(p);
  file->size_ = size;
  file->mapped_ = true;
  return Status::Ok();
}

void AdviseHugePages(void* data, size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

void TouchPagesInParallel(void* data, size_t bytes) {
  constexpr size_t kPage = 4096, kPagesPerTask = 512;  // tasks of one huge page
  if (bytes < kPage * kPagesPerTask) return;  // under a huge page: a few faults, not worth a task
  AdviseHugePages(data, bytes);
  volatile char* p = static_cast<char*>(data);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, (bytes + kPage - 1) / kPage, kPagesPerTask),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t k = range.begin(); k != range.end(); ++k) p[k * kPage] = 0;
                    });
}

std::string LowerExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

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

size_t ScalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kFloat64: return 8;
  }
  return 0;
}

double LoadScalar(const char* p, ScalarType type, bool swap_bytes) {
  switch (type) {
    case ScalarType::kInt8: return LoadAs<int8_t>(p, false);
    case ScalarType::kUint8: return LoadAs<uint8_t>(p, false);
    case ScalarType::kInt16: return LoadAs<int16_t>(p, swap_bytes);
    case ScalarType::kUint16: return LoadAs<uint16_t>(p, swap_bytes);
    case ScalarType::kInt32: return LoadAs<int32_t>(p, swap_bytes);
    case ScalarType::kUint32: return LoadAs<uint32_t>(p, swap_bytes);
    case ScalarType::kFloat32: return LoadAs<float>(p, swap_bytes);
    case ScalarType::kFloat64: return LoadAs<double>(p, swap_bytes);
  }
  return 0.0;
}

void StoreScalar(char* p, ScalarType type, double v, bool swap_bytes) {
  switch (type) {
    case ScalarType::kInt8: return StoreAs(p, SaturatedRound<int8_t>(v), false);
    case ScalarType::kUint8: return StoreAs(p, SaturatedRound<uint8_t>(v), false);
    case ScalarType::kInt16: return StoreAs(p, SaturatedRound<int16_t>(v), swap_bytes);
    case ScalarType::kUint16: return StoreAs(p, SaturatedRound<uint16_t>(v), swap_bytes);
    case ScalarType::kInt32: return StoreAs(p, SaturatedRound<int32_t>(v), swap_bytes);
    case ScalarType::kUint32: return StoreAs(p, SaturatedRound<uint32_t>(v), swap_bytes);
    case ScalarType::kFloat32: return StoreAs(p, static_cast<float>(v), swap_bytes);
    case ScalarType::kFloat64: return StoreAs(p, v, swap_bytes);
  }
}

bool HostIsLittleEndian() { return std::endian::native == std::endian::little; }

void DecodeBinaryColumns(const char* data, size_t count, size_t stride, bool swap_bytes,
                         std::span<const BinaryColumn> columns) {
  // Blocks small enough that a block's records stay in L2 while every column passes over it.
  constexpr size_t kBlock = 8192;
  const size_t blocks = (count + kBlock - 1) / kBlock;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t b = r.begin(); b != r.end(); ++b) {
      const size_t begin = b * kBlock;
      const size_t end = std::min(count, begin + kBlock);
      for (const BinaryColumn& c : columns) {
        switch (c.type) {
          case ScalarType::kInt8: DecodeColumn<int8_t>(data, begin, end, stride, false, c); break;
          case ScalarType::kUint8: DecodeColumn<uint8_t>(data, begin, end, stride, false, c); break;
          case ScalarType::kInt16: DecodeColumn<int16_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kUint16: DecodeColumn<uint16_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kInt32: DecodeColumn<int32_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kUint32: DecodeColumn<uint32_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kFloat32: DecodeColumn<float>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kFloat64: DecodeColumn<double>(data, begin, end, stride, swap_bytes, c); break;
        }
      }
    }
  });
}

}  // namespace cadinspect
