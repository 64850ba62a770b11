#include "common/file_parse.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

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

TEST(ParseDouble, AcceptsFromCharsFormsAndLeadingPlus) {
  double v = 0;
  EXPECT_TRUE(ParseDoubleToken("+1.5e+002", &v));
  EXPECT_EQ(v, 150.0);
  EXPECT_TRUE(ParseDoubleToken("-0.125", &v));
  EXPECT_EQ(v, -0.125);
  EXPECT_TRUE(ParseDoubleToken("nan", &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(ParseDoubleToken("-inf", &v));
  EXPECT_EQ(v, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(ParseDoubleToken("abc", &v));
  EXPECT_FALSE(ParseDoubleToken("1.0x", &v));
  EXPECT_FALSE(ParseDoubleToken("+-1", &v));
  EXPECT_FALSE(ParseDoubleToken("1e400", &v));  // out of the range of double: an error, not inf
  EXPECT_FALSE(ParseDoubleToken("", &v));
  size_t pos = 0;
  EXPECT_TRUE(ParseDouble("12.5 7", &pos, &v));
  EXPECT_EQ(pos, 4u);
}

TEST(ParseDouble, ShortestTextRoundTripsExactly) {
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 10000; ++i) {
    const double x = rng.Normal(0.0, 1e3) * std::pow(10.0, rng.Uniform(-10, 10));
    std::string text;
    AppendDouble(&text, x);
    double back = 0.0;
    ASSERT_TRUE(ParseDoubleToken(text, &back)) << text;
    ASSERT_EQ(back, x) << text;  // to_chars shortest form is exact by definition
  }
  std::string text;
  AppendDouble(&text, std::nan(""));
  EXPECT_EQ(text, "nan");
}

TEST(Lines, CrLfLfAndLoneCrEndLines) {
  const std::string_view text = "a b\r\nc\nd\re";
  size_t pos = 0;
  EXPECT_EQ(NextLine(text, &pos), "a b");
  EXPECT_EQ(NextLine(text, &pos), "c");
  EXPECT_EQ(NextLine(text, &pos), "d");
  EXPECT_EQ(NextLine(text, &pos), "e");
  EXPECT_EQ(pos, text.size());
  EXPECT_EQ(LineNumberAt(text, 0), 1u);
  EXPECT_EQ(LineNumberAt(text, 5), 2u);
  EXPECT_EQ(LineNumberAt(text, 7), 3u);
  EXPECT_TRUE(AtLineEnd("  \r\n", 0));
  EXPECT_FALSE(AtLineEnd("  x", 0));
  EXPECT_EQ(Trim(" \tx y\r\n"), "x y");
}

TEST(Errors, NameFileAndLineOrByte) {
  const std::string_view text = "one\ntwo\nthree";
  const Status at_line = ErrorAtLine("f.xyz", text, 9, "bad");
  EXPECT_EQ(at_line.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(at_line.message(), "f.xyz: line 3: bad");
  EXPECT_EQ(ErrorAtByte("f.ply", 1024, "short").message(), "f.ply: byte 1024: short");
  EXPECT_EQ(DescribeTokenAt("x 1.2.3 y", 2), "'1.2.3'");
  EXPECT_EQ(DescribeTokenAt("x", 1), "end of file");
  EXPECT_EQ(DescribeTokenAt("x\n", 1), "end of line");
}

TEST(Extension, LowerCaseWithoutDot) {
  EXPECT_EQ(LowerExtension("/a.b/scan.PLY"), "ply");
  EXPECT_EQ(LowerExtension("/a.b/scan"), "");
  EXPECT_EQ(LowerExtension("mesh.stl"), "stl");
}

TEST(Scalars, StoreLoadRoundTripInBothByteOrders) {
  const ScalarType types[] = {ScalarType::kInt8, ScalarType::kUint8, ScalarType::kInt16, ScalarType::kUint16,
                              ScalarType::kInt32, ScalarType::kUint32, ScalarType::kFloat32, ScalarType::kFloat64};
  const double value = 100.0;  // representable by every type
  for (ScalarType t : types) {
    for (bool swap : {false, true}) {
      char buffer[8] = {};
      StoreScalar(buffer, t, value, swap);
      EXPECT_EQ(LoadScalar(buffer, t, swap), value);
    }
  }
  char buffer[4];
  StoreScalar(buffer, ScalarType::kUint32, 1.0, true);  // big endian 1 = 00 00 00 01
  EXPECT_EQ(buffer[3], 1);
  EXPECT_EQ(buffer[0], 0);
  StoreScalar(buffer, ScalarType::kUint8, 300.0, false);  // saturates, never wraps
  EXPECT_EQ(LoadScalar(buffer, ScalarType::kUint8, false), 255.0);
}

TEST(DecodeBinaryColumns, MatchesPerRecordDecodeAcrossBlocks) {
  // 20000 records span several 8192-record blocks, so the parallel split is exercised.
  const size_t n = 20000;
  const size_t stride = 4 + 8 + 2;  // float, double, short
  std::string data(n * stride, '\0');
  for (size_t i = 0; i < n; ++i) {
    StoreScalar(&data[i * stride], ScalarType::kFloat32, 0.5 * static_cast<double>(i), true);
    StoreScalar(&data[i * stride + 4], ScalarType::kFloat64, -static_cast<double>(i) / 3.0, true);
    StoreScalar(&data[i * stride + 12], ScalarType::kInt16, static_cast<double>(i % 1000) - 500, true);
  }
  std::vector<double> out(3 * n, 0.0);
  const BinaryColumn columns[] = {{0, ScalarType::kFloat32, out.data(), 3, 2.0},
                                  {4, ScalarType::kFloat64, out.data() + 1, 3, 1.0},
                                  {12, ScalarType::kInt16, out.data() + 2, 3, 1.0}};
  DecodeBinaryColumns(data.data(), n, stride, true, columns);
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(out[3 * i], static_cast<double>(i));  // 0.5 i is exact in float for i < 2^24, times scale 2
    ASSERT_EQ(out[3 * i + 1], -static_cast<double>(i) / 3.0);
    ASSERT_EQ(out[3 * i + 2], static_cast<double>(i % 1000) - 500);
  }
}

TEST(CheckedMul, DetectsOverflow) {
  uint64_t out = 0;
  EXPECT_TRUE(CheckedMul(1000000000000ull, 24, &out));
  EXPECT_EQ(out, 24000000000000ull);
  EXPECT_FALSE(CheckedMul(~0ull, 2, &out));
}

}  // namespace
}  // namespace cadinspect
