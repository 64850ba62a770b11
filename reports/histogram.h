#pragma once
// Per-face deviation histograms with the tolerance band limits on bin edges, their raster
// image (for PNG export and the GUI) and histograms.csv.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/status.h"
#include "reports/colour_scale.h"
#include "reports/render.h"

namespace cadinspect {

struct HistogramOptions {
  // Target number of equal-width bins over the automatic range (4..200); the bin width is
  // the band width divided by an integer, so both band limits fall on bin edges and no bar
  // straddles a limit.
  int target_bins = 40;
  // Range beyond the band shown at most, in band widths on each side (>= 0.5); values
  // further out are counted in below/above.
  double max_band_widths_outside = 5.0;

  bool Check(std::string* error) const;
};

struct Histogram {
  double lower_edge_mm = 0.0;  // left edge of bin 0, mm
  double bin_width_mm = 1.0;   // mm
  std::vector<uint64_t> counts;  // per bin
  uint64_t below = 0;  // finite values left of the first bin
  uint64_t above = 0;  // finite values right of the last bin
  uint64_t total = 0;  // finite values
  double band_lower_mm = 0.0;
  double band_upper_mm = 0.0;

  double BinLower(size_t i) const { return lower_edge_mm + static_cast<double>(i) * bin_width_mm; }
  double BinUpper(size_t i) const { return BinLower(i + 1); }
  double upper_edge_mm() const { return BinLower(counts.size()); }
  uint64_t MaxCount() const;
};

// Histogram of the finite values (mm; NaN skipped) for a band lower < upper. The range covers
// the values and half a band width beyond each limit, clipped to max_band_widths_outside.
// A value on an edge goes to the bin on its right, except the upper band limit, which goes
// to the bin on its left (in band), matching ColourScale.
Histogram ComputeHistogram(std::span<const double> values_mm, double band_lower_mm, double band_upper_mm,
                           const HistogramOptions& options = {});

// Raster image of a histogram: bars in the scale's colour of their centre, band limits as
// dashed lines, deviation axis in mm, count axis; title top-left (ASCII).
RgbImage RenderHistogram(const Histogram& histogram, const ColourScale& scale, int width_px, int height_px,
                         const std::string& title);

// histograms.csv: header "face_id,bin_lower_mm,bin_upper_mm,count,in_band", one row per bin,
// plus rows with bin_lower_mm "-inf"/bin_upper_mm "inf" for the below/above counts when
// non-zero. Fixed %.6f formatting (byte-deterministic). face_ids[i] names histograms[i].
std::string FormatHistogramsCsv(const std::vector<int>& face_ids, const std::vector<Histogram>& histograms);
Status WriteHistogramsCsv(const std::string& path, const std::vector<int>& face_ids,
                          const std::vector<Histogram>& histograms);

}  // namespace cadinspect
