#include "inspect/part_statistics.h"

namespace cadinspect {

DeviationStatistics PartStatistics(const ToleranceSpec& spec, const std::vector<FaceResult>& faces,
                                   const std::vector<std::vector<size_t>>& points_by_face,
                                   const std::vector<PointRecord>& records) {
  std::vector<double> all_dev;
  std::vector<Eigen::Vector3d> all_pts;
  std::vector<size_t> all_idx;
  double area = 0.0, covered = 0.0, volume = 0.0;
  int64_t below = 0, above = 0;
  bool same_band = true;
  size_t inspected_points = 0;
  for (const FaceResult& fr : faces) {
    inspected_points += fr.inspected ? points_by_face[static_cast<size_t>(fr.id - 1)].size() : 0;
  }
  all_dev.reserve(inspected_points);
  all_pts.reserve(inspected_points);
  all_idx.reserve(inspected_points);
  for (const FaceResult& fr : faces) {
    if (!fr.inspected) continue;
    same_band = same_band && fr.tolerance.lower_mm == spec.defaults.lower_mm &&
                fr.tolerance.upper_mm == spec.defaults.upper_mm;
    area += fr.stats.area_mm2;
    covered += fr.stats.area_mm2 * fr.stats.coverage;
    volume += fr.stats.excess_volume_mm3;
    below += fr.stats.below_band;
    above += fr.stats.above_band;
    for (size_t i : points_by_face[static_cast<size_t>(fr.id - 1)]) {
      const PointRecord& r = records[i];
      all_dev.push_back(r.status == PointStatus::kOutlier ? DeviationStatistics::kNaN : r.deviation_mm);
      all_pts.push_back(r.p_in_cad);
      all_idx.push_back(i);
    }
  }
  // Moments, percentiles and extremes over all points; the band counts are the faces' own.
  DeviationStatistics part =
      ComputeDeviationStatistics(all_dev, all_pts, all_idx, spec.defaults.lower_mm, spec.defaults.upper_mm,
                                 spec.outlier_distance_mm, area, area > 0.0 ? covered / area : 0.0);
  part.below_band = below;
  part.above_band = above;
  part.excess_volume_mm3 = volume;
  part.percent_in_band = PercentInBand(part.non_outliers, below, above);
  if (!same_band) part.cp = part.cpk = DeviationStatistics::kNaN;  // no single band to compare with
  return part;
}

}  // namespace cadinspect
