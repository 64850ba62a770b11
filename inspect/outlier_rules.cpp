#include "inspect/outlier_rules.h"

#include <cmath>

#include "cad/projection.h"
#include "common/knn_index.h"
#include "common/logging.h"

namespace cadinspect {
namespace {

void Exclude(size_t k, FacePoints* face) {
  face->excluded[k] = 1;
  face->deviation_mm[k] = DeviationStatistics::kNaN;
}

}  // namespace

FacePoints GatherFacePoints(const std::vector<size_t>& index, const std::vector<PointRecord>& records) {
  FacePoints face{index, {}, {}, {}};
  face.p_in_cad.resize(index.size());
  face.deviation_mm.resize(index.size());
  face.excluded.assign(index.size(), 0);
  for (size_t k = 0; k < index.size(); ++k) {
    const PointRecord& r = records[index[k]];
    face.deviation_mm[k] = r.deviation_mm;
    face.p_in_cad[k] = r.p_in_cad;
  }
  return face;
}

std::vector<uint8_t> FindMislabelledPoints(const std::vector<PointRecord>& records,
                                           const std::vector<FaceTolerance>& tolerances,
                                           double outlier_distance_mm, double ambiguity_margin_mm,
                                           const CadProjector& projector) {
  std::vector<uint8_t> mislabelled(records.size(), 0);
  std::vector<size_t> suspects;
  std::vector<Eigen::Vector3d> suspect_points;
  for (size_t i = 0; i < records.size(); ++i) {
    const PointRecord& r = records[i];
    if (r.face_id < 1 || static_cast<size_t>(r.face_id) > tolerances.size()) continue;
    const FaceTolerance& t = tolerances[static_cast<size_t>(r.face_id - 1)];
    if (!t.inspect || !(std::abs(r.deviation_mm) <= outlier_distance_mm)) continue;
    if (r.deviation_mm < t.lower_mm || r.deviation_mm > t.upper_mm) {
      suspects.push_back(i);
      suspect_points.push_back(r.p_in_cad);
    }
  }
  std::vector<SurfaceProjection> nearest;
  projector.ProjectBatch(suspect_points, outlier_distance_mm, &nearest);
  size_t count = 0;
  for (size_t k = 0; k < suspects.size(); ++k) {
    const PointRecord& r = records[suspects[k]];
    if (nearest[k].found() && nearest[k].face_id != r.face_id &&
        std::abs(nearest[k].signed_distance_mm) + ambiguity_margin_mm < std::abs(r.deviation_mm)) {
      mislabelled[suspects[k]] = 1;
      ++count;
    }
  }
  if (count > 0) {
    CI_LOG(kInfo) << "inspection: " << count << " of " << suspects.size()
                  << " out-of-band points lie nearer another face: counted as outliers";
  }
  return mislabelled;
}

void ExcludeMislabelled(const std::vector<uint8_t>& mislabelled, FacePoints* face) {
  if (mislabelled.empty()) return;
  for (size_t k = 0; k < face->index.size(); ++k) {
    if (mislabelled[face->index[k]]) Exclude(k, face);
  }
}

void ExcludeBeyondEdge(const Labelling& labelling, double max_edge_offset_mm, FacePoints* face) {
  for (size_t k = 0; k < face->index.size(); ++k) {
    const PointLabel& l = labelling.labels[face->index[k]];
    const Eigen::Vector3d offset = face->p_in_cad[k] - l.foot;
    const Eigen::Vector3d& nrm = l.surface_normal;
    if (l.foot.allFinite() && nrm.squaredNorm() > 0.5 &&
        (offset - offset.dot(nrm) * nrm).norm() > max_edge_offset_mm) {
      Exclude(k, face);
    }
  }
}

size_t ExcludeIsolatedOutOfBand(const FaceTolerance& band, double outlier_distance_mm, double support_radius_mm,
                                int min_support, FacePoints* face) {
  if (min_support == 0 || support_radius_mm <= 0.0) return 0;
  const size_t n = face->index.size();
  // -1 below, +1 above, 0 in band / outlier / already excluded.
  std::vector<int8_t> side(n, 0);
  std::vector<Eigen::Vector3d> out_points;
  std::vector<size_t> out_index;
  for (size_t k = 0; k < n; ++k) {
    const double d = face->deviation_mm[k];
    if (face->excluded[k] || !(std::abs(d) <= outlier_distance_mm)) continue;
    side[k] = d > band.upper_mm ? 1 : d < band.lower_mm ? -1 : 0;
    if (side[k] != 0) {
      out_points.push_back(face->p_in_cad[k]);
      out_index.push_back(k);
    }
  }
  if (out_points.empty()) return 0;
  const KnnIndex index(out_points);
  std::vector<uint32_t> near;
  std::vector<size_t> isolated;
  const size_t want = static_cast<size_t>(min_support) + 1;  // the point itself too
  for (size_t j = 0; j < out_points.size(); ++j) {
    index.WithinRadius(out_points[j], support_radius_mm, 64, &near);
    size_t support = 0;
    for (uint32_t m : near) support += side[out_index[m]] == side[out_index[j]] ? 1 : 0;
    if (support < want) isolated.push_back(out_index[j]);
  }
  for (size_t k : isolated) Exclude(k, face);
  return isolated.size();
}

}  // namespace cadinspect
