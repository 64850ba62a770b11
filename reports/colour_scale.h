#pragma once
// Deviation colour scales shared by the reports and the GUI (no OpenCV/VTK types here). Two modes
// from "Visual system for fast and automated inspection of 3D parts" §6 (docs/references.md):
//  - tolerance band ("Intervalle Tolérance"): discrete steps with edges at the band limits
//    and at user-set display limits; deficit side (negative = material missing) in blues,
//    in band in greens, excess side (positive = excess material) in yellows to reds;
//  - threshold ("Seuillage"): one colour below a value, another at or above it.
// Points without a deviation (unlabelled, outliers) are drawn in grey (NaN input).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cadinspect {

// 8-bit sRGB colour.
struct Rgb {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};
// "#rrggbb".
std::string ToHex(const Rgb& colour);

enum class ColourScaleMode { kToleranceBand, kThreshold };
const char* ToString(ColourScaleMode mode);  // "band", "threshold"
bool FromString(const std::string& text, ColourScaleMode* mode);

struct ColourScaleOptions {
  // Which of the paper's two displays.
  ColourScaleMode mode = ColourScaleMode::kToleranceBand;
  // Tolerance band [lower_mm, upper_mm] (mm, signed deviation; lower < upper).
  double lower_mm = -0.1;
  double upper_mm = 0.1;
  // Display limits (mm): the deficit steps span [display_min_mm, lower_mm), the excess steps
  // (upper_mm, display_max_mm]; values beyond get the saturated end colours.
  // display_min_mm < lower_mm and display_max_mm > upper_mm.
  double display_min_mm = -0.3;
  double display_max_mm = 0.3;
  // Number of discrete colour steps on each out-of-band side (1..8).
  int steps_per_side = 3;
  // Number of green steps inside the band (1..4).
  int in_band_steps = 2;
  // Threshold mode: the value (mm) separating the two colours (value >= threshold is "above").
  double threshold_mm = 0.0;
  Rgb below_colour{40, 90, 220};   // threshold mode, below
  Rgb above_colour{220, 40, 40};   // threshold mode, at or above
  // Colour for points without a deviation (unlabelled, outlier).
  Rgb no_data_colour{150, 150, 150};

  // Checks the constraints above; the message names the field and the constraint.
  bool Check(std::string* error) const;
};

// One discrete step of a scale: values between lower_mm and upper_mm get colour. A value on
// an edge belongs to the step nearer the band (a deviation equal to a band limit is in
// tolerance); in threshold mode the threshold itself is "above". The first step's lower_mm is
// -inf and the last step's upper_mm is +inf.
struct ColourStep {
  double lower_mm = 0.0;
  double upper_mm = 0.0;
  Rgb colour;
  // "below range", "deficit", "in band", "excess", "above range", "below", "above".
  std::string role;
};

class ColourScale {
 public:
  // Builds the steps of options; an invalid options object gives the default scale
  // (call options.Check() first to report the problem).
  explicit ColourScale(const ColourScaleOptions& options = {});

  // Colour of a signed deviation in mm; NaN gives the no-data grey.
  Rgb Colour(double deviation_mm) const;
  // Index into steps() of a finite value, -1 for NaN.
  int StepIndex(double deviation_mm) const;
  // Steps from the most negative to the most positive; together they cover the real line.
  const std::vector<ColourStep>& steps() const { return steps_; }
  // The finite step edges in increasing order (legend tick values), mm.
  std::vector<double> Edges() const;
  const ColourScaleOptions& options() const { return options_; }
  Rgb no_data_colour() const { return options_.no_data_colour; }
  // "band [-0.100, +0.100] mm, display [-0.300, +0.300] mm" or "threshold 0.000 mm".
  std::string Describe() const;

 private:
  ColourScaleOptions options_;
  std::vector<ColourStep> steps_;
};

// Display limits for a band and the observed deviations: the band widened by one band width
// on each side, extended to cover the observed range (robust extremes, mm) up to five band
// widths beyond the band, rounded outwards to a tenth of the band width. Returns {min, max}.
std::pair<double, double> SuggestDisplayRange(double lower_mm, double upper_mm,
                                              double observed_min_mm, double observed_max_mm);

}  // namespace cadinspect
