#include "inspect/face_statistics.h"

#include <algorithm>
#include <cmath>

namespace cadinspect {

double SortedPercentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return DeviationStatistics::kNaN;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

DeviationStatistics ComputeDeviationStatistics(const std::vector<double>& deviation_mm,
                                               const std::vector<Eigen::Vector3d>& points_in_cad,
                                               const std::vector<size_t>& indices, double lower_mm,
                                               double upper_mm, double outlier_distance_mm,
                                               double area_mm2, double coverage) {
  DeviationStatistics s;
  s.area_mm2 = area_mm2;
  s.coverage = coverage;
  s.points = static_cast<int64_t>(deviation_mm.size());
  std::vector<double> kept;
  kept.reserve(deviation_mm.size());
  double sum = 0.0, sum_sq = 0.0, excess_sum = 0.0;
  for (size_t i = 0; i < deviation_mm.size(); ++i) {
    const double d = deviation_mm[i];
    // A NaN deviation (no foot point) cannot be judged against the band: an outlier.
    if (!(std::abs(d) <= outlier_distance_mm)) continue;
    kept.push_back(d);
    sum += d;
    sum_sq += d * d;
    if (d < lower_mm) ++s.below_band;
    if (d > upper_mm) {
      ++s.above_band;
      excess_sum += d - upper_mm;
    }
    auto place = [&](DeviationExtreme* e, bool better) {
      if (e->valid && !better) return;
      e->valid = true;
      e->deviation_mm = d;
      e->point_index = indices.empty() ? i : indices[i];
      if (!points_in_cad.empty()) e->point_in_cad = points_in_cad[i];
    };
    place(&s.worst_excess, d > s.worst_excess.deviation_mm);
    place(&s.worst_deficit, d < s.worst_deficit.deviation_mm);
  }
  s.non_outliers = static_cast<int64_t>(kept.size());
  s.outliers = s.points - s.non_outliers;
  if (kept.empty()) return s;
  const double n = static_cast<double>(kept.size());
  s.mean_mm = sum / n;
  // Two-pass variance: the one-pass sum of squares loses digits when |mean| >> sigma.
  double m2 = 0.0;
  for (double d : kept) m2 += (d - s.mean_mm) * (d - s.mean_mm);
  s.variance_mm2 = kept.size() > 1 ? m2 / (n - 1.0) : 0.0;
  s.sigma_mm = std::sqrt(s.variance_mm2);
  s.rms_mm = std::sqrt(sum_sq / n);
  std::sort(kept.begin(), kept.end());
  s.min_mm = kept.front();
  s.max_mm = kept.back();
  s.median_mm = SortedPercentile(kept, 0.5);
  s.p0_1_mm = SortedPercentile(kept, 0.001);
  s.p1_mm = SortedPercentile(kept, 0.01);
  s.p5_mm = SortedPercentile(kept, 0.05);
  s.p95_mm = SortedPercentile(kept, 0.95);
  s.p99_mm = SortedPercentile(kept, 0.99);
  s.p99_9_mm = SortedPercentile(kept, 0.999);
  s.percent_in_band = 100.0 * (n - static_cast<double>(s.below_band + s.above_band)) / n;
  if (s.sigma_mm > 0.0) {
    s.cp = (upper_mm - lower_mm) / (6.0 * s.sigma_mm);
    s.cpk = std::min(upper_mm - s.mean_mm, s.mean_mm - lower_mm) / (3.0 * s.sigma_mm);
  }
  if (s.above_band > 0) {
    s.mean_excess_mm = excess_sum / static_cast<double>(s.above_band);
    s.excess_volume_mm3 = area_mm2 * (static_cast<double>(s.above_band) / n) * s.mean_excess_mm;
  }
  return s;
}

}  // namespace cadinspect
