#include "registration/minimal_subset_lmeds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "registration/linearised_pass.h"
#include "registration/lmeds_icp.h"
#include "registration/robust_scale.h"
#include "registration/surface_model.h"

namespace cadinspect {
namespace {

constexpr int kSubsetSize = 6;  // point-to-plane constraints that fix a rigid motion
constexpr double kInf = std::numeric_limits<double>::infinity();
// Floor of the Tukey constant, mm: a noise-free synthetic scan fitted exactly has s = 0.
constexpr double kMinScaleMm = 1e-9;

// Median of Distance(i, x) over the pairs idx of lp (buffer reused).
double MedianDistance(const LinearisedPass& lp, const std::vector<size_t>& idx, const Vector6d& x,
                      std::vector<double>* buffer) {
  buffer->resize(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) (*buffer)[k] = lp.Distance(idx[k], x);
  const auto mid = buffer->begin() + static_cast<std::ptrdiff_t>(idx.size() / 2);
  std::nth_element(buffer->begin(), mid, buffer->end());
  return *mid;
}

// The motion x solving the subset's 6 constraints r0 + J x = 0 in least squares, directions
// the subset does not fix left at 0 (rho: RMS radius scaling the rotation columns).
Vector6d SolveSubset(const LinearisedPass& lp, const size_t* subset, double rho, double min_relative) {
  Eigen::Matrix<double, kSubsetSize, 6> a;
  Eigen::Matrix<double, kSubsetSize, 1> b;
  for (int k = 0; k < kSubsetSize; ++k) {
    const Vector6d& j = lp.jacobian[subset[k]];
    a.row(k) << j.head<3>().transpose() / rho, j.tail<3>().transpose();
    b(k) = -lp.r0[subset[k]];
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, kSubsetSize, 6>> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d sv = svd.singularValues();
  Vector6d y = Vector6d::Zero();
  if (!(sv(0) > 0.0)) return y;
  const Vector6d ub = svd.matrixU().transpose() * b;
  for (int k = 0; k < 6; ++k) {
    if (sv(k) > min_relative * sv(0)) y(k) = ub(k) / sv(k);
  }
  Vector6d x = svd.matrixV() * y;
  x.head<3>() /= rho;
  return x;
}

// Sum of Tukey's rho (1 - w^(3/2) scaled to [0, 1]: 0 at r = 0, 1 beyond c) over the pairs
// idx at motion x: the M-estimator's objective, which counts a point off the surface once,
// however far off, so that of two motions each fitting most points the one that fits more wins.
double TukeyCost(const LinearisedPass& lp, const std::vector<size_t>& idx, const Vector6d& x, double c) {
  double cost = 0.0;
  for (size_t i : idx) {
    const double u = lp.Distance(i, x) / c;
    if (!(u < 1.0)) {
      cost += 1.0;
      continue;
    }
    const double v = 1.0 - u * u;
    cost += 1.0 - v * v * v;
  }
  return cost;
}

// Local optimisation of a motion: iteratively reweighted least squares with Tukey weights
// within c (about the pass pose, so x is absolute, not a step).
Vector6d Polish(const LinearisedPass& lp, const std::vector<size_t>& near, Vector6d x, double c, int rounds) {
  for (int round = 0; round < rounds; ++round) {
    PointToPlaneSystem system(lp.centre);
    for (size_t i : near) {
      const double w = TukeyWeight(lp.Distance(i, x), c);
      if (!(w > 0.0)) continue;
      const Vector6d& j = lp.jacobian[i];
      system.jtj.selfadjointView<Eigen::Upper>().rankUpdate(j, w);
      system.jtr += w * lp.r0[i] * j;
      system.sum_w += w;
      ++system.count;
    }
    Vector6d next;
    if (system.count <= static_cast<size_t>(kSubsetSize) || !SolvePointToPlaneParameters(system, &next)) break;
    x = next;
  }
  return x;
}

}  // namespace

bool MinimalSubsetOptions::Check(std::string* error) const {
  auto fail = [&](const char* field, double value, const char* rule) {
    std::ostringstream m;
    m << "MinimalSubsetOptions::" << field << " = " << value << ", must be " << rule;
    *error = m.str();
    return false;
  };
  if (!(max_outlier_fraction > 0.0 && max_outlier_fraction < 1.0)) {
    return fail("max_outlier_fraction", max_outlier_fraction, "in (0, 1)");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) return fail("confidence", confidence, "in (0, 1)");
  if (rank_points < 100) return fail("rank_points", rank_points, ">= 100");
  if (finalists < 1) return fail("finalists", finalists, ">= 1");
  if (!(min_relative_singular_value > 0.0 && min_relative_singular_value < 1.0)) {
    return fail("min_relative_singular_value", min_relative_singular_value, "in (0, 1)");
  }
  if (!(inlier_factor > 0.0) || !std::isfinite(inlier_factor)) return fail("inlier_factor", inlier_factor, "> 0");
  if (!(tukey_factor > 0.0) || !std::isfinite(tukey_factor)) return fail("tukey_factor", tukey_factor, "> 0");
  if (polish_rounds < 0) return fail("polish_rounds", polish_rounds, ">= 0");
  return true;
}

MinimalSubsetResult RunMinimalSubsetLmeds(const MinimalSubsetOptions& o, const SurfaceModel& surface,
                                          const std::vector<Eigen::Vector3d>& points, const RigidTransform& start,
                                          double search_radius_mm, const FaceMask& fit_faces, Rng* rng) {
  MinimalSubsetResult res;
  res.cad_from_scan = start;
  std::vector<Eigen::Vector3d> moved(points.size());
  tbb::parallel_for(size_t{0}, points.size(), [&](size_t i) { moved[i] = start * points[i]; });
  std::vector<SurfacePoint> hits;
  surface.Closest(moved, search_radius_mm, &hits);
  const LinearisedPass lp = Linearise(points, start, hits);
  std::vector<size_t> near;
  for (size_t i = 0; i < lp.size(); ++i) {
    if (lp.in_fit[i] && FaceTakesPart(fit_faces, lp.face_id[i])) near.push_back(i);
  }
  res.near_points = near.size();
  if (near.size() <= static_cast<size_t>(kSubsetSize)) return res;
  double rho2 = 0.0;
  for (size_t i : near) rho2 += (moved[i] - lp.centre).squaredNorm();
  const double rho = std::sqrt(rho2 / static_cast<double>(near.size()));
  if (!(rho > 0.0)) return res;

  const double clean = std::pow(1.0 - o.max_outlier_fraction, kSubsetSize);
  const int num_subsets = static_cast<int>(std::ceil(std::log1p(-o.confidence) / std::log1p(-clean)));
  std::vector<size_t> subsets(static_cast<size_t>(num_subsets) * kSubsetSize);
  for (int t = 0; t < num_subsets; ++t) {
    const std::vector<size_t> pick = SampleIndices(near.size(), kSubsetSize, rng);
    for (int k = 0; k < kSubsetSize; ++k) subsets[static_cast<size_t>(t) * kSubsetSize + k] = near[pick[k]];
  }
  std::vector<size_t> rank = near;
  if (rank.size() > static_cast<size_t>(o.rank_points)) {
    std::vector<size_t> pick = SampleIndices(near.size(), static_cast<size_t>(o.rank_points), rng);
    std::sort(pick.begin(), pick.end());
    rank.clear();
    for (size_t k : pick) rank.push_back(near[k]);
  }
  res.subsets = num_subsets;

  // Every subset's motion ranked by its median distance over the rank points: the median
  // breaks down only beyond half the points off, and the best median gives the majority's
  // scale. Medians barely tell apart two motions that each fit most points (the truth, and a
  // shift that fits a defective face instead of the faces opposite), so the finalists are
  // chosen, and the winner, by Tukey's objective at that scale.
  std::vector<Vector6d> motion(static_cast<size_t>(num_subsets));
  std::vector<double> ranked(static_cast<size_t>(num_subsets));
  tbb::parallel_for(tbb::blocked_range<int>(0, num_subsets, 8), [&](const tbb::blocked_range<int>& range) {
    std::vector<double> buffer;
    for (int t = range.begin(); t != range.end(); ++t) {
      const size_t ti = static_cast<size_t>(t);
      motion[ti] = SolveSubset(lp, &subsets[ti * kSubsetSize], rho, o.min_relative_singular_value);
      ranked[ti] = MedianDistance(lp, rank, motion[ti], &buffer);
    }
  });
  std::vector<double> start_buffer;
  const double start_median = MedianDistance(lp, rank, Vector6d::Zero(), &start_buffer);
  const double best_median = std::min(start_median, *std::min_element(ranked.begin(), ranked.end()));
  const double c = std::max(o.tukey_factor * RobustScale(best_median * best_median, rank.size()), kMinScaleMm);
  tbb::parallel_for(size_t{0}, motion.size(), [&](size_t t) { ranked[t] = TukeyCost(lp, rank, motion[t], c); });
  std::vector<size_t> order(motion.size());
  std::iota(order.begin(), order.end(), size_t{0});
  const size_t num_final = std::min(order.size(), static_cast<size_t>(o.finalists));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(num_final), order.end(),
                    [&](size_t a, size_t b) { return ranked[a] < ranked[b] || (ranked[a] == ranked[b] && a < b); });

  // The start pose competes too; each finalist after its local optimisation (on the rank points),
  // scored on every near point.
  std::vector<Vector6d> final_motion(1 + num_final, Vector6d::Zero());
  std::vector<double> final_cost(final_motion.size(), kInf);
  tbb::parallel_for(size_t{0}, final_motion.size(), [&](size_t k) {
    const Vector6d x = k == 0 ? Vector6d::Zero() : motion[order[k - 1]];
    final_motion[k] = Polish(lp, rank, x, c, o.polish_rounds);
    final_cost[k] = TukeyCost(lp, near, final_motion[k], c);
  });
  size_t best = 0;
  for (size_t k = 1; k < final_cost.size(); ++k) {
    if (final_cost[k] < final_cost[best]) best = k;
  }
  std::vector<double> buffer;
  res.median_mm = MedianDistance(lp, near, final_motion[best], &buffer);
  res.moved = best != 0;
  res.cad_from_scan = MotionAbout(lp.centre, final_motion[best]) * start;
  std::vector<double> distances(near.size());
  for (size_t k = 0; k < near.size(); ++k) distances[k] = lp.Distance(near[k], final_motion[best]);
  res.scale_mm = MajorityScale(std::move(distances), o.inlier_factor);
  return res;
}

}  // namespace cadinspect
