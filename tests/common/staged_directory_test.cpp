#include "common/staged_directory.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// What is in a directory besides the given names: leftovers (staging directories, lock files).
std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(StagedDirectory, CommitMovesAWholeNewDirectoryIntoPlace) {
  const std::string parent = testing::MakeTempDir();
  std::unique_ptr<StagedDirectory> staged;
  ASSERT_TRUE(StagedDirectory::Open(parent + "/result/", &staged).ok());
  ASSERT_TRUE(WriteFileAtomically(staged->path() + "/faces.csv", "f").ok());
  ASSERT_TRUE(WriteFileAtomically(staged->path() + "/result.json", "{}").ok());
  EXPECT_FALSE(fs::exists(parent + "/result")) << "nothing is visible before the commit";
  ASSERT_TRUE(staged->Commit({"result.json"}).ok());
  staged.reset();
  EXPECT_EQ(Entries(parent), std::vector<std::string>{"result"});
  EXPECT_EQ(Entries(parent + "/result"), (std::vector<std::string>{"faces.csv", "result.json"}));
}

TEST(StagedDirectory, AFailedRunLeavesNothing) {
  const std::string parent = testing::MakeTempDir();
  {
    std::unique_ptr<StagedDirectory> staged;
    ASSERT_TRUE(StagedDirectory::Open(parent + "/result", &staged).ok());
    ASSERT_TRUE(WriteFileAtomically(staged->path() + "/faces.csv", "half of it").ok());
  }  // no Commit: the run failed
  EXPECT_TRUE(Entries(parent).empty());
}

TEST(StagedDirectory, AnExistingDirectoryKeepsOtherFilesAndGetsTheNewOnes) {
  const std::string parent = testing::MakeTempDir();
  fs::create_directories(parent + "/result");
  std::ofstream(parent + "/result/faces.csv") << "old";
  std::ofstream(parent + "/result/notes.txt") << "mine";
  std::unique_ptr<StagedDirectory> staged;
  ASSERT_TRUE(StagedDirectory::Open(parent + "/result", &staged).ok());
  ASSERT_TRUE(WriteFileAtomically(staged->path() + "/faces.csv", "new").ok());
  ASSERT_TRUE(staged->Commit().ok());
  staged.reset();
  EXPECT_EQ(testing::ReadFile(parent + "/result/faces.csv"), "new");
  EXPECT_EQ(testing::ReadFile(parent + "/result/notes.txt"), "mine");
  EXPECT_EQ(Entries(parent), std::vector<std::string>{"result"});
}

TEST(StagedDirectory, ADirectoryWhereAFileGoesReplacesNothing) {
  const std::string parent = testing::MakeTempDir();
  fs::create_directories(parent + "/result/result.json");
  std::ofstream(parent + "/result/faces.csv") << "old";
  std::unique_ptr<StagedDirectory> staged;
  ASSERT_TRUE(StagedDirectory::Open(parent + "/result", &staged).ok());
  ASSERT_TRUE(WriteFileAtomically(staged->path() + "/faces.csv", "new").ok());
  ASSERT_TRUE(WriteFileAtomically(staged->path() + "/result.json", "{}").ok());
  const Status status = staged->Commit({"result.json"});
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr("result.json: is a directory"));
  EXPECT_EQ(testing::ReadFile(parent + "/result/faces.csv"), "old");
}

TEST(StagedDirectory, ASecondWriterIsRefusedUntilTheFirstIsDone) {
  const std::string dir = testing::MakeTempDir() + "/result";
  std::unique_ptr<StagedDirectory> first, second;
  ASSERT_TRUE(StagedDirectory::Open(dir, &first).ok());
  const Status refused = StagedDirectory::Open(dir, &second);
  EXPECT_EQ(refused.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.message(), HasSubstr(dir + ": another run (process " + std::to_string(::getpid()) + ")"));
  EXPECT_EQ(second, nullptr);
  ASSERT_TRUE(first->Commit().ok());
  first.reset();
  EXPECT_TRUE(StagedDirectory::Open(dir, &second).ok());
}

TEST(StagedDirectory, StagingLeftByACrashedRunIsRemoved) {
  const std::string parent = testing::MakeTempDir();
  fs::create_directories(parent + "/.result.tmp-999999");
  std::ofstream(parent + "/.result.tmp-999999/points.csv") << "half";
  std::unique_ptr<StagedDirectory> staged;
  ASSERT_TRUE(StagedDirectory::Open(parent + "/result", &staged).ok());
  EXPECT_FALSE(fs::exists(parent + "/.result.tmp-999999"));
}

TEST(StagedDirectory, AFileInTheWayIsInvalidInput) {
  const std::string parent = testing::MakeTempDir();
  std::ofstream(parent + "/result") << "a file";
  std::unique_ptr<StagedDirectory> staged;
  EXPECT_EQ(StagedDirectory::Open(parent + "/result", &staged).code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace cadinspect
