#include "history/spc.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace cadinspect {
namespace {

// Montgomery, Appendix VI: factors for X-bar and R charts, subgroup size n = 2..10.
struct SubgroupConstants {
  double a2, d3, d4, d2;
};
constexpr SubgroupConstants kConstants[] = {
    {1.880, 0.0, 3.267, 1.128}, {1.023, 0.0, 2.574, 1.693}, {0.729, 0.0, 2.282, 2.059},
    {0.577, 0.0, 2.114, 2.326}, {0.483, 0.0, 2.004, 2.534}, {0.419, 0.076, 1.924, 2.704},
    {0.373, 0.136, 1.864, 2.847}, {0.337, 0.184, 1.816, 2.970}, {0.308, 0.223, 1.777, 3.078}};
const SubgroupConstants& Constants(int n) { return kConstants[n - 2]; }

struct RuleName {
  SpcRule rule;
  const char* name;
};
constexpr RuleName kRuleNames[] = {{SpcRule::kBeyond3Sigma, "beyond_3_sigma"},
                                   {SpcRule::kTwoOfThreeBeyond2Sigma, "2_of_3_beyond_2_sigma"},
                                   {SpcRule::kFourOfFiveBeyond1Sigma, "4_of_5_beyond_1_sigma"},
                                   {SpcRule::kEightOnOneSide, "8_on_one_side"},
                                   {SpcRule::kTrend, "trend"}};

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// Of the window [i - size + 1, i] (i itself counted), how many points lie beyond centre +
// side * k sigma; -1 when the window does not fit or point i is not beyond.
int CountBeyond(const std::vector<double>& x, int i, int size, double centre, double sigma, double k, int side) {
  if (i + 1 < size) return -1;
  auto beyond = [&](int j) { return side * (x[static_cast<size_t>(j)] - centre) > k * sigma; };
  if (!beyond(i)) return -1;
  int n = 0;
  for (int j = i - size + 1; j <= i; ++j) n += beyond(j);
  return n;
}

void Evaluate(const SpcOptions& options, const std::vector<double>& x, double centre, double sigma,
              std::vector<SpcAlarm>* alarms) {
  const int n = static_cast<int>(x.size());
  auto add = [&](SpcRule rule, int i, int side, const std::string& what) {
    alarms->push_back({rule, i, side, "point " + std::to_string(i + 1) + ": " + what});
  };
  for (int i = 0; i < n; ++i) {
    for (int side : {+1, -1}) {
      const char* where = side > 0 ? "above" : "below";
      if (CountBeyond(x, i, 1, centre, sigma, 3.0, side) == 1) add(SpcRule::kBeyond3Sigma, i, side, std::string("beyond 3 sigma ") + where);
      if (CountBeyond(x, i, 3, centre, sigma, 2.0, side) >= 2) {
        add(SpcRule::kTwoOfThreeBeyond2Sigma, i, side, std::string("2 of the last 3 beyond 2 sigma ") + where);
      }
      if (CountBeyond(x, i, 5, centre, sigma, 1.0, side) >= 4) {
        add(SpcRule::kFourOfFiveBeyond1Sigma, i, side, std::string("4 of the last 5 beyond 1 sigma ") + where);
      }
      if (i >= 7) {
        bool all = true;
        for (int j = i - 7; j <= i && all; ++j) all = side * (x[static_cast<size_t>(j)] - centre) > 0;
        if (all) add(SpcRule::kEightOnOneSide, i, side, std::string("8 in a row ") + where + " the centre line");
      }
      const int k = options.trend_points;
      if (i + 1 >= k) {
        bool steady = true;
        for (int j = i - k + 2; j <= i && steady; ++j) steady = side * (x[static_cast<size_t>(j)] - x[static_cast<size_t>(j - 1)]) > 0;
        if (steady) add(SpcRule::kTrend, i, side, std::to_string(k) + " in a row " + (side > 0 ? "rising" : "falling"));
      }
    }
  }
}

}  // namespace

bool SpcOptions::Check(std::string* error) const {
  if (subgroup_size < 2 || subgroup_size > 10) {
    *error = "SpcOptions::subgroup_size = " + std::to_string(subgroup_size) + ", must be in [2, 10]";
    return false;
  }
  if (baseline_points != 0 && baseline_points < 2) {
    *error = "SpcOptions::baseline_points = " + std::to_string(baseline_points) + ", must be 0 (all) or >= 2";
    return false;
  }
  if (trend_points < 3) {
    *error = "SpcOptions::trend_points = " + std::to_string(trend_points) + ", must be >= 3";
    return false;
  }
  return true;
}

const char* ToString(SpcRule rule) {
  for (const RuleName& r : kRuleNames) {
    if (r.rule == rule) return r.name;
  }
  return "unknown";
}

bool FromString(const std::string& text, SpcRule* rule) {
  for (const RuleName& r : kRuleNames) {
    if (text == r.name) return *rule = r.rule, true;
  }
  return false;
}

const char* ToString(SpcSummary::Termination t) {
  switch (t) {
    case SpcSummary::Termination::kNotRun: return "not_run";
    case SpcSummary::Termination::kSuccess: return "success";
    case SpcSummary::Termination::kTooFewPoints: return "too_few_points";
    case SpcSummary::Termination::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

bool FromString(const std::string& text, SpcSummary::Termination* t) {
  for (auto v : {SpcSummary::Termination::kNotRun, SpcSummary::Termination::kSuccess,
                 SpcSummary::Termination::kTooFewPoints, SpcSummary::Termination::kInvalidInput}) {
    if (text == ToString(v)) return *t = v, true;
  }
  return false;
}

const SpcAlarm* SpcSummary::FirstAlarm(SpcRule rule) const {
  for (const SpcAlarm& a : alarms) {
    if (a.rule == rule) return &a;
  }
  return nullptr;
}

std::string SpcSummary::BriefReport() const {
  std::ostringstream s;
  s << "SPC " << ToString(termination) << ": " << points << " points";
  if (!ok()) return s.str() + (message.empty() ? "" : " — " + message);
  s << ", mean " << Fmt(mean) << ", sigma " << Fmt(sigma_within) << " (overall " << Fmt(sigma_overall) << ")";
  if (std::isfinite(cpk)) s << ", Cp " << Fmt(cp) << ", Cpk " << Fmt(cpk);
  s << ", " << alarms.size() << " alarms";
  return s.str();
}

std::string SpcSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  if (!ok()) return s.str();
  s << "  limits from the first " << baseline_points << " points\n"
    << "  individuals: centre " << Fmt(individuals.centre) << ", LCL " << Fmt(individuals.lower) << ", UCL "
    << Fmt(individuals.upper) << "\n"
    << "  moving range: MR-bar " << Fmt(moving_range.centre) << ", UCL " << Fmt(moving_range.upper) << "\n";
  if (!subgroup_means.empty()) {
    s << "  X-bar (n = " << subgroup_size << ", " << subgroup_means.size() << " subgroups): centre " << Fmt(xbar.centre)
      << ", LCL " << Fmt(xbar.lower) << ", UCL " << Fmt(xbar.upper) << "; R: R-bar " << Fmt(range.centre) << ", LCL "
      << Fmt(range.lower) << ", UCL " << Fmt(range.upper) << "\n";
  }
  if (std::isfinite(pp)) s << "  Pp " << Fmt(pp) << ", Ppk " << Fmt(ppk) << "\n";
  for (const SpcAlarm& a : alarms) s << "  alarm " << ToString(a.rule) << ": " << a.text << "\n";
  return s.str();
}

SpcSummary RunSpc(const SpcOptions& options, const std::vector<double>& values, double lower_spec, double upper_spec) {
  SpcSummary s;
  s.points = static_cast<int>(values.size());
  s.lower_spec = lower_spec;
  s.upper_spec = upper_spec;
  std::string error;
  if (!options.Check(&error)) {
    s.termination = SpcSummary::Termination::kInvalidInput;
    s.message = error;
    return s;
  }
  if (std::any_of(values.begin(), values.end(), [](double v) { return !std::isfinite(v); })) {
    s.termination = SpcSummary::Termination::kInvalidInput;
    s.message = "a value is not finite";
    return s;
  }
  const int baseline = options.baseline_points > 0 ? options.baseline_points : s.points;
  if (s.points < 2 || baseline > s.points) {
    s.termination = SpcSummary::Termination::kTooFewPoints;
    s.message = std::to_string(s.points) + " values, the limits need " + std::to_string(std::max(2, baseline));
    return s;
  }
  s.baseline_points = baseline;
  const double n = static_cast<double>(s.points);
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sigma_overall = std::sqrt(ss / (n - 1.0));
  for (size_t i = 1; i < values.size(); ++i) s.moving_ranges.push_back(std::abs(values[i] - values[i - 1]));

  // Phase I: the baseline's centre and moving range.
  const double centre = std::accumulate(values.begin(), values.begin() + baseline, 0.0) / baseline;
  const double mr_bar =
      std::accumulate(s.moving_ranges.begin(), s.moving_ranges.begin() + (baseline - 1), 0.0) / (baseline - 1);
  s.sigma_within = mr_bar / Constants(2).d2;
  s.individuals = {centre, centre - 3.0 * s.sigma_within, centre + 3.0 * s.sigma_within};
  s.moving_range = {mr_bar, 0.0, Constants(2).d4 * mr_bar};
  if (std::isfinite(lower_spec) && std::isfinite(upper_spec)) {
    auto capability = [&](double sigma, double* cp, double* cpk) {
      if (!(sigma > 0)) return;
      *cp = (upper_spec - lower_spec) / (6.0 * sigma);
      *cpk = std::min(upper_spec - s.mean, s.mean - lower_spec) / (3.0 * sigma);
    };
    capability(s.sigma_within, &s.cp, &s.cpk);
    capability(s.sigma_overall, &s.pp, &s.ppk);
  }

  // X-bar and R over the complete subgroups; limits from those inside the baseline.
  const int m = options.subgroup_size;
  s.subgroup_size = m;
  for (int first = 0; first + m <= s.points; first += m) {
    const auto begin = values.begin() + first, end = begin + m;
    s.subgroup_means.push_back(std::accumulate(begin, end, 0.0) / m);
    s.subgroup_ranges.push_back(*std::max_element(begin, end) - *std::min_element(begin, end));
  }
  const int baseline_groups = std::min(static_cast<int>(s.subgroup_means.size()), baseline / m);
  if (baseline_groups > 0) {
    const double xbb = std::accumulate(s.subgroup_means.begin(), s.subgroup_means.begin() + baseline_groups, 0.0) / baseline_groups;
    const double rbar = std::accumulate(s.subgroup_ranges.begin(), s.subgroup_ranges.begin() + baseline_groups, 0.0) / baseline_groups;
    const SubgroupConstants& c = Constants(m);
    s.xbar = {xbb, xbb - c.a2 * rbar, xbb + c.a2 * rbar};
    s.range = {rbar, c.d3 * rbar, c.d4 * rbar};
  }

  if (s.sigma_within > 0) {
    Evaluate(options, values, centre, s.sigma_within, &s.alarms);
  } else {
    s.message = "the baseline does not vary (MR-bar = 0): no zone rules";
  }
  s.termination = SpcSummary::Termination::kSuccess;
  return s;
}

}  // namespace cadinspect
