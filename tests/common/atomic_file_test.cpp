#include "common/atomic_file.h"

#include <filesystem>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(AtomicFile, CommitRenamesIntoPlace) {
  const std::string path = testing::MakeTempDir() + "/out.txt";
  ASSERT_TRUE(WriteFileAtomically(path, "hello").ok());
  EXPECT_EQ(testing::ReadFile(path), "hello");
  EXPECT_FALSE(std::filesystem::exists(TemporaryNameFor(path)));
}

TEST(AtomicFile, UncommittedLeavesNothing) {
  const std::string path = testing::MakeTempDir() + "/out.txt";
  {
    AtomicFile file(path);
    ASSERT_TRUE(file.is_open());
    file.stream() << "partial";
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(TemporaryNameFor(path)));
}

TEST(AtomicFile, UnwritableDirectoryReportsPath) {
  const Status s = WriteFileAtomically("/nonexistent_dir_xyz/out.txt", "x");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), ::testing::HasSubstr("/nonexistent_dir_xyz/out.txt"));
}

}  // namespace
}  // namespace cadinspect
