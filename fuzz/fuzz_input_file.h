#pragma once
// Helpers shared by the libFuzzer targets: the readers under test take file paths, so each
// input is written to a file of this process on a memory file system first.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/logging.h"

namespace cadinspect::fuzz {

// Writes data to /dev/shm (else /tmp)/cadinspect-fuzz-<pid><extension> and returns the path.
inline std::string InputFile(const uint8_t* data, size_t size, const std::string& extension) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/cadinspect-fuzz-" + std::to_string(getpid()) + extension;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();  // the target cannot run at all: not a finding in the code under test
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

// Readers log their warnings; a fuzzer's thousands of inputs a second would drown the output.
inline int Quiet() {
  SetLogLevel(LogLevel::kOff);
  return 0;
}

}  // namespace cadinspect::fuzz
