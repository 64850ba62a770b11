#pragma once
// Reading whole files with clear errors: into a buffer, a prefix for format sniffing, or
// mapped into memory; the extension of a path.

#include <cstddef>
#include <string>
#include <string_view>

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

// Lower-case extension without the dot ("scan.PLY" -> "ply"); "" when there is none.
std::string LowerExtension(const std::string& path);

}  // namespace cadinspect
