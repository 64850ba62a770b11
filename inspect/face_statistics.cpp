#include "inspect/face_statistics.h"

#include <algorithm>
#include <cmath>

namespace cadinspect {

namespace {

// Type 7: position h = (n - 1) q between the order statistics lo = floor(h) and lo + 1.
double Position(size_t n, double q) { return (static_cast<double>(n) - 1.0) * std::clamp(q, 0.0, 1.0); }

// Places the order statistics ranks [first, last) (sorted, all within [begin, end)) of
// values[begin, end): the middle one by nth_element, then each side within its own part.
void Select(std::vector<double>* values, size_t begin, size_t end, const size_t* first, const size_t* last) {
  while (first != last) {
    const size_t* mid = first + (last - first) / 2;
    auto v = values->begin();
    std::nth_element(v + static_cast<std::ptrdiff_t>(begin), v + static_cast<std::ptrdiff_t>(*mid),
                     v + static_cast<std::ptrdiff_t>(end));
    Select(values, begin, *mid, first, mid);
    begin = *mid + 1;
    first = mid + 1;
  }
}

}  // namespace

double SortedPercentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return DeviationStatistics::kNaN;
  const double h = Position(sorted.size(), q);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

void SelectForPercentiles(std::vector<double>* values, const std::vector<double>& qs) {
  const size_t n = values->size();
  if (n == 0) return;
  std::vector<size_t> ranks;
  for (double q : qs) {
    const size_t lo = static_cast<size_t>(std::floor(Position(n, q)));
    ranks.push_back(lo);
    ranks.push_back(std::min(lo + 1, n - 1));
  }
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
  Select(values, 0, n, ranks.data(), ranks.data() + ranks.size());
}

double PercentInBand(int64_t non_outliers, int64_t below_band, int64_t above_band) {
  if (non_outliers <= 0) return DeviationStatistics::kNaN;
  const double n = static_cast<double>(non_outliers);
  return 100.0 * (n - static_cast<double>(below_band + above_band)) / n;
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
  SelectForPercentiles(&kept, {0.0, 0.001, 0.01, 0.05, 0.5, 0.95, 0.99, 0.999, 1.0});
  s.min_mm = kept.front();
  s.max_mm = kept.back();
  s.median_mm = SortedPercentile(kept, 0.5);
  s.p0_1_mm = SortedPercentile(kept, 0.001);
  s.p1_mm = SortedPercentile(kept, 0.01);
  s.p5_mm = SortedPercentile(kept, 0.05);
  s.p95_mm = SortedPercentile(kept, 0.95);
  s.p99_mm = SortedPercentile(kept, 0.99);
  s.p99_9_mm = SortedPercentile(kept, 0.999);
  s.percent_in_band = PercentInBand(s.non_outliers, s.below_band, s.above_band);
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
