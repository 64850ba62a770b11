#pragma once
// Writing output files so that a failure never leaves a half-written file under the final name.

#include <fstream>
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

}  // namespace cadinspect
