#include "registration/point_to_plane.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace cadinspect {

void PointToPlaneSystem::Add(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                             const Eigen::Vector3d& n, double w) {
  if (!(w > 0.0)) return;
  Vector6d j;
  j.head<3>() = (p - centre).cross(n);
  j.tail<3>() = n;
  const double r = n.dot(p - q);
  jtj.selfadjointView<Eigen::Upper>().rankUpdate(j, w);
  jtr += w * r * j;
  sum_w += w;
  sum_wr2 += w * r * r;
  ++count;
}

void PointToPlaneSystem::Merge(const PointToPlaneSystem& other) {
  jtj += other.jtj;  // only the upper triangle is meaningful in both
  jtr += other.jtr;
  sum_w += other.sum_w;
  sum_wr2 += other.sum_wr2;
  count += other.count;
}

RigidTransform MotionAbout(const Eigen::Vector3d& centre, const Vector6d& x) {
  const RigidTransform rot = RigidTransform::FromRotationVector(x.head<3>(), Eigen::Vector3d::Zero());
  return RigidTransform(rot.rotation(), centre - rot.rotation() * centre + x.tail<3>());
}

bool SolvePointToPlaneParameters(const PointToPlaneSystem& system, Vector6d* x) {
  if (system.count < 6) return false;
  const Matrix6d a = system.jtj.selfadjointView<Eigen::Upper>();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(a);
  if (eig.info() != Eigen::Success) return false;
  const Vector6d ev = eig.eigenvalues();
  if (!(ev(5) > 0.0) || !std::isfinite(ev(5))) return false;
  // Pseudo-inverse: a direction the data does not constrain (a sliding plane) is left alone
  // instead of being moved by round-off.
  const Eigen::Matrix<double, 6, 6>& v = eig.eigenvectors();
  const Vector6d rhs = v.transpose() * (-system.jtr);
  Vector6d y = Vector6d::Zero();
  for (int k = 0; k < 6; ++k) {
    if (ev(k) > 1e-14 * ev(5)) y(k) = rhs(k) / ev(k);
  }
  *x = v * y;
  return true;
}

bool SolvePointToPlane(const PointToPlaneSystem& system, RigidTransform* delta) {
  Vector6d x;
  if (!SolvePointToPlaneParameters(system, &x)) return false;
  *delta = MotionAbout(system.centre, x);
  return true;
}

}  // namespace cadinspect
