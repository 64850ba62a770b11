// SPC against closed forms: the limits, capability and subgroup charts of designed series,
// and each rule firing first exactly where its definition says.
#include "history/spc.h"

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(Spc, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(SpcOptions().Check(&error)) << error;
  SpcOptions o;
  o.subgroup_size = 11;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("SpcOptions::subgroup_size = 11"));
}

// Alternating 0, 1: MR-bar = 1 exactly, sigma = 1 / 1.128, centre 0.5.
TEST(Spc, LimitsAndCapabilityOfAnAlternatingSeries) {
  std::vector<double> x;
  for (int i = 0; i < 10; ++i) x.push_back(i % 2);
  SpcOptions options;
  options.subgroup_size = 2;
  const SpcSummary s = RunSpc(options, x, -2.0, 3.0);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_DOUBLE_EQ(s.individuals.centre, 0.5);
  EXPECT_DOUBLE_EQ(s.moving_range.centre, 1.0);
  EXPECT_DOUBLE_EQ(s.sigma_within, 1.0 / 1.128);
  EXPECT_DOUBLE_EQ(s.individuals.upper, 0.5 + 3.0 / 1.128);
  EXPECT_DOUBLE_EQ(s.moving_range.upper, 3.267);
  EXPECT_DOUBLE_EQ(s.cp, 5.0 / (6.0 / 1.128));
  EXPECT_DOUBLE_EQ(s.cpk, 2.5 / (3.0 / 1.128));
  // Sample sigma of five 0s and five 1s: sqrt(2.5 / 9).
  EXPECT_DOUBLE_EQ(s.sigma_overall, std::sqrt(2.5 / 9.0));
  // Subgroups {0, 1}: mean 0.5, range 1; A2(2) = 1.880, D4(2) = 3.267.
  ASSERT_EQ(s.subgroup_means.size(), 5u);
  EXPECT_DOUBLE_EQ(s.xbar.upper, 0.5 + 1.880);
  EXPECT_DOUBLE_EQ(s.range.upper, 3.267);
  EXPECT_DOUBLE_EQ(s.range.lower, 0.0);
  EXPECT_TRUE(s.alarms.empty());
}

// A baseline of alternating 0, 1 (centre 0.5, sigma 0.8865), then one designed pattern per
// rule; each must fire first at the point that completes it.
int FirstAt(const std::vector<double>& tail, SpcRule rule) {
  std::vector<double> x;
  for (int i = 0; i < 8; ++i) x.push_back(i % 2);
  x.insert(x.end(), tail.begin(), tail.end());
  SpcOptions options;
  options.baseline_points = 8;
  const SpcSummary s = RunSpc(options, x);
  EXPECT_TRUE(s.ok());
  const SpcAlarm* a = s.FirstAlarm(rule);
  return a ? a->point + 1 : 0;  // 1-based
}

TEST(Spc, EachRuleFiresWhereItsPatternCompletes) {
  const double sigma = 1.0 / 1.128, c = 0.5;
  // 3 sigma: point 11 (the third after the baseline) far above.
  EXPECT_EQ(FirstAt({0.5, 0.4, c + 3.2 * sigma}, SpcRule::kBeyond3Sigma), 11);
  // 2 of 3 beyond 2 sigma: 9 beyond, 10 not, 11 beyond -> at 11.
  EXPECT_EQ(FirstAt({c + 2.2 * sigma, 0.5, c + 2.5 * sigma}, SpcRule::kTwoOfThreeBeyond2Sigma), 11);
  // 4 of 5 beyond 1 sigma below: 9, 10, 12, 13 -> at 13.
  EXPECT_EQ(FirstAt({c - 1.2 * sigma, c - 1.5 * sigma, 0.5, c - 1.1 * sigma, c - 1.3 * sigma},
                    SpcRule::kFourOfFiveBeyond1Sigma),
            13);
  // 8 on one side: the baseline's last point (1.0, above) starts the run: 8, 9..15 -> at 15.
  EXPECT_EQ(FirstAt({0.6, 0.7, 0.6, 0.7, 0.6, 0.7, 0.6}, SpcRule::kEightOnOneSide), 15);
  // Trend: 0 (point 7) < 1 (8) < 1.1 < 1.2 < 1.3 < 1.4 (12): six rising -> at 12.
  EXPECT_EQ(FirstAt({1.1, 1.2, 1.3, 1.4}, SpcRule::kTrend), 12);
  // Five rising only: no trend.
  EXPECT_EQ(FirstAt({1.1, 1.2, 1.3, 0.2}, SpcRule::kTrend), 0);
}

TEST(Spc, TooFewPointsAndBadValues) {
  EXPECT_EQ(RunSpc(SpcOptions(), {1.0}).termination, SpcSummary::Termination::kTooFewPoints);
  SpcOptions options;
  options.baseline_points = 5;
  EXPECT_EQ(RunSpc(options, {1, 2, 3}).termination, SpcSummary::Termination::kTooFewPoints);
  EXPECT_EQ(RunSpc(SpcOptions(), {1, std::nan(""), 2}).termination, SpcSummary::Termination::kInvalidInput);
  SpcRule rule;
  EXPECT_TRUE(FromString(ToString(SpcRule::kFourOfFiveBeyond1Sigma), &rule));
  EXPECT_EQ(rule, SpcRule::kFourOfFiveBeyond1Sigma);
}

}  // namespace
}  // namespace cadinspect
