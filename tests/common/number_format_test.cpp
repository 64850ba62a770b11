#include "common/number_format.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "common/text_parse.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// The text append(&text, v, n) makes, and std::to_chars'.
std::string Text(void (*append)(std::string*, double, int), double v, int n) {
  std::string text;
  append(&text, v, n);
  return text;
}
std::string ToChars(double v, std::chars_format format, int n) {
  char buffer[400];  // DBL_MAX in fixed form: 309 digits
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof(buffer), v, format, n).ptr);
}
std::string Fixed(double v, int decimals) { return Text(AppendFixed, v, decimals); }
std::string ToCharsFixed(double v, int decimals) { return ToChars(v, std::chars_format::fixed, decimals); }
std::string General(double v, int precision) { return Text(AppendGeneral, v, precision); }
std::string ToCharsGeneral(double v, int precision) { return ToChars(v, std::chars_format::general, precision); }

TEST(AppendFixed, MatchesToCharsWithinOneUnitOfTheLastDigit) {
  Rng& rng = testing::TestRng();
  int same = 0, total = 0;
  for (int decimals : {0, 3, 6, 9}) {
    for (int i = 0; i < 20000; ++i) {
      // Coordinates and deviations of a part: up to 2 m, down to micrometres, both signs.
      const double magnitude = std::pow(10.0, rng.Uniform(-6.0, 3.3));
      const double v = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * magnitude;
      const std::string ours = Fixed(v, decimals), reference = ToCharsFixed(v, decimals);
      double a = 0.0, b = 0.0;
      ASSERT_TRUE(ParseDoubleToken(ours, &a)) << ours;
      ASSERT_TRUE(ParseDoubleToken(reference, &b)) << reference;
      // v * 10^d is rounded to double before the integer rounding: at most one unit apart.
      ASSERT_LE(std::abs(a - b), std::pow(10.0, -decimals) * (1.0 + 1e-9)) << ours << " vs " << reference;
      same += ours == reference;
      ++total;
    }
  }
  // A differing last digit needs v * 10^d within ~1e-4 of a half unit: rare.
  EXPECT_GE(same, total - total / 1000);
  EXPECT_EQ(Fixed(0.5, 0), ToCharsFixed(0.5, 0));
  EXPECT_EQ(Fixed(-2.25, 6), "-2.250000");
  EXPECT_EQ(Fixed(123.456789, 6), "123.456789");
  EXPECT_EQ(Fixed(-1e-12, 6), "-0.000000");  // to_chars keeps the sign of a tiny negative
  EXPECT_EQ(Fixed(0.0, 3), "0.000");
  EXPECT_EQ(Fixed(1e12, 2), ToCharsFixed(1e12, 2));
  EXPECT_EQ(Fixed(-std::numeric_limits<double>::max(), 9), ToCharsFixed(-std::numeric_limits<double>::max(), 9));
  EXPECT_EQ(Fixed(std::numeric_limits<double>::infinity(), 6), "inf");
  EXPECT_EQ(Fixed(std::nan(""), 6), "nan");
}

TEST(AppendFixedTrimmed, DropsTrailingZerosOnly) {
  auto trimmed = [](double v, int decimals) { return Text(AppendFixedTrimmed, v, decimals); };
  EXPECT_EQ(trimmed(121.5, 9), "121.5");
  EXPECT_EQ(trimmed(-3.0, 3), "-3");
  EXPECT_EQ(trimmed(100.0, 2), "100");  // zeros before the point stay
  EXPECT_EQ(trimmed(-1e-12, 6), "-0");
  EXPECT_EQ(trimmed(0.0, 9), "0");
  EXPECT_EQ(trimmed(7.0, 0), "7");
  EXPECT_EQ(trimmed(-0.001075502, 9), "-0.001075502");
  EXPECT_EQ(trimmed(1e12, 2), "1000000000000");  // through to_chars
  EXPECT_EQ(trimmed(std::numeric_limits<double>::infinity(), 6), "inf");
  EXPECT_EQ(trimmed(std::nan(""), 6), "nan");
  // Same value as AppendFixed's text, whatever was dropped.
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 20000; ++i) {
    const double v = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * std::pow(10.0, rng.Uniform(-6.0, 3.3));
    const int decimals = static_cast<int>(rng.UniformIndex(10));
    // Every fourth value on the decimal grid, where trailing zeros appear.
    const double x = i % 4 ? v : std::round(v * 1e3) / 1e3;
    std::string full;
    AppendFixed(&full, x, decimals);
    const std::string short_text = trimmed(x, decimals);
    double a = 0.0, b = 0.0;
    ASSERT_TRUE(ParseDoubleToken(full, &a)) << full;
    ASSERT_TRUE(ParseDoubleToken(short_text, &b)) << short_text;
    ASSERT_EQ(a, b) << full << " vs " << short_text;
    ASSERT_EQ(full.compare(0, short_text.size(), short_text), 0) << full << " vs " << short_text;
  }
}

TEST(AppendGeneral, SameTextAsToChars) {
  Rng& rng = testing::TestRng();
  for (int precision : {0, 1, 6, 9, 12, 15, 17, 18}) {
    for (int i = 0; i < 20000; ++i) {
      // Every magnitude a CSV column meets and beyond (curvatures to 1e-12, sizes to 1e6),
      // plus values at the exponent-form switches (1e-4, 10^precision) and on decimal grids
      // (trailing zeros, rounding carries: 9.9999999995).
      double v = std::pow(10.0, rng.Uniform(-40.0, 40.0));
      switch (i % 4) {
        case 1: v = std::pow(10.0, rng.Uniform(-13.0, 7.0)); break;
        case 2: v = std::round(v / std::pow(10.0, std::floor(std::log10(v)) - 3)) *
                    std::pow(10.0, std::floor(std::log10(v)) - 3); break;
        case 3: v = std::pow(10.0, static_cast<double>(rng.UniformIndex(25)) - 6.0) *
                    (1.0 - std::pow(10.0, -rng.Uniform(1.0, 17.0))); break;
        default: break;
      }
      if (rng.Uniform() < 0.5) v = -v;
      ASSERT_EQ(General(v, precision), ToCharsGeneral(v, precision)) << "precision " << precision << ", v = " << v;
    }
  }
  for (double v : {0.0, -0.0, 0.5, 2.5, 1e-4, 9.99999999e-5, 1e9, 123456789.0, 1234567890.0, 5e-324,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), std::nan("")}) {
    for (int precision : {1, 9, 12})
      EXPECT_EQ(General(v, precision), ToCharsGeneral(v, precision)) << "precision " << precision << ", v = " << v;
  }
  EXPECT_EQ(General(0.000123456789123, 9), "0.000123456789");
  EXPECT_EQ(General(-1234.5, 9), "-1234.5");
  EXPECT_EQ(General(1e-5, 9), "1e-05");
}

TEST(FormatSignedMm, SignAndNoNegativeZero) {
  EXPECT_EQ(FormatSignedMm(0.1234), "+0.123");
  EXPECT_EQ(FormatSignedMm(-0.0456), "-0.046");
  EXPECT_EQ(FormatSignedMm(-0.0001), "+0.000");
}

}  // namespace
}  // namespace cadinspect
