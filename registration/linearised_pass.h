#pragma once
// One closest-point pass's pairs, linearised for point-to-plane steps: at the pass pose point
// i sits at x_i with foot q_i and normal n_i; after a small motion D(x) about centre
// (point_to_plane.h) its signed distance to the tangent plane is r0_i + J_i x,
// J_i = [(x_i - c) x n_i, n_i]. The robust stages solve on these distances between passes.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/rigid_transform.h"
#include "registration/point_to_plane.h"
#include "registration/surface_model.h"

namespace cadinspect {

struct LinearisedPass {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mean foot point, CAD frame, mm
  std::vector<Vector6d> jacobian;                     // J_i (rotation rad, translation mm)
  // r0_i = n_i . (x_i - q_i), mm: signed along the surface normal (outward on the exact
  // surface); +inf when no foot was found.
  std::vector<double> r0;
  // The squared part of x_i - q_i that is not along n_i (a foot on a triangle edge or a
  // trimming boundary), mm^2: held at its pass value, so that Distance(i, 0) is the exact
  // distance of the pass.
  std::vector<double> across2;
  std::vector<uint8_t> found;   // a foot was found within the pass's search radius
  std::vector<uint8_t> in_fit;  // found and not on a face's trimming boundary
  std::vector<int> face_id;     // the foot's CAD face (0: unknown)

  size_t size() const { return r0.size(); }
  // Unsigned linearised distance of pair i after the motion x, mm (+inf when not found).
  double Distance(size_t i, const Vector6d& x) const;
};

// Linearises the pass (hits[i] the foot of pose * points[i]), in parallel.
LinearisedPass Linearise(const std::vector<Eigen::Vector3d>& points, const RigidTransform& pose,
                         const std::vector<SurfacePoint>& hits);

}  // namespace cadinspect
