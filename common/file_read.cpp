#include "common/file_read.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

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

}  // namespace

Status ReadFileBytes(const std::string& path, std::string* bytes) {
  Status status;
  size_t size = 0;
  const int fd = OpenRegularFile(path, &size, &status);
  if (fd < 0) return status;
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

std::string LowerExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace cadinspect
