#include "segmentation/local_surface.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "cad/nurbs_surface.h"
#include "segmentation/plane_costs.h"
#include "segmentation/quadric_fit.h"

namespace cadinspect {
namespace {

using local_fit::Basis;
using local_fit::FitCache;
using local_fit::FitMasked;
using local_fit::kPlaneCostBlock;
using local_fit::PlaneHypothesisCosts;
using local_fit::Matrix6d;
using local_fit::QuadricFit;
using local_fit::Residuals;
using local_fit::Vector6d;

// Plane bands keep neighbours within band + 0.5 kappa d^2 (d: distance to p): faces curved
// down to a 10 mm radius keep all their neighbours in a plane's band; on tighter ones the
// quadric's growth step wins the outer neighbours back.
constexpr double kHypothesisCurvaturePerMm = 0.1;
// Neighbours are admitted to a fit within this many sigma (Gaussian noise: 98.8 % of a face's
// own points, 7 % of a row 4 sigma off), and then kept within inlier_sigmas.
constexpr double kAdmitSigmas = 2.5;
// Seed: p's nearest neighbours (p included) whose plane starts the fit.
constexpr int kSeedNeighbours = 8;
// Edge path: hypotheses are spanned by pairs among this many nearest neighbours, pairs at
// less than 20 degrees from each other (seen from p) being too ill-conditioned.
constexpr int kHypothesisNeighbours = 12;
constexpr double kMinPairSine = 0.34;
// A fit keeping fewer than this fraction of the neighbours means a structured contamination
// (an edge) rather than a few spikes: try the plane hypotheses.
constexpr double kEdgeSuspectFraction = 0.8;

// Inlier band: inlier_sigmas * max(sensor sigma, 1.4826 MAD of the masked residuals).
double MadBand(const std::vector<double>& r, const std::vector<char>& mask,
               const LocalFitOptions& options) {
  thread_local std::vector<double> abs_r;
  abs_r.clear();
  size_t within = 0;  // masked residuals whose 1.4826 |r| does not exceed the sensor sigma
  for (size_t i = 0; i < r.size(); ++i) {
    if (!mask[i]) continue;
    abs_r.push_back(std::abs(r[i]));
    within += 1.4826 * abs_r.back() <= options.sensor_sigma_mm;
  }
  // The median is the (n/2 + 1)-th smallest: when that many are within, so is the median,
  // and the band is the sensor's (the usual case) without selecting it.
  if (!abs_r.empty() && within >= abs_r.size() / 2 + 1) return options.inlier_sigmas * options.sensor_sigma_mm;
  double mad_sigma = 0.0;
  if (!abs_r.empty()) {
    std::nth_element(abs_r.begin(), abs_r.begin() + abs_r.size() / 2, abs_r.end());
    mad_sigma = 1.4826 * abs_r[abs_r.size() / 2];
  }
  return options.inlier_sigmas * std::max(options.sensor_sigma_mm, mad_sigma);
}

// Drops the masked neighbours beyond the band (fixed_band > 0, else the MAD band) and refits
// until the set settles. Only shrinks: letting the quadric win neighbours back would let it
// bend round an edge, row by row, to take in the other face. r: the residuals of the final
// fit (those the last round computed, or computed anew when the rounds run out).
void Shrink(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
            const LocalFitOptions& options, double fixed_band, FitCache* cache,
            std::vector<char>* mask, QuadricFit* fit, std::vector<double>* residuals) {
  std::vector<double>& r = *residuals;
  thread_local std::vector<char> next;
  for (int round = 0; round < 3; ++round) {
    Residuals(p, q, *fit, &r);
    const double band = fixed_band > 0.0 ? fixed_band : MadBand(r, *mask, options);
    next = *mask;
    bool changed = false;
    for (size_t i = 0; i < q.size(); ++i) {
      if (next[i] && std::abs(r[i]) > band) {
        next[i] = 0;
        changed = true;
      }
    }
    if (!changed) return;
    QuadricFit refit;
    if (!cache->Fit(p, q, next, options.sensor_sigma_mm, &refit)) return;
    mask->swap(next);
    *fit = refit;
  }
  Residuals(p, q, *fit, &r);
}

// Neighbours within band (+ 0.5 kappa d^2 for curvature, d the distance to p) of the plane
// through point `on` with unit normal n.
void PlaneBand(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
               const std::vector<char>& finite, const Eigen::Vector3d& on,
               const Eigen::Vector3d& n, double band, std::vector<char>* mask) {
  mask->resize(q.size());
  for (size_t i = 0; i < q.size(); ++i) {
    (*mask)[i] = finite[i] && std::abs((q[i] - on).dot(n)) <=
                                  band + 0.5 * kHypothesisCurvaturePerMm * (q[i] - p).squaredNorm();
  }
}

// The start of the fit: the plane of p's nearest kSeedNeighbours (PCA through their centroid,
// so that a spike p does not tilt it), widened to everyone within the band of it. A small
// seed sits on p's own face unless p is within a seed radius of an edge. False when the seed
// is a line (one scan line) or degenerate.
bool SeedMask(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
              const std::vector<char>& finite, const std::vector<int>& order, double band,
              double sigma, FitCache* cache, std::vector<char>* mask) {
  if (static_cast<int>(order.size()) < kSeedNeighbours) return false;
  thread_local std::vector<char> seed;
  seed.assign(q.size(), 0);
  for (int k = 0; k < kSeedNeighbours; ++k) seed[order[k]] = 1;
  QuadricFit plane;
  if (!cache->Fit(p, q, seed, sigma, &plane)) return false;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < kSeedNeighbours; ++k) centroid += q[order[k]];
  centroid /= kSeedNeighbours;
  PlaneBand(p, q, finite, centroid, plane.frame.col(2), band, mask);
  return true;
}

// Edge-robust alternative: the plane through p with the lowest MSAC cost among planes
// spanned by pairs of p's nearest neighbours (and the given normal).
void BestPlaneThroughP(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& q,
                       const std::vector<char>& finite, const std::vector<int>& order,
                       const Eigen::Vector3d& fallback_normal, double band,
                       std::vector<char>* mask) {
  // The hypotheses are held coordinate by coordinate, and every hypothesis's cost is
  // accumulated over the neighbours at once (PlaneHypothesisCosts, vectorised across
  // hypotheses). Each cost is the same sum, term for term and in the same order, as one
  // hypothesis at a time with an early exit once it exceeds the best so far (a stopped sum
  // could only have been larger): the first hypothesis of least cost wins as before.
  constexpr size_t kMaxHypotheses = 1 + kHypothesisNeighbours * (kHypothesisNeighbours - 1) / 2;
  constexpr size_t kCapacity = (kMaxHypotheses + kPlaneCostBlock - 1) / kPlaneCostBlock * kPlaneCostBlock;
  alignas(32) double nx[kCapacity], ny[kCapacity], nz[kCapacity], cost[kCapacity];
  double near_norm[kHypothesisNeighbours];
  int near[kHypothesisNeighbours];
  size_t hypotheses = 0, num_near = 0;
  nx[0] = fallback_normal.x();
  ny[0] = fallback_normal.y();
  nz[0] = fallback_normal.z();
  ++hypotheses;
  for (int i : order) {
    const double d = (q[i] - p).norm();
    if (d > 1e-9) {
      near[num_near] = i;
      near_norm[num_near++] = d;
    }
    if (static_cast<int>(num_near) == kHypothesisNeighbours) break;
  }
  for (size_t a = 0; a < num_near; ++a) {
    const Eigen::Vector3d da = q[near[a]] - p;
    for (size_t b = a + 1; b < num_near; ++b) {
      const Eigen::Vector3d c = da.cross(q[near[b]] - p);
      const double c_norm = c.norm();
      if (c_norm >= kMinPairSine * near_norm[a] * near_norm[b]) {
        nx[hypotheses] = c.x() / c_norm;  // c.normalized()
        ny[hypotheses] = c.y() / c_norm;
        nz[hypotheses++] = c.z() / c_norm;
      }
    }
  }
  // Padded to whole blocks; the padding's costs are never read.
  for (size_t h = hypotheses; h < kCapacity; ++h) nx[h] = ny[h] = nz[h] = 0.0;
  // The finite neighbours' offsets from p and inverse band limits (independent of the
  // hypothesis), in neighbour order.
  thread_local std::vector<double> x, y, z, inv_limit;
  x.resize(q.size());
  y.resize(q.size());
  z.resize(q.size());
  inv_limit.resize(q.size());
  size_t m = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    if (!finite[i]) continue;
    const Eigen::Vector3d d = q[i] - p;
    inv_limit[m] = 1.0 / (band + 0.5 * kHypothesisCurvaturePerMm * d.squaredNorm());
    x[m] = d.x();
    y[m] = d.y();
    z[m++] = d.z();
  }
  PlaneHypothesisCosts(nx, ny, nz, hypotheses, x.data(), y.data(), z.data(), inv_limit.data(), m, cost);
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = fallback_normal;
  for (size_t h = 0; h < hypotheses; ++h) {
    if (cost[h] < best_cost) {
      best_cost = cost[h];
      best = Eigen::Vector3d(nx[h], ny[h], nz[h]);
    }
  }
  PlaneBand(p, q, finite, p, best, band, mask);
}

// MSAC cost of a fit over all neighbours: sum of min(max(r^2, sigma^2), band^2). The common
// measure by which the fits are compared: a fit bent round an edge keeps everyone but pays
// for its large residuals; a clean fit of one side pays only for the other side; and the
// sigma^2 floor denies credit for fitting a subset better than the sensor can measure (the
// points of one laser profile lie exactly in its sheet: a "plane" with zero residuals).
// r: the fit's Residuals.
double Cost(const std::vector<double>& r, const std::vector<char>& finite, double band, double sigma) {
  double cost = 0.0;
  for (size_t i = 0; i < r.size(); ++i) {
    if (finite[i]) cost += std::min(std::max(r[i] * r[i], sigma * sigma), band * band);
  }
  return cost;
}

// The residual sum of squares of a fit is chi-square with used - 6 degrees of freedom in
// sensor variances; far above it (2.5 standard deviations) the fit is not one smooth patch.
bool Suspect(const QuadricFit& fit, int finite, double sigma) {
  const double dof = std::max(1, fit.used - 6);
  return fit.used < kEdgeSuspectFraction * finite ||
         fit.rss / (sigma * sigma) > dof + 2.5 * std::sqrt(2.0 * dof);
}

// K and H of the fit at p for coefficients a (scaled problem).
SurfaceDifferential DifferentialAt(const Eigen::Vector3d& p, const QuadricFit& fit,
                                   const Vector6d& a) {
  const double s1 = 1.0 / fit.rho, s2 = s1 * s1;
  const Eigen::Vector3d e1 = fit.frame.col(0), e2 = fit.frame.col(1), n0 = fit.frame.col(2);
  // eta(u, v) = p + u e1 + v e2 + h(u, v) n0; at (u0, v0) = (0, 0) (the frame is centred on p):
  // eta_u = e1 + a10 n0, eta_v = e2 + a01 n0, eta_uu = 2 a20 n0, eta_uv = a11 n0, eta_vv = 2 a02 n0.
  SurfaceDerivatives d;
  d.p = p + a(0) * n0;
  d.su = e1 + a(1) * s1 * n0;
  d.sv = e2 + a(2) * s1 * n0;
  d.suu = 2.0 * a(3) * s2 * n0;
  d.suv = a(4) * s2 * n0;
  d.svv = 2.0 * a(5) * s2 * n0;
  return ComputeDifferential(d);
}

// d(K, H) / d(a_1 .. a_5) of the fit at p (a_0 moves neither). With s = 1 / rho, h_u = a1 s,
// h_v = a2 s, h_uu = 2 a3 s^2, h_uv = a4 s^2, h_vv = 2 a5 s^2 and W = 1 + h_u^2 + h_v^2, the
// fundamental forms of p + u e1 + v e2 + h n0 at the origin give DifferentialAt's
// K = (h_uu h_vv - h_uv^2) / W^2 and H = B / (2 W^1.5),
// B = (1 + h_v^2) h_uu - 2 h_u h_v h_uv + (1 + h_u^2) h_vv (w.r.t. su x sv, as there).
Eigen::Matrix<double, 2, 6> CurvatureJacobian(const QuadricFit& fit) {
  const double s1 = 1.0 / fit.rho, s2 = s1 * s1;
  const Vector6d& a = fit.a;
  const double hu = a(1) * s1, hv = a(2) * s1;
  const double huu = 2.0 * a(3) * s2, huv = a(4) * s2, hvv = 2.0 * a(5) * s2;
  const double w = 1.0 + hu * hu + hv * hv;
  const double w2 = w * w, w15 = w * std::sqrt(w);
  const double k_num = huu * hvv - huv * huv;
  const double h_num = (1.0 + hv * hv) * huu - 2.0 * hu * hv * huv + (1.0 + hu * hu) * hvv;
  const double dk_dw = -2.0 * k_num / (w2 * w), dh_dw = -0.75 * h_num / (w15 * w);
  const double half = 0.5 / w15;
  // Partial derivatives by h_u, h_v, h_uu, h_uv, h_vv, then by a_j through them.
  const double dk[5] = {dk_dw * 2.0 * hu, dk_dw * 2.0 * hv, hvv / w2, -2.0 * huv / w2, huu / w2};
  const double dh[5] = {half * (2.0 * hu * hvv - 2.0 * hv * huv) + dh_dw * 2.0 * hu,
                        half * (2.0 * hv * huu - 2.0 * hu * huv) + dh_dw * 2.0 * hv,
                        half * (1.0 + hv * hv), half * (-2.0 * hu * hv), half * (1.0 + hu * hu)};
  const double chain[5] = {s1, s1, 2.0 * s2, s2, 2.0 * s2};
  Eigen::Matrix<double, 2, 6> jacobian = Eigen::Matrix<double, 2, 6>::Zero();
  for (int j = 0; j < 5; ++j) {
    jacobian(0, j + 1) = dk[j] * chain[j];
    jacobian(1, j + 1) = dh[j] * chain[j];
  }
  return jacobian;
}

}  // namespace

bool LocalFitOptions::Check(std::string* error) const {
  std::ostringstream m;
  if (min_neighbours < 6) {
    m << "LocalFitOptions::min_neighbours = " << min_neighbours << ", must be >= 6 (a quadric has 6 coefficients)";
  } else if (!(sensor_sigma_mm > 0.0) || !std::isfinite(sensor_sigma_mm)) {
    m << "LocalFitOptions::sensor_sigma_mm = " << sensor_sigma_mm << ", must be > 0";
  } else if (!(inlier_sigmas >= 1.0) || !std::isfinite(inlier_sigmas)) {
    m << "LocalFitOptions::inlier_sigmas = " << inlier_sigmas << ", must be >= 1";
  } else if (!(min_inlier_fraction > 0.0 && min_inlier_fraction <= 1.0)) {
    m << "LocalFitOptions::min_inlier_fraction = " << min_inlier_fraction << ", must be in (0, 1]";
  } else if (!(max_rms_sigmas >= 1.0) || !std::isfinite(max_rms_sigmas)) {
    m << "LocalFitOptions::max_rms_sigmas = " << max_rms_sigmas << ", must be >= 1";
  } else {
    return true;
  }
  if (error) *error = m.str();
  return false;
}

const char* ToString(LocalFitStatus status) {
  switch (status) {
    case LocalFitStatus::kOk: return "ok";
    case LocalFitStatus::kTooFewNeighbours: return "too_few_neighbours";
    case LocalFitStatus::kDegenerate: return "degenerate";
    case LocalFitStatus::kPlaneOnly: return "plane_only";
    case LocalFitStatus::kRough: return "rough";
  }
  return "unknown";
}

bool FromString(const std::string& text, LocalFitStatus* status) {
  for (LocalFitStatus s : {LocalFitStatus::kOk, LocalFitStatus::kTooFewNeighbours,
                           LocalFitStatus::kDegenerate, LocalFitStatus::kPlaneOnly,
                           LocalFitStatus::kRough}) {
    if (text == ToString(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

LocalSurfaceEstimate FitLocalSurface(const Eigen::Vector3d& p,
                                     const std::vector<Eigen::Vector3d>& neighbours,
                                     const LocalFitOptions& options) {
  LocalSurfaceEstimate out;
  const std::vector<Eigen::Vector3d>& q = neighbours;
  if (!p.allFinite()) return out;
  thread_local std::vector<char> finite, mask, seed_mask, grown, edge_mask, chosen_mask;
  thread_local std::vector<int> order;
  thread_local std::vector<double> distance2;
  finite.resize(q.size());
  distance2.resize(q.size());
  order.clear();
  for (size_t i = 0; i < q.size(); ++i) {
    finite[i] = q[i].allFinite();
    if (finite[i]) {
      order.push_back(static_cast<int>(i));
      distance2[i] = (q[i] - p).squaredNorm();
    }
  }
  // Nearest first, ties by position. k-NN neighbourhoods arrive sorted already.
  const auto nearer = [&](int a, int b) {
    return distance2[a] < distance2[b] || (distance2[a] == distance2[b] && a < b);
  };
  if (!std::is_sorted(order.begin(), order.end(), nearer)) std::sort(order.begin(), order.end(), nearer);
  const int num_finite = static_cast<int>(order.size());
  const double sigma = options.sensor_sigma_mm;
  const double band = options.inlier_sigmas * sigma;

  // 1. Plain fit on every neighbour, then shrink: enough unless the result is suspect.
  QuadricFit fit;
  mask = finite;
  thread_local FitCache cache;
  cache.Clear();
  if (!cache.Fit(p, q, mask, sigma, &fit)) return out;  // kDegenerate, zero normal
  thread_local std::vector<double> fit_r, alternative_r;  // residuals of fit, of an alternative
  Shrink(p, q, options, 0.0, &cache, &mask, &fit, &fit_r);
  // Cost of the chosen fit, computed when first compared and kept with it.
  double fit_cost = -1.0;
  const auto chosen_cost = [&] {
    if (fit_cost < 0.0) fit_cost = Cost(fit_r, finite, band, sigma);
    return fit_cost;
  };
  // The neighbours the chosen fit was made on. Every fit here is FitMasked's on its mask
  // (Shrink keeps that so), so an alternative on the same mask is the same fit at the same
  // cost, which is not less: it is not costed (on noisy faces, where the chi-square test
  // finds most fits suspect, most alternatives end on the chosen fit's neighbours).
  chosen_mask = mask;
  // alternative_r: the alternative's residuals (Shrink's).
  const auto keep_if_cheaper = [&](const QuadricFit& alternative, const std::vector<char>& alternative_mask) {
    if (alternative_mask == chosen_mask) return;
    const double cost = Cost(alternative_r, finite, band, sigma);
    if (cost < chosen_cost()) {
      fit = alternative;
      fit_cost = cost;
      chosen_mask = alternative_mask;
      fit_r.swap(alternative_r);
    }
  };
  // Seed and growth admit neighbours within kAdmitSigmas only: the first row of a face across
  // an edge lies a few sigma off the plane, and once admitted the quadric bends to keep it.
  const double admit = kAdmitSigmas / options.inlier_sigmas;
  // 2. Suspect (spikes, an edge): the seeded fit - the plane of p's nearest neighbours, one
  // growth step with the quadric, then shrink only; kept when it costs less.
  if (Suspect(fit, num_finite, sigma)) {
    QuadricFit seeded;
    if (SeedMask(p, q, finite, order, admit * band, sigma, &cache, &seed_mask) &&
        cache.Fit(p, q, seed_mask, sigma, &seeded)) {
      thread_local std::vector<double> r;
      Residuals(p, q, seeded, &r);
      const double grow_band = admit * MadBand(r, seed_mask, options);
      grown.resize(q.size());
      for (size_t i = 0; i < q.size(); ++i) grown[i] = finite[i] && std::abs(r[i]) <= grow_band;
      QuadricFit refit;
      if (cache.Fit(p, q, grown, sigma, &refit)) {
        seed_mask.swap(grown);
        seeded = refit;
      }
      Shrink(p, q, options, 0.0, &cache, &seed_mask, &seeded, &alternative_r);
      keep_if_cheaper(seeded, seed_mask);
    }
  }
  // 3. Still suspect (the seed straddled an edge): the best plane through p, then shrink with
  // the sensor's band; kept when it costs less.
  if (Suspect(fit, num_finite, sigma)) {
    BestPlaneThroughP(p, q, finite, order, fit.frame.col(2), admit * band, &edge_mask);
    QuadricFit edge_fit;
    if (cache.Fit(p, q, edge_mask, sigma, &edge_fit)) {
      Shrink(p, q, options, band, &cache, &edge_mask, &edge_fit, &alternative_r);
      keep_if_cheaper(edge_fit, edge_mask);
    }
  }

  // 4. Still suspect (steep walls seen at grazing incidence: few scan lines among speckle a
  // fraction of a mm off the surface, where shrinking alone ends on a handful of points that
  // fit too well): one growth step from the chosen fit - every neighbour within the admit band
  // of it, refit, shrink with the sensor's band - kept when it costs less.
  if (Suspect(fit, num_finite, sigma)) {
    grown.resize(q.size());
    for (size_t i = 0; i < q.size(); ++i) grown[i] = finite[i] && std::abs(fit_r[i]) <= admit * band;
    QuadricFit regrown;
    if (cache.Fit(p, q, grown, sigma, &regrown)) {
      Shrink(p, q, options, band, &cache, &grown, &regrown, &alternative_r);
      keep_if_cheaper(regrown, grown);
    }
  }

  const SurfaceDifferential diff = DifferentialAt(p, fit, fit.a);
  out.normal = diff.normal;
  out.neighbours_used = fit.used;
  {
    const double dof = fit.used - (fit.plane_only ? 3 : 6);
    // chi-square(dof) < 0.1 dof: probability < 1e-5 for dof >= 10 (rms below 0.32 sigma).
    out.below_noise = dof >= 3 && fit.rss / (sigma * sigma) < 0.1 * dof;
  }
  out.fit_rms_mm = std::sqrt(fit.rss / std::max(1, fit.used));
  out.point_residual_mm = -fit.a(0) * fit.frame.col(2).dot(diff.normal);
  if (fit.plane_only) {
    out.status = LocalFitStatus::kPlaneOnly;
    return out;
  }
  out.gaussian_curvature = diff.gaussian_curvature;
  out.mean_curvature = diff.mean_curvature;
  // Standard errors by first-order propagation of the coefficient covariance
  // s^2 (A^T A)^-1, s^2 = max(sensor variance, residual variance).
  const int dof = std::max(1, fit.used - 6);
  const double s2 = std::max(options.sensor_sigma_mm * options.sensor_sigma_mm, fit.rss / dof);
  const Eigen::Matrix<double, 2, 6> jacobian = CurvatureJacobian(fit);
  const Eigen::Matrix<double, 6, 2> solved = fit.normal.Solve<2>(jacobian.transpose());
  const Eigen::Matrix2d cov = s2 * jacobian * solved;
  out.gaussian_curvature_sigma = std::sqrt(std::max(0.0, cov(0, 0)));
  out.mean_curvature_sigma = std::sqrt(std::max(0.0, cov(1, 1)));
  if (fit.used < options.min_neighbours || fit.used < options.min_inlier_fraction * num_finite) {
    out.status = LocalFitStatus::kTooFewNeighbours;
  } else if (out.fit_rms_mm > options.max_rms_sigmas * sigma) {
    out.status = LocalFitStatus::kRough;
  } else {
    out.status = LocalFitStatus::kOk;
  }
  return out;
}

}  // namespace cadinspect
