#include "common/staged_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace cadinspect {
namespace {

namespace fs = std::filesystem;

// The pid a lock file names, or "" when it names none.
std::string LockHolder(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  std::string text(buf, n > 0 ? static_cast<size_t>(n) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

Status StagedDirectory::Open(const std::string& dir, std::unique_ptr<StagedDirectory>* out) {
  out->reset();
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec).lexically_normal();
  if (ec) return Status::InvalidInput(dir + ": not a usable directory name: " + ec.message());
  if (target.filename().empty()) target = target.parent_path();  // "result/" -> "result"
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    return Status::InvalidInput(dir + ": exists and is not a directory");
  }
  const fs::path parent = target.parent_path();
  const std::string name = target.filename().string();
  fs::create_directories(parent, ec);
  if (ec) return Status::InvalidInput(parent.string() + ": cannot create the directory: " + ec.message());

  std::unique_ptr<StagedDirectory> staged(new StagedDirectory());
  staged->dir_ = target.string();
  staged->lock_path_ = (parent / ("." + name + ".lock")).string();
  // Lock, then make sure the file locked is still the one under that name: a writer that
  // finished removes it, and a file removed after we opened it locks nothing.
  for (int attempt = 0; attempt < 8 && staged->lock_fd_ < 0; ++attempt) {
    const int fd = ::open(staged->lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      return Status::InvalidInput(staged->lock_path_ + ": cannot create the lock file of " + dir + ": " + std::strerror(errno));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = LockHolder(fd);
      ::close(fd);
      if (error == EWOULDBLOCK) {
        return Status::InvalidArgument(dir + ": another run" + (holder.empty() ? "" : " (process " + holder + ")") +
                                       " is writing into this directory; wait for it to finish or choose another --out");
      }
      return Status::InvalidInput(staged->lock_path_ + ": cannot lock: " + std::strerror(error));
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(staged->lock_path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      staged->lock_fd_ = fd;
    } else {
      ::close(fd);
    }
  }
  if (staged->lock_fd_ < 0) return Status::InvalidInput(staged->lock_path_ + ": cannot lock (the file keeps changing)");
  // The pid only serves the message of a second writer; the lock holds without it.
  const std::string pid = std::to_string(::getpid()) + "\n";
  const bool noted = ::ftruncate(staged->lock_fd_, 0) == 0 &&
                     ::pwrite(staged->lock_fd_, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
  (void)noted;
  // With the lock held no other writer exists: staging directories left by crashed runs can go.
  const std::string prefix = "." + name + ".tmp-";
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string entry_name = entry.path().filename().string();
    if (entry_name.rfind(prefix, 0) == 0) fs::remove_all(entry.path(), ec);
  }
  staged->staging_ = (parent / (prefix + std::to_string(::getpid()))).string();
  if (!fs::create_directory(staged->staging_, ec) || ec) {
    return Status::InvalidInput(staged->staging_ + ": cannot create the staging directory for " + dir +
                                (ec ? ": " + ec.message() : std::string()));
  }
  *out = std::move(staged);
  return Status::Ok();
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ec);
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());  // before the unlock: a waiting writer then sees a new file
    ::close(lock_fd_);
  }
}

Status StagedDirectory::Commit(const std::vector<std::string>& last) {
  std::error_code ec;
  if (committed_) return Status::Internal(dir_ + ": committed twice");
  const bool fresh = !fs::exists(dir_, ec) || fs::is_empty(dir_, ec);
  if (fresh) {
    // One rename: the directory appears complete or not at all (an empty one is replaced).
    if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
      return Status::InvalidInput(dir_ + ": cannot move the results into place: " + std::strerror(errno));
    }
  } else {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(staging_, ec)) names.push_back(entry.path().filename().string());
    if (ec) return Status::InvalidInput(staging_ + ": cannot list the staged results: " + ec.message());
    for (const std::string& n : names) {
      if (fs::is_directory(fs::path(dir_) / n, ec)) {
        return Status::InvalidInput(dir_ + "/" + n + ": is a directory, where a result file goes; nothing was replaced");
      }
    }
    std::sort(names.begin(), names.end());
    auto is_last = [&](const std::string& n) { return std::find(last.begin(), last.end(), n) != last.end(); };
    std::stable_partition(names.begin(), names.end(), [&](const std::string& n) { return !is_last(n); });
    for (const std::string& n : names) {
      const std::string from = staging_ + "/" + n, to = dir_ + "/" + n;
      if (::rename(from.c_str(), to.c_str()) != 0) {
        return Status::InvalidInput(to + ": cannot move the result into place: " + std::strerror(errno));
      }
    }
    fs::remove(staging_, ec);
  }
  committed_ = true;
  return Status::Ok();
}

}  // namespace cadinspect
