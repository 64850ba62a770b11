#pragma once
// Writing a result directory all or nothing. Every file goes into a staging directory beside
// the final one ("<parent>/.<name>.tmp-<pid>"); only a complete set is moved into place, so a
// run that fails at any point, a full disk included, leaves no new file behind. While a writer
// holds a directory, a second one is refused (a lock file "<parent>/.<name>.lock", flock):
// two runs into one --out cannot mix their files.

#include <memory>
#include <string>
#include <vector>

#include "common/status.h"

namespace cadinspect {

class StagedDirectory {
 public:
  // Locks dir against other writers and creates an empty staging directory beside it, after
  // removing any staging directories that crashed writers left. kInvalidArgument when another
  // process holds the lock (the message names dir and that process), kInvalidInput when the
  // parent directory cannot be written or dir is not a directory.
  static Status Open(const std::string& dir, std::unique_ptr<StagedDirectory>* out);
  // An uncommitted directory removes its staging directory and the files in it.
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where the files are written (the staging directory).
  const std::string& path() const { return staging_; }
  // Moves the files into dir: the whole staging directory is renamed into place when dir is
  // missing or empty, otherwise file by file, replacing files of the same name and keeping the
  // others, the files named in `last` at the end (result.json: its presence marks a complete
  // result). Before anything moves, a name that is a directory inside dir is an error.
  Status Commit(const std::vector<std::string>& last = {});

 private:
  StagedDirectory() = default;
  std::string dir_, staging_, lock_path_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

}  // namespace cadinspect
