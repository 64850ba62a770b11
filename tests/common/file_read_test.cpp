#include "common/file_read.h"

#include <fstream>
#include <string>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(ReadFileBytes, ReadsWholeFile) {
  const std::string path = testing::MakeTempDir() + "/a.bin";
  const std::string content("ab\0cd\r\n", 7);
  WriteBytes(path, content);
  std::string bytes;
  ASSERT_TRUE(ReadFileBytes(path, &bytes).ok());
  EXPECT_EQ(bytes, content);
  std::string prefix;
  size_t size = 0;
  ASSERT_TRUE(ReadFilePrefix(path, 3, &prefix, &size).ok());
  EXPECT_EQ(prefix, content.substr(0, 3));
  EXPECT_EQ(size, 7u);
}

TEST(ReadFileBytes, MissingDirectoryAndEmptyNameThePath) {
  const std::string dir = testing::MakeTempDir();
  std::string bytes;
  const Status missing = ReadFileBytes(dir + "/nope.ply", &bytes);
  EXPECT_EQ(missing.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(missing.message(), HasSubstr(dir + "/nope.ply"));
  const Status directory = ReadFileBytes(dir, &bytes);
  EXPECT_EQ(directory.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(directory.message(), HasSubstr("directory"));
  WriteBytes(dir + "/empty.xyz", "");
  const Status empty = ReadFileBytes(dir + "/empty.xyz", &bytes);
  EXPECT_EQ(empty.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(empty.message(), HasSubstr(dir + "/empty.xyz: empty file"));
}

TEST(Extension, LowerCaseWithoutDot) {
  EXPECT_EQ(LowerExtension("/a.b/scan.PLY"), "ply");
  EXPECT_EQ(LowerExtension("/a.b/scan"), "");
  EXPECT_EQ(LowerExtension("mesh.stl"), "stl");
}

}  // namespace
}  // namespace cadinspect
