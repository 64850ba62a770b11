#include "common/text_parse.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/number_format.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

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

TEST(CheckedMul, DetectsOverflow) {
  uint64_t out = 0;
  EXPECT_TRUE(CheckedMul(1000000000000ull, 24, &out));
  EXPECT_EQ(out, 24000000000000ull);
  EXPECT_FALSE(CheckedMul(~0ull, 2, &out));
}

}  // namespace
}  // namespace cadinspect
