#include "registration/pose_covariance.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace cadinspect {

PoseCovariance ComputePoseCovariance(const PointToPlaneSystem& system, double rho_mm,
                                     double min_relative_eigenvalue) {
  PoseCovariance out;
  const double inf = std::numeric_limits<double>::infinity();
  if (system.count <= 6 || !(rho_mm > 0.0)) {
    out.covariance.setConstant(inf);
    out.unobservable_dof = 6;
    out.rotation_sigma_deg = out.translation_sigma_mm = inf;
    return out;
  }
  const Matrix6d a = system.jtj.selfadjointView<Eigen::Upper>();
  Vector6d s;
  s << Eigen::Vector3d::Constant(1.0 / rho_mm), Eigen::Vector3d::Ones();
  const Matrix6d scaled = s.asDiagonal() * a * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(scaled);
  const Vector6d ev = eig.eigenvalues().cwiseMax(0.0);
  const double largest = ev(5);
  out.relative_eigenvalues = largest > 0.0 ? Vector6d(ev / largest) : Vector6d::Zero();
  for (int k = 0; k < 6; ++k) {
    if (out.relative_eigenvalues(k) < min_relative_eigenvalue) ++out.unobservable_dof;
  }
  out.residual_sigma_mm = std::sqrt(system.sum_wr2 / static_cast<double>(system.count - 6));
  const double var = out.residual_sigma_mm * out.residual_sigma_mm;
  // Pseudo-inverse in the scaled space, then back: cov = S (S A S)^+ S var.
  Matrix6d inv_scaled = Matrix6d::Zero();
  const Matrix6d& v = eig.eigenvectors();
  for (int k = 0; k < 6; ++k) {
    if (out.relative_eigenvalues(k) >= min_relative_eigenvalue && ev(k) > 0.0) {
      inv_scaled += v.col(k) * v.col(k).transpose() / ev(k);
    }
  }
  out.covariance = var * (s.asDiagonal() * inv_scaled * s.asDiagonal());
  if (out.unobservable_dof > 0) {
    // Directions without information: infinite variance wherever they reach.
    for (int k = 0; k < 6; ++k) {
      if (out.relative_eigenvalues(k) >= min_relative_eigenvalue) continue;
      for (int i = 0; i < 6; ++i) {
        if (std::abs(v(i, k)) > 1e-6) {
          out.covariance.row(i).setConstant(inf);
          out.covariance.col(i).setConstant(inf);
        }
      }
    }
    out.rotation_sigma_deg = out.translation_sigma_mm = inf;
    return out;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(out.covariance.topLeftCorner<3, 3>());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> tra(out.covariance.bottomRightCorner<3, 3>());
  out.rotation_sigma_deg = std::sqrt(std::max(0.0, rot.eigenvalues()(2))) * 180.0 / M_PI;
  out.translation_sigma_mm = std::sqrt(std::max(0.0, tra.eigenvalues()(2)));
  return out;
}

}  // namespace cadinspect
