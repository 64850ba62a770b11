// SHA-256 against the FIPS 180-4 example digests.
#include "history/file_digest.h"

#include <fstream>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(FileDigest, KnownAnswers) {
  EXPECT_EQ(Sha256OfBytes(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256OfBytes("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(FileDigest, FileEqualsBytesAcrossBufferBoundaries) {
  const std::string dir = testing::MakeTempDir();
  std::string bytes(3 * (1 << 20) + 17, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 131 % 251);
  std::ofstream(dir + "/f.bin", std::ios::binary) << bytes;
  std::string hex;
  ASSERT_TRUE(Sha256OfFile(dir + "/f.bin", &hex).ok());
  EXPECT_EQ(hex, Sha256OfBytes(bytes));
  const Status missing = Sha256OfFile(dir + "/none.bin", &hex);
  EXPECT_EQ(missing.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(missing.message(), ::testing::HasSubstr("none.bin"));
}

}  // namespace
}  // namespace cadinspect
