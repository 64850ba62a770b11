#include "registration/horn_fit.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace cadinspect {

void HornSums::Add(const Eigen::Vector3d& s, const Eigen::Vector3d& t, double w) {
  if (!(w > 0.0)) return;
  sum_w += w;
  sum_source += w * s;
  sum_target += w * t;
  sum_outer += w * s * t.transpose();
  ++count;
}

void HornSums::Merge(const HornSums& other) {
  sum_w += other.sum_w;
  sum_source += other.sum_source;
  sum_target += other.sum_target;
  sum_outer += other.sum_outer;
  count += other.count;
}

bool FitRigidHorn(const HornSums& sums, RigidTransform* target_from_source) {
  if (sums.count < 3 || !(sums.sum_w > 0.0)) return false;
  const Eigen::Vector3d cs = sums.sum_source / sums.sum_w;
  const Eigen::Vector3d ct = sums.sum_target / sums.sum_w;
  // Centred cross-covariance M = sum w (s - cs)(t - ct)^T, Horn's S_ab = M(a, b).
  const Eigen::Matrix3d m = sums.sum_outer / sums.sum_w - cs * ct.transpose();
  const double sxx = m(0, 0), sxy = m(0, 1), sxz = m(0, 2);
  const double syx = m(1, 0), syy = m(1, 1), syz = m(1, 2);
  const double szx = m(2, 0), szy = m(2, 1), szz = m(2, 2);
  Eigen::Matrix4d n;
  n << sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,
       syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,
       szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,
       sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz;
  // Degenerate spread (all points on a line or one point): the rotation about that line is
  // undetermined. The second singular value of M is zero then.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(0) > 0.0) || sv(1) <= 1e-12 * sv(0) || !std::isfinite(sv(0))) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(n);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Vector4d q = eig.eigenvectors().col(3);  // largest eigenvalue (ascending order)
  const Eigen::Quaterniond rotation(q(0), q(1), q(2), q(3));
  const Eigen::Matrix3d r = rotation.normalized().toRotationMatrix();
  *target_from_source = RigidTransform(r, ct - r * cs);
  return true;
}

bool FitRigidHorn(const std::vector<Eigen::Vector3d>& source,
                  const std::vector<Eigen::Vector3d>& target, const std::vector<double>& weights,
                  RigidTransform* target_from_source) {
  if (source.size() != target.size() || (!weights.empty() && weights.size() != source.size())) {
    return false;
  }
  // Centre first (about the first point) so the sums do not lose digits far from the origin.
  if (source.empty()) return false;
  const Eigen::Vector3d os = source.front(), ot = target.front();
  HornSums sums;
  for (size_t i = 0; i < source.size(); ++i) {
    sums.Add(source[i] - os, target[i] - ot, weights.empty() ? 1.0 : weights[i]);
  }
  RigidTransform centred;
  if (!FitRigidHorn(sums, &centred)) return false;
  // t' = T(s - os) + ot  =>  T_full(s) = R s + (t_c - R os + ot).
  *target_from_source = RigidTransform(centred.rotation(),
                                       centred.translation() - centred.rotation() * os + ot);
  return true;
}

}  // namespace cadinspect
