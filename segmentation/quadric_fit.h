#pragma once
// The quadric least-squares fit behind FitLocalSurface (segmentation/local_surface.h): the
// second-order height field w = eta(u, v) in the PCA frame of a masked neighbourhood, its
// fixed-size LDL^T, a per-point cache of fits and the residuals. Internal to segmentation/.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace cadinspect::local_fit {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A neighbourhood whose second principal variance is below this many sensor variances (a
// spread across its main axis of less than 4 sigma = 0.1 mm) is a line: one laser profile.
// Its points lie exactly in the laser sheet (the noise runs along the rays, in the sheet),
// so their "plane" would be the sheet, not the surface; and at grazing incidence the noise
// spread within the sheet reaches sigma / cos(75 deg) = 3.9 sigma.
constexpr double kCollinearVarianceFactor = 16.0;
// Smallest/largest pivot of the scaled normal equations below this: the quadric terms are not
// determined (e.g. two parallel scan lines), fall back to a plane.
constexpr double kMinPivotRatio = 1e-3;

// LDL^T of a symmetric 6 x 6 matrix with Eigen's diagonal pivoting (its left-looking
// algorithm and pivot choice, written out for the fixed size: Eigen's LDLT goes through its
// dynamic-size block kernels and was a fifth of the local fit's instructions).
class Ldlt6 {
 public:
  Ldlt6() = default;
  explicit Ldlt6(const Matrix6d& a) : m_(a) {
    for (int k = 0; k < 6; ++k) {
      int p = k;  // largest remaining diagonal entry (not yet updated, as in Eigen)
      for (int i = k + 1; i < 6; ++i) {
        if (std::abs(m_(i, i)) > std::abs(m_(p, p))) p = i;
      }
      perm_[k] = p;
      if (p != k) {  // swap rows and columns k and p of the lower triangle
        for (int j = 0; j < k; ++j) std::swap(m_(k, j), m_(p, j));
        for (int i = p + 1; i < 6; ++i) std::swap(m_(i, k), m_(i, p));
        std::swap(m_(k, k), m_(p, p));
        for (int i = k + 1; i < p; ++i) std::swap(m_(i, k), m_(p, i));
      }
      double t[6];
      for (int j = 0; j < k; ++j) t[j] = m_(j, j) * m_(k, j);
      for (int j = 0; j < k; ++j) m_(k, k) -= m_(k, j) * t[j];
      for (int i = k + 1; i < 6; ++i) {
        for (int j = 0; j < k; ++j) m_(i, k) -= m_(i, j) * t[j];
      }
      const double d = m_(k, k);
      if (d != 0.0) {
        for (int i = k + 1; i < 6; ++i) m_(i, k) /= d;
      }
    }
  }
  Vector6d AbsPivots() const { return m_.diagonal().cwiseAbs(); }
  // Solves A x = b (columns of b), a zero pivot's component set to zero as Eigen does.
  template <int N>
  Eigen::Matrix<double, 6, N> Solve(const Eigen::Matrix<double, 6, N>& b) const {
    Eigen::Matrix<double, 6, N> x = b;
    for (int k = 0; k < 6; ++k) x.row(k).swap(x.row(perm_[k]));
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < i; ++j) x.row(i) -= m_(i, j) * x.row(j);
    }
    for (int i = 0; i < 6; ++i) {
      if (std::abs(m_(i, i)) > std::numeric_limits<double>::min()) {
        x.row(i) /= m_(i, i);
      } else {
        x.row(i).setZero();
      }
    }
    for (int i = 5; i >= 0; --i) {
      for (int j = i + 1; j < 6; ++j) x.row(i) -= m_(j, i) * x.row(j);
    }
    for (int k = 5; k >= 0; --k) x.row(k).swap(x.row(perm_[k]));
    return x;
  }

 private:
  Matrix6d m_ = Matrix6d::Zero();  // strict lower triangle: L; diagonal: D
  int perm_[6] = {0, 1, 2, 3, 4, 5};
};

// One least-squares fit of w = eta(u, v) in the PCA frame of the masked points.
struct QuadricFit {
  bool plane_only = false;
  Eigen::Matrix3d frame;  // columns e1, e2, n0
  double rho = 1.0;       // scale of (u, v): coefficients are for (u / rho, v / rho)
  Vector6d a = Vector6d::Zero();
  // Factorisation of A^T A of the scaled problem (its inverse, the coefficient covariance in
  // noise variances, is applied only for the final fit); set when used >= 6.
  Ldlt6 normal;
  int used = 0;
  double rss = 0.0;
};

inline Vector6d Basis(double u, double v) {
  Vector6d b;
  b << 1.0, u, v, u * u, u * v, v * v;
  return b;
}

// Fits on the points with mask[i]; false when they are coincident or collinear (second
// principal variance below kCollinearVarianceFactor sensor variances) or degenerate.
bool FitMasked(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
               const std::vector<char>& mask, double sigma, QuadricFit* fit);

// FitMasked's results within one FitLocalSurface call (one p, one neighbourhood, one sigma),
// by mask. The robust alternatives of a suspect fit often refit neighbours already fitted: a
// quarter of the fits on the NIST CTC-02 scan, whose largest face carries 1.5 times the
// configured sensor noise so that the chi-square test finds half its fits suspect. A cached
// result is the very same computation's, so nothing downstream changes.
class FitCache {
 public:
  void Clear() { used_ = 0; }
  bool Fit(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
           const std::vector<char>& mask, double sigma, QuadricFit* fit) {
    for (size_t i = 0; i < used_; ++i) {
      if (entries_[i].mask == mask) {
        *fit = entries_[i].fit;
        return entries_[i].ok;
      }
    }
    if (used_ == entries_.size()) entries_.emplace_back();
    Entry& e = entries_[used_++];
    e.mask = mask;
    e.ok = FitMasked(p, q, mask, sigma, &e.fit);
    *fit = e.fit;
    return e.ok;
  }

 private:
  struct Entry {
    std::vector<char> mask;
    bool ok = false;
    QuadricFit fit;
  };
  std::vector<Entry> entries_;  // [0, used_) valid; the rest keep their capacity
  size_t used_ = 0;
};

// Residual of every neighbour (masked or not) from the fit, along the frame's n0.
void Residuals(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
               const QuadricFit& fit, std::vector<double>* r);

}  // namespace cadinspect::local_fit
