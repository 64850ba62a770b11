#include "inspect/point_records.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace cadinspect {

void BuildPointRecords(const std::vector<Eigen::Vector3d>& points_in_cad, const Labelling& labelling,
                       const RegistrationSummary& registration, std::vector<PointRecord>* records) {
  const size_t n = points_in_cad.size();
  const bool have_mask = registration.inlier_mask.size() == n;
  records->clear();
  records->resize(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const PointLabel& l = labelling.labels[i];
      PointRecord& r = (*records)[i];
      r.p_in_cad = points_in_cad[i];
      r.reason = l.reason;
      r.face_id = l.reason == LabelReason::kLabelled ? l.face_id : 0;
      r.nearest_face_id = l.nearest_face_id;
      r.deviation_mm = l.signed_distance_mm;
      r.foot_in_cad = l.foot;
      r.normal_angle_deg = l.angle_deg;
      r.point_gaussian_curvature = l.point_gaussian_curvature;
      r.point_mean_curvature = l.point_mean_curvature;
      r.surface_gaussian_curvature = l.surface_gaussian_curvature;
      r.surface_mean_curvature = l.surface_mean_curvature;
      r.registration_inlier = have_mask && registration.inlier_mask[i] != 0;
      r.status = PointStatus::kUnlabelled;
    }
  });
}

std::vector<std::vector<size_t>> PointsByFace(const std::vector<PointRecord>& records, size_t num_faces) {
  std::vector<std::vector<size_t>> by_face(num_faces);
  for (size_t i = 0; i < records.size(); ++i) {
    const int id = records[i].face_id;
    if (id >= 1 && static_cast<size_t>(id) <= num_faces) by_face[static_cast<size_t>(id - 1)].push_back(i);
  }
  return by_face;
}

PointStatus BandStatus(double deviation_mm, const FaceTolerance& band, double outlier_distance_mm) {
  if (!(std::abs(deviation_mm) <= outlier_distance_mm)) return PointStatus::kOutlier;
  if (deviation_mm < band.lower_mm) return PointStatus::kBelow;
  if (deviation_mm > band.upper_mm) return PointStatus::kAbove;
  return PointStatus::kInBand;
}

}  // namespace cadinspect
