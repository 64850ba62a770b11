#pragma once
// Shared test helpers: fixture paths, the shared real-data folder, temp dirs, Eigen matchers.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>

#include "common/rng.h"

namespace cadinspect::testing {

// Absolute path of fixtures/<relative> (CADINSPECT_FIXTURE_DIR, set by CTest).
std::string FixturePath(const std::string& relative);
// Absolute path of ../shared/<relative>, or "" when the shared folder is absent (a user's
// clone): tests that need it call GTEST_SKIP() then.
std::string SharedPath(const std::string& relative);
// Path of the built cadinspect binary (CADINSPECT_BIN), for tests of the command line.
std::string CadinspectBinary();
// A directory under the system temp dir, unique per test: empty at the test's first call,
// the same directory (contents kept) at later calls in that test.
std::string MakeTempDir();
// The test RNG, reseeded with a fixed seed before every test.
Rng& TestRng();

// Runs a shell command; returns its exit code and captures stdout/stderr.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
CommandResult RunCommand(const std::string& command);

std::string ReadFile(const std::string& path);

}  // namespace cadinspect::testing

// EXPECT_THAT(a, EigenNear(b, 1e-9)): element-wise |a - b| <= tolerance.
MATCHER_P2(EigenNear, expected, tolerance, "") {
  if (arg.rows() != expected.rows() || arg.cols() != expected.cols()) return false;
  const double err = (arg - expected).cwiseAbs().maxCoeff();
  *result_listener << "max abs difference " << err;
  return err <= tolerance;
}
