#pragma once
// Per-face deviation statistics (the per-surface report of "Visual system for fast and automated
// inspection of 3D parts", Fig. 7 "Rapport de tolérances"): the three counts (points, outliers,
// non-outliers), mean, variance, sigma, min, max of the non-outliers, plus median, RMS,
// percentiles, share inside the band, Cp/Cpk, coverage and the worst excess / deficit with their
// location.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace cadinspect {

// One extreme point: where and how far.
struct DeviationExtreme {
  bool valid = false;
  size_t point_index = 0;                                  // index into the scan / records
  Eigen::Vector3d point_in_cad = Eigen::Vector3d::Zero();  // mm
  double deviation_mm = std::numeric_limits<double>::quiet_NaN();
};

struct DeviationStatistics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Paper Fig. 7 counts.
  int64_t points = 0;        // labelled with the face
  int64_t outliers = 0;      // of which |deviation| > outlier distance
  int64_t non_outliers = 0;  // points - outliers: everything below uses these
  // Moments of the non-outliers' signed deviation, mm (NaN when non_outliers == 0).
  double mean_mm = kNaN;
  double variance_mm2 = kNaN;  // unbiased (n - 1); 0 for one point
  double sigma_mm = kNaN;
  double min_mm = kNaN;
  double max_mm = kNaN;
  double median_mm = kNaN;
  double rms_mm = kNaN;
  // Percentiles (linear interpolation between order statistics, Hyndman–Fan type 7), mm.
  double p0_1_mm = kNaN, p1_mm = kNaN, p5_mm = kNaN, p95_mm = kNaN, p99_mm = kNaN, p99_9_mm = kNaN;
  // Against the band [lower, upper].
  int64_t below_band = 0;  // deviation < lower
  int64_t above_band = 0;  // deviation > upper
  double percent_in_band = kNaN;  // 100 (non_outliers - below - above) / non_outliers
  double cp = kNaN;   // (upper - lower) / (6 sigma)
  double cpk = kNaN;  // min(upper - mean, mean - lower) / (3 sigma)
  // Excess beyond the upper band: mean of (d - upper) over points above, mm, and the volume
  // estimate area_mm2 * (above_band / non_outliers) * mean_excess (minimum removal to bring
  // the face back into band), mm^3.
  double mean_excess_mm = 0.0;
  double excess_volume_mm3 = 0.0;
  // Coverage: fraction of the face area near labelled points (segmentation's estimate).
  double area_mm2 = 0.0;
  double coverage = 0.0;
  // Worst excess = largest deviation, worst deficit = smallest, among non-outliers.
  DeviationExtreme worst_excess;
  DeviationExtreme worst_deficit;
};

// Statistics of the signed deviations of one face's points.
// deviation_mm: #P signed deviations of the points labelled with the face (+ = excess);
// points_in_cad and indices (#P each, or empty) locate the extremes. lower/upper: the band, mm.
// outlier_distance_mm: |d| beyond it is an outlier. area and coverage are copied through.
DeviationStatistics ComputeDeviationStatistics(const std::vector<double>& deviation_mm,
                                               const std::vector<Eigen::Vector3d>& points_in_cad,
                                               const std::vector<size_t>& indices, double lower_mm,
                                               double upper_mm, double outlier_distance_mm,
                                               double area_mm2, double coverage);

// The share of the non-outliers inside the band, percent: 100 (non_outliers - below_band -
// above_band) / non_outliers; NaN when there are no non-outliers.
double PercentInBand(int64_t non_outliers, int64_t below_band, int64_t above_band);

// Percentile q in [0, 1] of sorted values (type 7); NaN when empty. `sorted` only needs the
// two order statistics q reads in place (SelectForPercentiles).
double SortedPercentile(const std::vector<double>& sorted, double q);

// Reorders values so that every order statistic the percentiles qs read (type 7: ranks
// floor(h) and floor(h) + 1) sits where a full sort would put it, with the same value: nested
// selections, O(n log k) instead of the sort's O(n log n).
void SelectForPercentiles(std::vector<double>* values, const std::vector<double>& qs);

}  // namespace cadinspect
