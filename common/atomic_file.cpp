#include "common/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace cadinspect {

std::string TemporaryNameFor(const std::string& path) {
  return path + ".tmp-" + std::to_string(getpid());
}

AtomicFile::AtomicFile(std::string path, bool binary)
    : path_(std::move(path)), temp_path_(TemporaryNameFor(path_)) {
  stream_.open(temp_path_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                                  : std::ios::out | std::ios::trunc);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    if (stream_.is_open()) stream_.close();
    std::remove(temp_path_.c_str());
  }
}

Status AtomicFile::Commit() {
  if (!stream_.is_open()) return Status::InvalidInput(path_ + ": cannot create file");
  stream_.flush();
  const bool good = stream_.good();
  stream_.close();
  if (!good) {
    std::remove(temp_path_.c_str());
    committed_ = true;
    return Status::InvalidInput(path_ + ": write failed");
  }
  committed_ = true;
  return CommitTemporary(temp_path_, path_);
}

Status CommitTemporary(const std::string& temp_path, const std::string& path) {
  if (std::rename(temp_path.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_path.c_str());
    return Status::InvalidInput(path + ": cannot rename temporary file: " + why);
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicFile file(path);
  if (!file.is_open()) return Status::InvalidInput(path + ": cannot create file");
  file.stream() << contents;
  return file.Commit();
}

}  // namespace cadinspect
