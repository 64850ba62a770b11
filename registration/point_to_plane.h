#pragma once
// Linearised point-to-plane solve (Chen and Medioni 1992) for the final ICP refinement: one
// Gauss-Newton step on sum_i w_i (n_i . (D(p_i) - q_i))^2 over a small rigid motion D.

#include <Eigen/Core>

#include "common/rigid_transform.h"

namespace cadinspect {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The motion is parametrised about a centre c in the target (CAD) frame:
// D(p) = c + exp([omega]x)(p - c) + tau, x = (omega rad, tau mm). Residual of a pair
// r = n . (p - q); Jacobian row J = [(p - c) x n, n]. Accumulates J^T W J, J^T W r, sum w r^2.
struct PointToPlaneSystem {
  explicit PointToPlaneSystem(const Eigen::Vector3d& centre = Eigen::Vector3d::Zero())
      : centre(centre) {}
  Eigen::Vector3d centre;
  Matrix6d jtj = Matrix6d::Zero();
  Vector6d jtr = Vector6d::Zero();
  double sum_w = 0.0;
  double sum_wr2 = 0.0;
  size_t count = 0;

  // p: current point in the target frame; q: its closest surface point; n: unit normal at q.
  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& n,
           double w = 1.0);
  void Merge(const PointToPlaneSystem& other);  // same centre
};

// Solves J^T W J x = -J^T W r and returns D as a transform of the target frame
// (new target_from_source = D * old). Directions whose eigenvalue is below 1e-14 of the largest
// (a plane sliding on itself) are not moved. False when fewer than 6 pairs carry weight.
bool SolvePointToPlane(const PointToPlaneSystem& system, RigidTransform* delta);
// The same, returning x = (omega rad, tau mm) itself (D = MotionAbout(system.centre, x)).
bool SolvePointToPlaneParameters(const PointToPlaneSystem& system, Vector6d* x);

// D from x = (omega, tau) about centre (see PointToPlaneSystem).
RigidTransform MotionAbout(const Eigen::Vector3d& centre, const Vector6d& x);

}  // namespace cadinspect
