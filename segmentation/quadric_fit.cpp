#include "segmentation/quadric_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>

namespace cadinspect::local_fit {

// Fits on the points with mask[i]; false when they are coincident or collinear.
bool FitMasked(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
               const std::vector<char>& mask, double sigma, QuadricFit* fit) {
  // One pass for the moments about p (offsets d = q - p of a few mm: the covariance
  // M / m - c c^T loses ~1e-15 mm^2 to cancellation against a collinearity test at 1e-2 mm^2),
  // one for the normal equations; the residual sum of squares follows from them.
  int m = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  // The six distinct second moments (d_r d_c = d_c d_r exactly: the same sums as the full
  // outer product's), mirrored after the loop.
  double mxx = 0.0, myx = 0.0, mzx = 0.0, myy = 0.0, mzy = 0.0, mzz = 0.0;
  for (size_t i = 0; i < q.size(); ++i) {
    if (!mask[i]) continue;
    const Eigen::Vector3d d = q[i] - p;
    sum += d;
    mxx += d.x() * d.x();
    myx += d.y() * d.x();
    mzx += d.z() * d.x();
    myy += d.y() * d.y();
    mzy += d.z() * d.y();
    mzz += d.z() * d.z();
    ++m;
  }
  Eigen::Matrix3d moment;
  moment << mxx, myx, mzx, myx, myy, mzy, mzx, mzy, mzz;
  if (m < 3) return false;
  const Eigen::Vector3d mean = sum / m;
  const Eigen::Matrix3d cov = moment / m - mean * mean.transpose();
  // (1 nm)^2: coincident points.
  if (!(cov.trace() > 1e-12)) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(cov);
  const Eigen::Vector3d lambda = eigen.eigenvalues();  // ascending
  if (!(lambda(1) > kCollinearVarianceFactor * sigma * sigma + 1e-9 * lambda(2))) return false;
  const Eigen::Vector3d e1 = eigen.eigenvectors().col(2).normalized();
  const Eigen::Vector3d e2 = eigen.eigenvectors().col(1).normalized();
  const Eigen::Vector3d n0 = e1.cross(e2).normalized();
  fit->frame.col(0) = e1;
  fit->frame.col(1) = e2;
  fit->frame.col(2) = n0;

  const double spread = e1.dot(moment * e1) + e2.dot(moment * e2);
  fit->rho = std::sqrt(std::max(0.0, spread) / m);
  if (!(fit->rho > 1e-9)) return false;
  const double inv_rho = 1.0 / fit->rho;

  Matrix6d normal = Matrix6d::Zero();
  Vector6d rhs = Vector6d::Zero();
  double ww = 0.0;
  for (size_t i = 0; i < q.size(); ++i) {
    if (!mask[i]) continue;
    const Eigen::Vector3d d = q[i] - p;
    const Vector6d b = Basis(d.dot(e1) * inv_rho, d.dot(e2) * inv_rho);
    const double w = d.dot(n0);
    // The lower triangle only (all that Ldlt6 and the 3 x 3 LDLT below read), column by
    // column as fixed-size segments: inlined and vectorised (rankUpdate goes through Eigen's
    // generic dynamic-size product kernel, the fit's hot spot).
    normal.col(0).noalias() += b(0) * b;
    normal.col(1).tail<5>().noalias() += b(1) * b.tail<5>();
    normal.col(2).tail<4>().noalias() += b(2) * b.tail<4>();
    normal.col(3).tail<3>().noalias() += b(3) * b.tail<3>();
    normal.col(4).tail<2>().noalias() += b(4) * b.tail<2>();
    normal(5, 5) += b(5) * b(5);
    rhs += b * w;
    ww += w * w;
  }
  normal.triangularView<Eigen::StrictlyUpper>() = normal.transpose();
  fit->used = m;
  fit->plane_only = true;
  fit->a.setZero();
  if (m >= 6) {
    fit->normal = Ldlt6(normal);
    const Vector6d pivots = fit->normal.AbsPivots();
    if (pivots.allFinite() && pivots.minCoeff() > kMinPivotRatio * pivots.maxCoeff()) {
      fit->a = fit->normal.Solve<1>(rhs);
      fit->plane_only = false;
    }
  }
  if (fit->plane_only) {
    const Eigen::Matrix3d n3 = normal.topLeftCorner<3, 3>();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(n3);
    if (ldlt.info() != Eigen::Success) return false;
    fit->a.head<3>() = ldlt.solve(rhs.head<3>());
  }
  // At the least-squares solution rss = w.w - a.(A^T w); w is the offset from the PCA plane
  // (<~1 mm), so the cancellation error (~1e-15 mm^2) is far below the noise's m sigma^2.
  fit->rss = std::max(0.0, ww - fit->a.dot(rhs));
  if (!fit->a.allFinite() || !std::isfinite(fit->rss)) return false;
  return true;
}

void Residuals(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
               const QuadricFit& fit, std::vector<double>* r) {
  r->resize(q.size());
  const double inv_rho = 1.0 / fit.rho;
  for (size_t i = 0; i < q.size(); ++i) {
    const Eigen::Vector3d d = q[i] - p;
    (*r)[i] = d.dot(fit.frame.col(2)) -
              Basis(d.dot(fit.frame.col(0)) * inv_rho, d.dot(fit.frame.col(1)) * inv_rho).dot(fit.a);
  }
}

}  // namespace cadinspect::local_fit
