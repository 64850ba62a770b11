#pragma once
// Closed-form rigid fits from point pairs: Horn's unit-quaternion solution ("Visual system for fast and automated inspection of 3D parts" §4.2, step 3;
// Horn 1987, "Closed-form solution of absolute orientation using unit quaternions"), weighted.

#include <Eigen/Core>
#include <vector>

#include "common/rigid_transform.h"

namespace cadinspect {

// The rigid T minimising sum_i w_i |target_i - T * source_i|^2 (Horn 1987, §4-§5): centroids,
// cross-covariance M, the 4x4 symmetric N whose top eigenvector is the rotation quaternion.
// source, target: #P, mm; weights: #P non-negative or empty (all 1). Returns false (and leaves
// *target_from_source alone) when fewer than 3 pairs carry weight or the points are collinear.
bool FitRigidHorn(const std::vector<Eigen::Vector3d>& source,
                  const std::vector<Eigen::Vector3d>& target, const std::vector<double>& weights,
                  RigidTransform* target_from_source);

// The same from the weighted sums alone (for callers that accumulate in parallel):
// sum_w = sum w_i, sum_source = sum w_i s_i, sum_target = sum w_i t_i,
// sum_outer = sum w_i s_i t_i^T (3x3, mm^2).
struct HornSums {
  double sum_w = 0.0;
  Eigen::Vector3d sum_source = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_target = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
  size_t count = 0;  // pairs with w > 0
  void Add(const Eigen::Vector3d& s, const Eigen::Vector3d& t, double w = 1.0);
  void Merge(const HornSums& other);
};
bool FitRigidHorn(const HornSums& sums, RigidTransform* target_from_source);

}  // namespace cadinspect
