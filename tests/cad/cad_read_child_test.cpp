#include "cad/cad_read_child.h"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

std::string DemoPart() { return testing::FixturePath("demo/demo_part.igs"); }

// An executable shell script standing in for the child, to play a crash or a hang.
std::string FakeHelper(const std::string& name, const std::string& body) {
  const std::string path = testing::MakeTempDir() + "/" + name;
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  ::chmod(path.c_str(), 0755);
  return path;
}

Status ReadWithHelper(const std::string& helper, CadModel* model, CadReadSummary* summary,
                      double base_seconds = 60.0) {
  CadReadOptions options;
  options.isolation.helper_path = helper;
  options.isolation.base_seconds = base_seconds;
  options.isolation.seconds_per_mb = 0.0;
  return ReadOcctFileIsolated(DemoPart(), OcctFormat::kIges, options, model, summary);
}

TEST(CadReadIsolationOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(CadReadIsolationOptions{}.Check(&error)) << error;
  CadReadIsolationOptions bad;
  bad.seconds_per_mb = -1.0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_THAT(error, HasSubstr("CadReadIsolationOptions::seconds_per_mb = -1"));
}

TEST(CadReadTimeLimitSeconds, ScalesWithTheFileSizeUnlessTheEnvironmentSaysOtherwise) {
  CadReadIsolationOptions isolation;
  isolation.base_seconds = 10.0;
  isolation.seconds_per_mb = 4.0;
  ::unsetenv("CADINSPECT_CAD_TIME_LIMIT");
  EXPECT_EQ(CadReadTimeLimitSeconds(isolation, 3u << 20), 22.0);
  ::setenv("CADINSPECT_CAD_TIME_LIMIT", "7.5", 1);
  EXPECT_EQ(CadReadTimeLimitSeconds(isolation, 3u << 20), 7.5);
  ::setenv("CADINSPECT_CAD_TIME_LIMIT", "soon", 1);
  EXPECT_EQ(CadReadTimeLimitSeconds(isolation, 3u << 20), 22.0);
  ::unsetenv("CADINSPECT_CAD_TIME_LIMIT");
}

// The child's model is the in-process one bit for bit (it travels in the model cache's encoding).
TEST(ReadOcctFileIsolated, TheChildGivesTheInProcessModel) {
  ASSERT_FALSE(CadReadHelperPath({}).empty()) << "CADINSPECT_CAD_READER is set by CTest";
  CadReadOptions in_process;
  in_process.isolation.child_process = false;
  CadModel a, b;
  CadReadSummary sa, sb;
  ASSERT_TRUE(ReadOcctFileIsolated(DemoPart(), OcctFormat::kIges, in_process, &a, &sa).ok());
  ASSERT_TRUE(ReadOcctFileIsolated(DemoPart(), OcctFormat::kIges, CadReadOptions{}, &b, &sb).ok());
  EXPECT_EQ(b.path, DemoPart());
  EXPECT_EQ(sa.termination, sb.termination);
  EXPECT_EQ(sa.warnings, sb.warnings);
  EXPECT_EQ(sa.num_triangles, sb.num_triangles);
  EXPECT_GT(sb.read_seconds, 0.0);
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t i = 0; i < a.faces.size(); ++i) {
    EXPECT_EQ(a.faces[i].area_mm2, b.faces[i].area_mm2);
    EXPECT_EQ(a.faces[i].trim_loops_uv, b.faces[i].trim_loops_uv);
    ASSERT_EQ(a.faces[i].surface.has_value(), b.faces[i].surface.has_value());
    if (a.faces[i].surface) EXPECT_EQ(a.faces[i].surface->control_points(), b.faces[i].surface->control_points());
  }
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.vertex_uv, b.mesh.vertex_uv);
}

TEST(ReadOcctFileIsolated, ACrashOfTheReaderIsARefusalNamingTheFile) {
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadWithHelper(FakeHelper("crash", "kill -SEGV $$"), &model, &summary);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr(DemoPart() + ": OpenCASCADE crashed (signal 11"));
  EXPECT_EQ(summary.termination, CadReadTermination::kFailed);
  EXPECT_TRUE(model.faces.empty());
}

TEST(ReadOcctFileIsolated, AChildEndingWithoutAnAnswerIsARefusal) {
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadWithHelper(FakeHelper("quits", "exit 3"), &model, &summary);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr("ended with exit code 3 without an answer"));
}

TEST(ReadOcctFileIsolated, AHangIsStoppedAtTheTimeLimit) {
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadWithHelper(FakeHelper("hangs", "exec sleep 600"), &model, &summary, /*base_seconds=*/1.0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr(DemoPart() + ": reading the IGES file did not finish within its time limit of 1 s"));
  EXPECT_EQ(summary.termination, CadReadTermination::kFailed);
}

TEST(ReadOcctFileIsolated, CancellingStopsTheChild) {
  Progress progress;
  progress.Cancel();
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadOcctFileIsolated(DemoPart(), OcctFormat::kIges, CadReadOptions{}, &model, &summary, &progress);
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  EXPECT_EQ(summary.termination, CadReadTermination::kCancelled);
}

TEST(ReadOcctFileIsolated, WithoutTheHelperTheFileIsReadInProcess) {
  CadReadOptions options;
  options.isolation.helper_path = testing::MakeTempDir() + "/no-such-helper";
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadOcctFileIsolated(DemoPart(), OcctFormat::kIges, options, &model, &summary);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_FALSE(model.faces.empty());
}

TEST(RunCadReadChild, BadArgumentsAreUsage) {
  std::vector<std::string> words = {"cadinspect-read-cad", "--fd", "x", "part.igs"};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  EXPECT_EQ(RunCadReadChild(static_cast<int>(argv.size()), argv.data()), 2);
}

}  // namespace
}  // namespace cadinspect
