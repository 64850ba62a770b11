#include "cad/nurbs_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace cadinspect {
namespace {

// Degrees up to this use fixed-size stack buffers (no heap allocation per evaluation); higher
// degrees (rare in IGES/STEP, OpenCASCADE allows 25) take a heap path.
constexpr int kMaxStackDegree = 9;
constexpr int kStackOrder = kMaxStackDegree + 1;

// Scratch size of BasisDerivatives for degree p: ndu (p+1)^2, left/right p+1 each, a 2 (p+1).
constexpr int ScratchSize(int p) { return (p + 1) * (p + 1) + 4 * (p + 1); }

// Basis functions N_{span-p+j, p}(x) and their derivatives up to order n (Piegl & Tiller A2.3).
// ders is (n+1) x (p+1) row-major; derivatives above p are zero. The span must be non-empty
// (knots[span] < knots[span+1]), so no knot difference below is zero.
void BasisDerivatives(const double* knots, int span, double x, int p, int n, double* ders,
                      double* scratch) {
  const int p1 = p + 1;
  double* ndu = scratch;  // ndu[r * p1 + c]
  double* left = ndu + p1 * p1;
  double* right = left + p1;
  double* a = right + p1;  // a[s * p1 + c], s in {0, 1}
  ndu[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = x - knots[span + 1 - j];
    right[j] = knots[span + j] - x;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j * p1 + r] = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const double temp = ndu[r * p1 + j - 1] / ndu[j * p1 + r];
      ndu[r * p1 + j] = saved + right[r + 1] * temp;  // upper triangle: basis functions
      saved = left[j - r] * temp;
    }
    ndu[j * p1 + j] = saved;
  }
  for (int j = 0; j <= p; ++j) ders[j] = ndu[j * p1 + p];
  const int nn = std::min(n, p);
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0] = 1.0;
    for (int k = 1; k <= nn; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2 * p1] = a[s1 * p1] / ndu[(pk + 1) * p1 + rk];
        d = a[s2 * p1] * ndu[rk * p1 + pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2 * p1 + j] = (a[s1 * p1 + j] - a[s1 * p1 + j - 1]) / ndu[(pk + 1) * p1 + rk + j];
        d += a[s2 * p1 + j] * ndu[(rk + j) * p1 + pk];
      }
      if (r <= pk) {
        a[s2 * p1 + k] = -a[s1 * p1 + k - 1] / ndu[(pk + 1) * p1 + r];
        d += a[s2 * p1 + k] * ndu[r * p1 + pk];
      }
      ders[k * p1 + r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= nn; ++k) {
    for (int j = 0; j <= p; ++j) ders[k * p1 + j] *= factor;
    factor *= (p - k);
  }
  for (int k = nn + 1; k <= n; ++k)
    for (int j = 0; j <= p; ++j) ders[k * p1 + j] = 0.0;
}

// Index of the last non-empty knot span that starts at or before the domain end.
int LastSpan(const std::vector<double>& knots, int degree, int num) {
  int span = num - 1;
  while (span > degree && !(knots[span] < knots[span + 1])) --span;
  return span;
}

// Non-empty span [knots[s], knots[s+1]) holding x, x already clamped to the domain
// (Piegl & Tiller A2.1, binary search).
int FindSpan(const std::vector<double>& knots, int degree, int num, int last_span, double x) {
  if (x >= knots[last_span + 1]) return last_span;
  int low = degree, high = num;
  int mid = (low + high) / 2;
  while (x < knots[mid] || x >= knots[mid + 1]) {
    if (x < knots[mid]) high = mid; else low = mid;
    mid = (low + high) / 2;
  }
  return mid;
}

}  // namespace

NurbsSurface::NurbsSurface(int degree_u, int degree_v, std::vector<double> knots_u,
                           std::vector<double> knots_v, int num_u, int num_v,
                           std::vector<Eigen::Vector3d> control_points, std::vector<double> weights)
    : degree_u_(degree_u), degree_v_(degree_v), num_u_(num_u), num_v_(num_v),
      knots_u_(std::move(knots_u)), knots_v_(std::move(knots_v)),
      control_points_(std::move(control_points)), weights_(std::move(weights)) {
  if (weights_.empty()) weights_.assign(control_points_.size(), 1.0);
  std::string error;
  if (!Check(&error)) return;  // Derivatives() of an invalid surface returns zeros
  rational_ = std::any_of(weights_.begin(), weights_.end(),
                          [&](double w) { return w != weights_.front(); });
  homogeneous_.resize(control_points_.size());
  for (size_t k = 0; k < control_points_.size(); ++k) {
    homogeneous_[k] << weights_[k] * control_points_[k], weights_[k];
  }
  last_span_u_ = LastSpan(knots_u_, degree_u_, num_u_);
  last_span_v_ = LastSpan(knots_v_, degree_v_, num_v_);
  valid_ = true;
}

bool NurbsSurface::Check(std::string* error) const {
  std::ostringstream msg;
  auto fail = [&](const std::string& text) {
    if (error) *error = "NurbsSurface: " + text;
    return false;
  };
  if (degree_u_ < 1 || degree_v_ < 1) {
    msg << "degree_u = " << degree_u_ << ", degree_v = " << degree_v_ << ", both must be >= 1";
    return fail(msg.str());
  }
  if (num_u_ < degree_u_ + 1 || num_v_ < degree_v_ + 1) {
    msg << "num_u = " << num_u_ << ", num_v = " << num_v_ << ", must be >= degree + 1";
    return fail(msg.str());
  }
  if (knots_u_.size() != static_cast<size_t>(num_u_ + degree_u_ + 1) ||
      knots_v_.size() != static_cast<size_t>(num_v_ + degree_v_ + 1)) {
    msg << "knots_u has " << knots_u_.size() << " and knots_v " << knots_v_.size()
        << " entries, must be num + degree + 1 (" << num_u_ + degree_u_ + 1 << ", "
        << num_v_ + degree_v_ + 1 << ")";
    return fail(msg.str());
  }
  for (const auto* knots : {&knots_u_, &knots_v_}) {
    for (size_t k = 0; k < knots->size(); ++k) {
      if (!std::isfinite((*knots)[k]) || (k > 0 && (*knots)[k] < (*knots)[k - 1])) {
        msg << (knots == &knots_u_ ? "knots_u" : "knots_v") << "[" << k
            << "] is not finite or decreases";
        return fail(msg.str());
      }
    }
  }
  if (!(knots_u_[degree_u_] < knots_u_[num_u_]) || !(knots_v_[degree_v_] < knots_v_[num_v_]))
    return fail("parametric domain is empty (knots[degree] must be < knots[num])");
  const size_t count = static_cast<size_t>(num_u_) * static_cast<size_t>(num_v_);
  if (control_points_.size() != count || weights_.size() != count) {
    msg << "control_points has " << control_points_.size() << " and weights " << weights_.size()
        << " entries, must be num_u * num_v = " << count;
    return fail(msg.str());
  }
  for (size_t k = 0; k < count; ++k) {
    if (!control_points_[k].allFinite()) {
      msg << "control_points[" << k << "] is not finite";
      return fail(msg.str());
    }
    if (!(weights_[k] > 0.0) || !std::isfinite(weights_[k])) {
      msg << "weights[" << k << "] = " << weights_[k] << ", must be finite and > 0";
      return fail(msg.str());
    }
  }
  return true;
}

Eigen::Vector3d NurbsSurface::Evaluate(double u, double v) const {
  return Derivatives(u, v, 0).p;
}

SurfaceDerivatives NurbsSurface::Derivatives(double u, double v, int order) const {
  SurfaceDerivatives out;
  if (!valid_) return out;
  order = std::clamp(order, 0, 2);
  u = std::clamp(u, u_min(), u_max());
  v = std::clamp(v, v_min(), v_max());
  const int p = degree_u_, q = degree_v_;
  const int span_u = FindSpan(knots_u_, p, num_u_, last_span_u_, u);
  const int span_v = FindSpan(knots_v_, q, num_v_, last_span_v_, v);

  // Basis derivatives: stack buffers for degree <= kMaxStackDegree, heap beyond.
  double stack_nu[3 * kStackOrder], stack_nv[3 * kStackOrder];
  double stack_scratch[ScratchSize(kMaxStackDegree)];
  std::vector<double> heap;
  double *nu = stack_nu, *nv = stack_nv, *scratch = stack_scratch;
  const int pmax = std::max(p, q);
  if (pmax > kMaxStackDegree) {
    heap.resize(6 * (pmax + 1) + ScratchSize(pmax));
    nu = heap.data();
    nv = nu + 3 * (pmax + 1);
    scratch = nv + 3 * (pmax + 1);
  }
  BasisDerivatives(knots_u_.data(), span_u, u, p, order, nu, scratch);
  BasisDerivatives(knots_v_.data(), span_v, v, q, order, nv, scratch);

  // A[k][l]: d^(k+l) / du^k dv^l of the homogeneous surface (w x, w y, w z, w), k + l <= 2.
  Eigen::Vector4d a00 = Eigen::Vector4d::Zero(), a10 = a00, a01 = a00, a20 = a00, a11 = a00,
                  a02 = a00;
  const int p1 = p + 1, q1 = q + 1;
  for (int i = 0; i <= p; ++i) {
    const Eigen::Vector4d* row =
        homogeneous_.data() + static_cast<size_t>(span_u - p + i) * num_v_ + (span_v - q);
    Eigen::Vector4d t0 = Eigen::Vector4d::Zero(), t1 = t0, t2 = t0;  // sum_j N_j^(l) P_ij
    for (int j = 0; j <= q; ++j) {
      t0 += nv[j] * row[j];
      if (order >= 1) t1 += nv[q1 + j] * row[j];
      if (order >= 2) t2 += nv[2 * q1 + j] * row[j];
    }
    a00 += nu[i] * t0;
    if (order >= 1) {
      a10 += nu[p1 + i] * t0;
      a01 += nu[i] * t1;
    }
    if (order >= 2) {
      a20 += nu[2 * p1 + i] * t0;
      a11 += nu[p1 + i] * t1;
      a02 += nu[i] * t2;
    }
  }
  // Rational derivatives from the homogeneous ones (Piegl & Tiller A4.4, d = 2).
  const double w = a00[3];
  const double inv_w = 1.0 / w;
  out.p = a00.head<3>() * inv_w;
  if (order >= 1) {
    out.su = (a10.head<3>() - a10[3] * out.p) * inv_w;
    out.sv = (a01.head<3>() - a01[3] * out.p) * inv_w;
  }
  if (order >= 2) {
    out.suu = (a20.head<3>() - 2.0 * a10[3] * out.su - a20[3] * out.p) * inv_w;
    out.svv = (a02.head<3>() - 2.0 * a01[3] * out.sv - a02[3] * out.p) * inv_w;
    out.suv = (a11.head<3>() - a10[3] * out.sv - a01[3] * out.su - a11[3] * out.p) * inv_w;
  }
  return out;
}

SurfaceDifferential ComputeDifferential(const SurfaceDerivatives& d) {
  SurfaceDifferential out;
  const Eigen::Vector3d n = d.su.cross(d.sv);
  const double len = n.norm();
  // |su x sv| below 1e-12 of max(|su|, |sv|)^2 (parallel tangents, or one tangent vanishing
  // next to the other, as at a pole) leaves the normal undefined to double precision.
  const double scale = std::max(d.su.squaredNorm(), d.sv.squaredNorm());
  if (!(len > 1e-12 * scale) || !(len > 0.0)) {
    out.regular = false;
    if (len > 0.0) out.normal = n / len;
    return out;
  }
  out.normal = n / len;
  const double e = d.su.squaredNorm(), f = d.su.dot(d.sv), g = d.sv.squaredNorm();
  const double l = d.suu.dot(out.normal), m = d.suv.dot(out.normal), nn = d.svv.dot(out.normal);
  const double det = len * len;  // EG - F^2 = |su x sv|^2
  out.gaussian_curvature = (l * nn - m * m) / det;
  out.mean_curvature = (e * nn - 2.0 * f * m + g * l) / (2.0 * det);
  return out;
}

}  // namespace cadinspect
