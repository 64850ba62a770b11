// `cadinspect inspect` through the real binary on the demo part: exit codes, outputs,
// byte-determinism, and tolerance-spec errors that stop everything before it runs.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A folder of our own: testing::RunCommand empties MakeTempDir()'s folder on every call, not
// its "_own" sibling.
std::string OutputDir() {
  const std::string dir = testing::MakeTempDir() + "_own";
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Demo(const std::string& name) { return testing::FixturePath("demo/" + name); }

testing::CommandResult Inspect(const std::string& scan, const std::string& tolerances, const std::string& out,
                               const std::string& extra = "") {
  return testing::RunCommand("SOURCE_DATE_EPOCH=1765530000 " + testing::CadinspectBinary() + " inspect --cad " +
                             Demo("demo_part.igs") + " --scan " + scan + " --tolerances " + tolerances + " --out " +
                             out + " " + extra);
}

TEST(InspectCommand, NominalDemoScanPassesWithDeterministicFiles) {
  if (!fs::exists(Demo("scan_nominal.ply"))) GTEST_SKIP() << "fixtures/demo/regenerate.sh has not been run";
  const std::string dir = OutputDir();
  const auto a = Inspect(Demo("scan_nominal.ply"), Demo("tolerances.yaml"), dir + "/a");
  ASSERT_EQ(a.exit_code, 0) << a.out << a.err;
  EXPECT_THAT(a.out, HasSubstr("verdict: PASS"));
  EXPECT_THAT(a.out, HasSubstr("face  name"));  // the per-face table
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(dir + "/a/result.json"));
  EXPECT_EQ(j.at("verdict"), "PASS");
  EXPECT_EQ(j.at("exit_code"), 0);
  EXPECT_EQ(j.at("inputs").at("date_utc"), "2025-12-12T09:00:00Z");  // from SOURCE_DATE_EPOCH
  EXPECT_EQ(j.at("faces").size(), 19u);
  EXPECT_TRUE(j.at("registration").at("reliable").get<bool>());
  const auto b = Inspect(Demo("scan_nominal.ply"), Demo("tolerances.yaml"), dir + "/b");
  ASSERT_EQ(b.exit_code, 0);
  for (const char* name : {"result.json", "faces.csv", "points.csv"}) {
    EXPECT_EQ(testing::ReadFile(dir + "/a/" + name), testing::ReadFile(dir + "/b/" + name)) << name;
  }
}

TEST(InspectCommand, BadToleranceFileRunsNothing) {
  const std::string dir = OutputDir();
  struct Case {
    const char* yaml;
    const char* message;
  } cases[] = {
      {"default: {lower: -0.1, uper: 0.1}\n", "unknown key 'default.uper'"},
      {"default: {lower: 0.2, upper: 0.1}\n", "lower = 0.2 mm must be < upper = 0.1 mm"},
      {"faces:\n  - id: 42\n    lower: -0.05\n", "no face with id 42 (the model has faces 1..19)"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string tol = dir + "/tol" + std::to_string(k++) + ".yaml";
    std::ofstream(tol) << c.yaml;
    const auto r = Inspect(dir + "/no_scan_needed.ply", tol, dir + "/out");
    EXPECT_EQ(r.exit_code, 2) << c.yaml << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_THAT(r.err, HasSubstr(tol));
    EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing may be written";
  }
}

TEST(InspectCommand, UsageAndInputErrors) {
  const std::string dir = OutputDir();
  auto r = testing::RunCommand(testing::CadinspectBinary() + " inspect --cad x.igs");
  EXPECT_EQ(r.exit_code, 2);
  r = Inspect(dir + "/missing.ply", Demo("tolerances.yaml"), dir + "/out");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("missing.ply"));
  r = Inspect(Demo("scan_nominal.ply"), Demo("tolerances.yaml"), dir + "/out", "--report pdf,html");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("pdf, csv, json or qif"));
  r = Inspect(Demo("scan_nominal.ply"), dir + "/none.yaml", dir + "/out");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("none.yaml"));
}

// A tolerance name in Latin-1 (not UTF-8) still gives a complete result: result.json carries
// U+FFFD for the byte JSON cannot hold, and says so.
TEST(InspectCommand, TextThatIsNotUtf8StillGivesAResult) {
  if (!fs::exists(Demo("scan_nominal.ply"))) GTEST_SKIP() << "fixtures/demo/regenerate.sh has not been run";
  const std::string dir = OutputDir();
  std::string yaml = testing::ReadFile(Demo("tolerances.yaml"));
  const size_t name = yaml.find("name: \"demo part rev A\"");
  ASSERT_NE(name, std::string::npos);
  yaml.replace(name, 23, "name: \"pi\xe8" "ce rev B\"");
  std::ofstream(dir + "/tol.yaml", std::ios::binary) << yaml;
  const auto r = Inspect(Demo("scan_nominal.ply"), dir + "/tol.yaml", dir + "/out", "--report csv,json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("not UTF-8"));
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(dir + "/out/result.json"));
  EXPECT_EQ(j.at("inputs").at("spec_name"), "pi\xef\xbf\xbd" "ce rev B");
}

// A write that fails half way (here the file-size limit of the process, as a full disk would)
// leaves no result file at all: the files are staged and moved into --out only when complete.
TEST(InspectCommand, AFailedWriteLeavesNoResultFiles) {
  if (!fs::exists(Demo("scan_nominal.ply"))) GTEST_SKIP() << "fixtures/demo/regenerate.sh has not been run";
  const std::string dir = OutputDir();
  // SIGXFSZ ignored, so that a write beyond 64 KiB fails with EFBIG instead of killing the process.
  const auto r = testing::RunCommand("trap '' XFSZ; ulimit -f 64; SOURCE_DATE_EPOCH=1765530000 " +
                                     testing::CadinspectBinary() + " inspect --cad " + Demo("demo_part.igs") +
                                     " --scan " + Demo("scan_nominal.ply") + " --tolerances " + Demo("tolerances.yaml") +
                                     " --out " + dir + "/out --report csv,json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr(".csv"));
  EXPECT_FALSE(fs::exists(dir + "/out"));
  for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST(InspectCommand, ASecondRunIntoTheSameOutIsRefused) {
  const std::string dir = OutputDir();
  // The first run holds the lock of --out (as StagedDirectory does): flock(1) keeps it while
  // the second run starts.
  const std::string lock = dir + "/.out.lock";
  const auto r = testing::RunCommand("flock " + lock + " sh -c '" + testing::CadinspectBinary() + " inspect --cad " +
                                     Demo("demo_part.igs") + " --scan " + Demo("scan_nominal.ply") + " --tolerances " +
                                     Demo("tolerances.yaml") + " --out " + dir + "/out'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(dir + "/out: another run"));
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
}  // namespace cadinspect
