#pragma once
// Pose covariance and observability from the point-to-plane normal equations at the final pose.

#include <Eigen/Core>

#include "registration/point_to_plane.h"

namespace cadinspect {

struct PoseCovariance {
  // sigma_r^2 (J^T J)^-1 over x = (omega rad, tau mm) about system.centre (point_to_plane.h),
  // sigma_r^2 = sum r^2 / (n - 6). Rows/columns of unobservable directions are infinite.
  Matrix6d covariance = Matrix6d::Zero();
  // Eigenvalues of S J^T J S, S = diag(1/rho x3, 1 x3) (rotation in mm at the radius rho of
  // the points), ascending, divided by the largest.
  Vector6d relative_eigenvalues = Vector6d::Zero();
  int unobservable_dof = 0;           // relative eigenvalues below the threshold
  double residual_sigma_mm = 0.0;     // sigma_r
  double rotation_sigma_deg = 0.0;    // sqrt(largest eigenvalue of the rotation block); inf if unobservable
  double translation_sigma_mm = 0.0;  // the same for the translation block at the centre
};

// rho_mm: RMS distance of the points from system.centre (mm, > 0). Assumes independent
// residuals: correlated sensor noise makes the true uncertainty larger.
PoseCovariance ComputePoseCovariance(const PointToPlaneSystem& system, double rho_mm,
                                     double min_relative_eigenvalue);

}  // namespace cadinspect
