#pragma once
// Writing output files so that a failure never leaves a half-written file under the final name.

#include <cstddef>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>

#include "common/status.h"

namespace cadinspect {

// Opens "<path>.tmp-<pid>" for writing; Commit() flushes, closes and renames it to path.
// Destroying an uncommitted AtomicFile removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path, bool binary = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // False when the temporary could not be created (message in status()).
  bool is_open() const { return stream_.is_open(); }
  std::ofstream& stream() { return stream_; }
  const std::string& temp_path() const { return temp_path_; }
  // Flushes and renames; returns an InvalidInput status naming the path on failure.
  Status Commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

// Writes text to path atomically.
Status WriteFileAtomically(const std::string& path, const std::string& contents);
// Renames an already written temporary file onto path (for writers that need a FILE* or a
// library writing to a path, e.g. libharu, OpenCV).
Status CommitTemporary(const std::string& temp_path, const std::string& path);
// "<path>.tmp-<pid>": the name to write to before CommitTemporary.
std::string TemporaryNameFor(const std::string& path);

// How WriteRowsInParallel cuts the rows.
struct ParallelRowsOptions {
  // Rows per block: one block is formatted by one thread into one string.
  size_t block_rows = 8192;
  // Blocks per round: a round's blocks are formatted concurrently, then written in order.
  size_t blocks_per_round = 8;
  bool Check(std::string* error) const;
};

// Writes rows [0, rows) to stream in row order, formatted in parallel (TBB) block by block:
// the same bytes as formatting every row in turn. Round by round, prepare(first, last) runs on
// the calling thread (e.g. computes the rows [first, last), may itself run in parallel; may be
// empty), then the round's blocks are formatted, format(first, last, &text) appending rows
// [first, last) to an empty text, then a second thread writes them while the next round is
// prepared and formatted. Memory stays at two rounds of text. Write errors show in the
// stream's state; an invalid options is reported and nothing is written.
Status WriteRowsInParallel(std::ostream& stream, size_t rows, const ParallelRowsOptions& options,
                           const std::function<void(size_t first, size_t last)>& prepare,
                           const std::function<void(size_t first, size_t last, std::string* text)>& format);

}  // namespace cadinspect
