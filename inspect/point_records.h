#pragma once
// The per-point records of an inspection: one PointRecord per scan point from the labelling,
// the points of each face, and where a point stands against its face's band.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "inspect/inspection_result.h"

namespace cadinspect {

// One record per point (#P = points_in_cad.size() == labelling.labels.size()): position,
// label, deviation and curvatures from the labelling, the registration's inlier flag (when
// registration.inlier_mask has #P entries); every status kUnlabelled until the faces are
// inspected. records is replaced.
void BuildPointRecords(const std::vector<Eigen::Vector3d>& points_in_cad, const Labelling& labelling,
                       const RegistrationSummary& registration, std::vector<PointRecord>* records);

// The scan indices of the points labelled with each face, ascending: entry face_id - 1 of
// num_faces lists. Labels outside [1, num_faces] are left out.
std::vector<std::vector<size_t>> PointsByFace(const std::vector<PointRecord>& records, size_t num_faces);

// Where a labelled point of an inspected face stands against the face's band: kOutlier when
// |deviation| exceeds outlier_distance_mm (or is NaN), else kBelow / kAbove / kInBand.
PointStatus BandStatus(double deviation_mm, const FaceTolerance& band, double outlier_distance_mm);

}  // namespace cadinspect
