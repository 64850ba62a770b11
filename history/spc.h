#pragma once
// Statistical process control of one characteristic over inspected parts (oldest first):
// capability (Cp/Cpk from the within-part-to-part sigma, Pp/Ppk from the overall sigma), an
// individuals and moving-range chart (I-MR), an X-bar and R chart of consecutive subgroups,
// the Western Electric zone rules and a trend rule on the individuals.
//
// Formulas and constants: D. C. Montgomery, "Introduction to Statistical Quality Control"
// (Shewhart charts for individuals, X-bar and R; d2, A2, D3, D4 for subgroups of 2..10);
// Western Electric, "Statistical Quality Control Handbook" (the four zone rules); L. S.
// Nelson, "The Shewhart Control Chart — Tests for Special Causes" (the trend rule).
//
// Control limits come from the first `baseline_points` values (phase I; 0: all), so a later
// drift is judged against the process as it was. Individuals: centre = mean, sigma = MR-bar /
// d2(2) = MR-bar / 1.128, limits centre +- 3 sigma; moving range: UCL = D4(2) MR-bar = 3.267
// MR-bar. Rules, each fired at the point that completes it (so "first alarm at point k" is the
// first part at which the rule could know):
//   beyond_3_sigma        1 point beyond centre +- 3 sigma
//   2_of_3_beyond_2_sigma 2 of 3 consecutive points beyond 2 sigma, same side (this point one)
//   4_of_5_beyond_1_sigma 4 of 5 consecutive points beyond 1 sigma, same side (this point one)
//   8_on_one_side         8 consecutive points strictly on one side of the centre
//   trend                 trend_points consecutive points each above (below) the one before

#include <limits>
#include <string>
#include <vector>

namespace cadinspect {

struct SpcOptions {
  // Consecutive parts per X-bar/R subgroup, in [2, 10] (the tabulated constants).
  int subgroup_size = 5;
  // The first this many values set the control limits (phase I); 0: all values. At least 2
  // (one moving range) when set.
  int baseline_points = 0;
  // Points in a row steadily rising or falling that raise a trend alarm (Nelson: 6), >= 3.
  int trend_points = 6;
  bool Check(std::string* error) const;
};

enum class SpcRule { kBeyond3Sigma, kTwoOfThreeBeyond2Sigma, kFourOfFiveBeyond1Sigma, kEightOnOneSide, kTrend };
const char* ToString(SpcRule rule);  // "beyond_3_sigma", "2_of_3_beyond_2_sigma", ..., "trend"
bool FromString(const std::string& text, SpcRule* rule);

struct SpcAlarm {
  SpcRule rule = SpcRule::kBeyond3Sigma;
  int point = 0;  // 0-based index of the value that completed the rule
  int side = 0;   // +1 above the centre / rising, -1 below / falling
  std::string text;
};

struct ControlLimits {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double centre = kNaN, lower = kNaN, upper = kNaN;
};

struct SpcSummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  enum class Termination {
    kNotRun,
    kSuccess,
    kTooFewPoints,  // fewer than 2 values (or than the baseline): no limits
    kInvalidInput,  // bad options or non-finite values
  };
  Termination termination = Termination::kNotRun;
  std::string message;
  int points = 0;
  int baseline_points = 0;  // values the limits were computed from
  // Over all points.
  double mean = kNaN, sigma_overall = kNaN;  // sample sigma (n - 1)
  double sigma_within = kNaN;                // MR-bar / 1.128 over the baseline
  double lower_spec = kNaN, upper_spec = kNaN;  // the band the capability refers to (NaN: none)
  double cp = kNaN, cpk = kNaN;  // (U - L) / 6 sigma_within, min(U - mean, mean - L) / 3 sigma_within
  double pp = kNaN, ppk = kNaN;  // the same with sigma_overall
  // I-MR chart.
  ControlLimits individuals;
  ControlLimits moving_range;  // centre MR-bar, lower 0
  std::vector<double> moving_ranges;  // #points - 1: |x_i - x_{i-1}|, i >= 1
  // X-bar and R chart of the complete subgroups.
  int subgroup_size = 0;
  std::vector<double> subgroup_means, subgroup_ranges;
  ControlLimits xbar, range;
  std::vector<SpcAlarm> alarms;  // by point, then rule

  bool ok() const { return termination == Termination::kSuccess; }
  // The first alarm of rule, or nullptr.
  const SpcAlarm* FirstAlarm(SpcRule rule) const;
  std::string BriefReport() const;
  std::string FullReport() const;
};
const char* ToString(SpcSummary::Termination termination);
bool FromString(const std::string& text, SpcSummary::Termination* termination);

// SPC of values (oldest first) against the band [lower_spec, upper_spec] (NaN: no capability).
SpcSummary RunSpc(const SpcOptions& options, const std::vector<double>& values, double lower_spec = SpcSummary::kNaN,
                  double upper_spec = SpcSummary::kNaN);

}  // namespace cadinspect
