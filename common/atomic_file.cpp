#include "common/atomic_file.h"

#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <future>
#include <vector>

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

bool ParallelRowsOptions::Check(std::string* error) const {
  std::string message;
  if (block_rows < 1) message = "ParallelRowsOptions::block_rows = 0, must be >= 1";
  else if (blocks_per_round < 1) message = "ParallelRowsOptions::blocks_per_round = 0, must be >= 1";
  if (message.empty()) return true;
  if (error) *error = message;
  return false;
}

Status WriteRowsInParallel(std::ostream& stream, size_t rows, const ParallelRowsOptions& options,
                           const std::function<void(size_t first, size_t last)>& prepare,
                           const std::function<void(size_t first, size_t last, std::string* text)>& format) {
  std::string error;
  if (!options.Check(&error)) return Status::InvalidArgument(error);
  const size_t block = options.block_rows, round_rows = block * options.blocks_per_round;
  // Two sets of block texts: one being written while the other is formatted. Declared before
  // the future, whose destructor waits for the write, so they outlive it.
  std::vector<std::string> texts[2] = {std::vector<std::string>(options.blocks_per_round),
                                       std::vector<std::string>(options.blocks_per_round)};
  std::future<void> writing;
  int set = 0;
  for (size_t first = 0; first < rows; first += round_rows, set = 1 - set) {
    const size_t last = std::min(rows, first + round_rows), count = (last - first + block - 1) / block;
    if (prepare) prepare(first, last);
    std::vector<std::string>& blocks = texts[set];
    tbb::parallel_for(size_t{0}, count, [&](size_t b) {
      blocks[b].clear();
      const size_t lo = first + b * block;
      format(lo, std::min(last, lo + block), &blocks[b]);
    });
    if (writing.valid()) writing.get();  // the previous round is out: keep the order
    writing = std::async(std::launch::async, [&stream, &blocks, count] {
      for (size_t b = 0; b < count; ++b) stream.write(blocks[b].data(), static_cast<std::streamsize>(blocks[b].size()));
    });
  }
  if (writing.valid()) writing.get();
  return Status::Ok();
}

}  // namespace cadinspect
