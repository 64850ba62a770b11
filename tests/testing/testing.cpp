#include "tests/testing/testing.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>

namespace cadinspect::testing {

std::string FixturePath(const std::string& relative) {
  const char* dir = std::getenv("CADINSPECT_FIXTURE_DIR");
  return std::string(dir ? dir : "fixtures") + "/" + relative;
}

std::string SharedPath(const std::string& relative) {
  const char* dir = std::getenv("CADINSPECT_SHARED_DIR");
  if (!dir || !std::filesystem::is_directory(dir)) return "";
  const std::string path = std::string(dir) + "/" + relative;
  return std::filesystem::exists(path) ? path : "";
}

std::string CadinspectBinary() {
  const char* bin = std::getenv("CADINSPECT_BIN");
  return bin ? bin : "cadinspect";
}

std::string MakeTempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "cadinspect_test";
  if (info) name += std::string("_") + info->test_suite_name() + "_" + info->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const auto dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  // Emptied on the first call of a test only: later calls return the same directory intact.
  static std::set<std::string> made;
  if (made.insert(dir.string()).second) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

Rng& TestRng() {
  static Rng rng(20261212);
  return rng;
}

CommandResult RunCommand(const std::string& command) {
  // Its own directory: the test's MakeTempDir() may hold the command's inputs.
  std::string pattern = (std::filesystem::temp_directory_path() / "cadinspect_cmd_XXXXXX").string();
  const char* dir_c = mkdtemp(pattern.data());
  const std::string dir = dir_c ? dir_c : std::filesystem::temp_directory_path().string();
  const std::string out_path = dir + "/cmd_out.txt";
  const std::string err_path = dir + "/cmd_err.txt";
  const std::string full = command + " >" + out_path + " 2>" + err_path + " </dev/null";
  const int raw = std::system(full.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = ReadFile(out_path);
  r.err = ReadFile(err_path);
  if (dir_c) std::filesystem::remove_all(dir);
  return r;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cadinspect::testing
