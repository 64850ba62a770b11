#include "reports/colour_scale.h"

#include <cmath>
#include <limits>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(ColourScaleOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ColourScaleOptions().Check(&error)) << error;
}

TEST(ColourScaleOptions, CheckNamesTheField) {
  ColourScaleOptions o;
  o.lower_mm = 0.2;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("lower_mm"));
  o = ColourScaleOptions();
  o.display_max_mm = 0.05;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("display_max_mm"));
  o = ColourScaleOptions();
  o.steps_per_side = 0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("steps_per_side"));
}

TEST(ColourScaleMode, StringRoundTrip) {
  for (ColourScaleMode m : {ColourScaleMode::kToleranceBand, ColourScaleMode::kThreshold}) {
    ColourScaleMode back;
    ASSERT_TRUE(FromString(ToString(m), &back));
    EXPECT_EQ(back, m);
  }
  ColourScaleMode m;
  EXPECT_FALSE(FromString("rainbow", &m));
}

// The paper's Fig. 8 (a) band (-0.2, +0.3) mm with user-set display limits.
ColourScale AsymmetricBand() {
  ColourScaleOptions o;
  o.lower_mm = -0.2;
  o.upper_mm = 0.3;
  o.display_min_mm = -0.5;
  o.display_max_mm = 0.6;
  o.steps_per_side = 3;
  o.in_band_steps = 2;
  return ColourScale(o);
}

TEST(ColourScale, StepsCoverTheLineWithEdgesAtBandAndDisplayLimits) {
  const ColourScale s = AsymmetricBand();
  ASSERT_EQ(s.steps().size(), 3u + 2u + 3u + 2u);
  EXPECT_EQ(s.steps().front().lower_mm, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.steps().back().upper_mm, std::numeric_limits<double>::infinity());
  for (size_t i = 1; i < s.steps().size(); ++i) EXPECT_EQ(s.steps()[i].lower_mm, s.steps()[i - 1].upper_mm);
  const std::vector<double> edges = s.Edges();
  auto has = [&](double v) {
    for (double e : edges) {
      if (e == v) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(-0.2));
  EXPECT_TRUE(has(0.3));
  EXPECT_TRUE(has(-0.5));
  EXPECT_TRUE(has(0.6));
}

TEST(ColourScale, SidesAreBlueGreenAndYellowRed) {
  const ColourScale s = AsymmetricBand();
  for (double v : {-0.21, -0.35, -0.49}) {
    const Rgb c = s.Colour(v);
    EXPECT_GT(c.b, c.r) << v;  // blues
    EXPECT_EQ(s.steps()[s.StepIndex(v)].role, "deficit");
  }
  for (double v : {-0.2, 0.0, 0.3}) {  // band limits are in tolerance
    const Rgb c = s.Colour(v);
    EXPECT_GT(c.g, c.r) << v;
    EXPECT_GT(c.g, c.b) << v;
    EXPECT_EQ(s.steps()[s.StepIndex(v)].role, "in band") << v;
  }
  for (double v : {0.31, 0.45, 0.59}) {
    const Rgb c = s.Colour(v);
    EXPECT_GT(c.r, c.b) << v;  // yellows to reds
    EXPECT_EQ(s.steps()[s.StepIndex(v)].role, "excess");
  }
  EXPECT_EQ(s.steps()[s.StepIndex(-0.51)].role, "below range");
  EXPECT_EQ(s.steps()[s.StepIndex(0.61)].role, "above range");
  // Each step has its own colour: a reader can tell the steps apart.
  for (size_t i = 1; i < s.steps().size(); ++i) EXPECT_FALSE(s.steps()[i].colour == s.steps()[i - 1].colour);
}

TEST(ColourScale, NanIsNoDataGrey) {
  const ColourScale s = AsymmetricBand();
  EXPECT_EQ(s.StepIndex(std::nan("")), -1);
  EXPECT_EQ(s.Colour(std::nan("")), ColourScaleOptions().no_data_colour);
}

TEST(ColourScale, ThresholdModeHasTwoColours) {
  ColourScaleOptions o;
  o.mode = ColourScaleMode::kThreshold;
  o.threshold_mm = 0.0;  // the paper's Fig. 6 (e)
  const ColourScale s(o);
  ASSERT_EQ(s.steps().size(), 2u);
  EXPECT_EQ(s.Colour(-1e-6), o.below_colour);
  EXPECT_EQ(s.Colour(0.0), o.above_colour);
  EXPECT_EQ(s.Colour(5.0), o.above_colour);
  EXPECT_EQ(s.Edges(), std::vector<double>{0.0});
}

TEST(ColourScale, SuggestDisplayRangeCoversBandAndData) {
  const auto [lo, hi] = SuggestDisplayRange(-0.1, 0.1, -0.05, 0.45);
  EXPECT_LE(lo, -0.3 + 1e-12);  // one band width (0.2) below the lower limit
  EXPECT_GE(hi, 0.45);
  EXPECT_LT(hi, 0.45 + 0.02 + 1e-12);  // rounded up to a tenth of the band width
  const auto [lo2, hi2] = SuggestDisplayRange(-0.1, 0.1, -50.0, 0.0);
  EXPECT_NEAR(lo2, -1.1, 1e-9);  // clipped at five band widths
  EXPECT_NEAR(hi2, 0.3, 1e-9);
}

}  // namespace
}  // namespace cadinspect
