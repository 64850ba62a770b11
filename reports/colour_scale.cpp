#include "reports/colour_scale.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/number_format.h"

namespace cadinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Palette anchors, ordered from the band outwards (deficit, excess) or from the lower to
// the upper band limit (in band). Chosen so that neighbouring steps differ clearly in print
// and the two sides stay distinguishable for the common red–green colour-vision deficiency
// (blue vs yellow/red differ in the blue–yellow channel).
const Rgb kDeficitNear{120, 190, 255};
const Rgb kDeficitFar{10, 40, 170};
const Rgb kBelowRange{40, 0, 100};
const Rgb kBandLow{30, 150, 100};
const Rgb kBandHigh{140, 215, 70};
const Rgb kExcessNear{250, 225, 40};
const Rgb kExcessFar{215, 25, 25};
const Rgb kAboveRange{120, 0, 30};

Rgb Mix(const Rgb& a, const Rgb& b, double t) {
  auto channel = [t](uint8_t x, uint8_t y) {
    return static_cast<uint8_t>(std::lround(x + (static_cast<double>(y) - x) * t));
  };
  return {channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

// i-th of n colours from a to b (n == 1: the middle).
Rgb Ramp(const Rgb& a, const Rgb& b, int i, int n) {
  return n <= 1 ? Mix(a, b, 0.5) : Mix(a, b, static_cast<double>(i) / (n - 1));
}

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string ToHex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

const char* ToString(ColourScaleMode mode) {
  switch (mode) {
    case ColourScaleMode::kToleranceBand: return "band";
    case ColourScaleMode::kThreshold: return "threshold";
  }
  return "band";
}

bool FromString(const std::string& text, ColourScaleMode* mode) {
  if (text == "band") {
    *mode = ColourScaleMode::kToleranceBand;
  } else if (text == "threshold") {
    *mode = ColourScaleMode::kThreshold;
  } else {
    return false;
  }
  return true;
}

bool ColourScaleOptions::Check(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = "ColourScaleOptions::" + m;
    return false;
  };
  if (!std::isfinite(lower_mm) || !std::isfinite(upper_mm) || !(lower_mm < upper_mm))
    return fail("lower_mm = " + Num(lower_mm) + ", upper_mm = " + Num(upper_mm) +
                ", must be finite with lower_mm < upper_mm");
  if (!std::isfinite(display_min_mm) || !(display_min_mm < lower_mm))
    return fail("display_min_mm = " + Num(display_min_mm) + ", must be finite and < lower_mm (" +
                Num(lower_mm) + ")");
  if (!std::isfinite(display_max_mm) || !(display_max_mm > upper_mm))
    return fail("display_max_mm = " + Num(display_max_mm) + ", must be finite and > upper_mm (" +
                Num(upper_mm) + ")");
  if (steps_per_side < 1 || steps_per_side > 8)
    return fail("steps_per_side = " + std::to_string(steps_per_side) + ", must be in [1, 8]");
  if (in_band_steps < 1 || in_band_steps > 4)
    return fail("in_band_steps = " + std::to_string(in_band_steps) + ", must be in [1, 4]");
  if (!std::isfinite(threshold_mm)) return fail("threshold_mm must be finite");
  return true;
}

ColourScale::ColourScale(const ColourScaleOptions& options) : options_(options) {
  if (!options_.Check(nullptr)) {
    const ColourScaleOptions defaults;
    const ColourScaleMode mode = options_.mode;
    options_ = defaults;
    options_.mode = mode;
  }
  const ColourScaleOptions& o = options_;
  if (o.mode == ColourScaleMode::kThreshold) {
    steps_.push_back({-kInf, o.threshold_mm, o.below_colour, "below"});
    steps_.push_back({o.threshold_mm, kInf, o.above_colour, "above"});
    return;
  }
  const int n = o.steps_per_side;
  steps_.push_back({-kInf, o.display_min_mm, kBelowRange, "below range"});
  const double deficit_width = (o.lower_mm - o.display_min_mm) / n;
  for (int i = 0; i < n; ++i) {  // from far (display_min) to near (lower)
    const double lo = o.display_min_mm + i * deficit_width;
    const double hi = i + 1 == n ? o.lower_mm : o.display_min_mm + (i + 1) * deficit_width;
    steps_.push_back({lo, hi, Ramp(kDeficitNear, kDeficitFar, n - 1 - i, n), "deficit"});
  }
  const int k = o.in_band_steps;
  const double band_width = (o.upper_mm - o.lower_mm) / k;
  for (int i = 0; i < k; ++i) {
    const double lo = o.lower_mm + i * band_width;
    const double hi = i + 1 == k ? o.upper_mm : o.lower_mm + (i + 1) * band_width;
    steps_.push_back({lo, hi, Ramp(kBandLow, kBandHigh, i, k), "in band"});
  }
  const double excess_width = (o.display_max_mm - o.upper_mm) / n;
  for (int i = 0; i < n; ++i) {  // from near (upper) to far (display_max)
    const double lo = o.upper_mm + i * excess_width;
    const double hi = i + 1 == n ? o.display_max_mm : o.upper_mm + (i + 1) * excess_width;
    steps_.push_back({lo, hi, Ramp(kExcessNear, kExcessFar, i, n), "excess"});
  }
  steps_.push_back({o.display_max_mm, kInf, kAboveRange, "above range"});
}

int ColourScale::StepIndex(double v) const {
  if (std::isnan(v)) return -1;
  const ColourScaleOptions& o = options_;
  if (o.mode == ColourScaleMode::kThreshold) return v >= o.threshold_mm ? 1 : 0;
  const int n = o.steps_per_side;
  const int k = o.in_band_steps;
  if (v >= o.lower_mm && v <= o.upper_mm) {
    // In band: [lo, hi) within the band, the last green step closed at upper_mm.
    for (int i = 0; i < k - 1; ++i) {
      if (v < steps_[1 + n + i].upper_mm) return 1 + n + i;
    }
    return n + k;
  }
  if (v < o.lower_mm) {
    // Deficit: [lo, hi), the step next to the band open at lower_mm.
    for (int i = 0; i <= n; ++i) {
      if (v < steps_[i].upper_mm) return i;
    }
    return n;
  }
  // Excess: (lo, hi], the step next to the band open at upper_mm.
  const int first = 1 + n + k;
  for (int i = first; i < first + n; ++i) {
    if (v <= steps_[i].upper_mm) return i;
  }
  return first + n;
}

Rgb ColourScale::Colour(double deviation_mm) const {
  const int i = StepIndex(deviation_mm);
  return i < 0 ? options_.no_data_colour : steps_[i].colour;
}

std::vector<double> ColourScale::Edges() const {
  std::vector<double> edges;
  for (size_t i = 1; i < steps_.size(); ++i) edges.push_back(steps_[i].lower_mm);
  return edges;
}

std::string ColourScale::Describe() const {
  const ColourScaleOptions& o = options_;
  if (o.mode == ColourScaleMode::kThreshold) return "threshold " + FormatSignedMm(o.threshold_mm) + " mm";
  return "band [" + FormatSignedMm(o.lower_mm) + ", " + FormatSignedMm(o.upper_mm) + "] mm, display [" +
         FormatSignedMm(o.display_min_mm) + ", " + FormatSignedMm(o.display_max_mm) + "] mm";
}

std::pair<double, double> SuggestDisplayRange(double lower_mm, double upper_mm, double observed_min_mm,
                                              double observed_max_mm) {
  const double width = upper_mm - lower_mm;
  double lo = lower_mm - width;
  double hi = upper_mm + width;
  // Cover the observed range, but at most five band widths beyond the band: larger values
  // take the saturated end colours, which is what a reader needs to see anyway.
  if (std::isfinite(observed_min_mm)) lo = std::max(std::min(lo, observed_min_mm), lower_mm - 5 * width);
  if (std::isfinite(observed_max_mm)) hi = std::min(std::max(hi, observed_max_mm), upper_mm + 5 * width);
  // Round outwards to a grid of width / 10 rounded to one significant digit, so the legend
  // ticks read as short decimals.
  double grid = width / 10.0;
  if (grid > 0.0) {
    const double p = std::pow(10.0, std::floor(std::log10(grid)));
    grid = std::round(grid / p) * p;
    // The 1e-6 absorbs rounding noise so a value already on the grid stays where it is.
    lo = std::floor(lo / grid + 1e-6) * grid;
    hi = std::ceil(hi / grid - 1e-6) * grid;
  }
  return {lo, hi};
}

}  // namespace cadinspect
