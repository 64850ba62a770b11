#include "registration/inlier_refinement.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "registration/icp.h"
#include "registration/lmeds_icp.h"
#include "registration/point_to_plane.h"

namespace cadinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One pass's pairs, linearised: at the pass pose point i sits at x_i with foot q_i and normal
// n_i; after a small motion D(x) (point_to_plane.h, about centre) its signed distance to the
// tangent plane is r0_i + J_i x, J_i = [(x_i - c) x n_i, n_i]. across2_i is the squared part of
// its offset that is not along n_i (a foot on a triangle edge or a trimming boundary): held at
// its pass value, so that the linearised distance sqrt((r0 + J x)^2 + across2) is the exact
// distance at x = 0.
struct LinearisedPass {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Vector6d> jacobian;
  std::vector<double> r0, across2;
  std::vector<uint8_t> found, in_fit;  // in_fit: may enter the fit (not on a face boundary)
};

LinearisedPass Linearise(const std::vector<Eigen::Vector3d>& refine, const RigidTransform& pose,
                         const std::vector<SurfacePoint>& hits) {
  LinearisedPass lp;
  const size_t n = refine.size();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    if (hits[i].found) sum += hits[i].point, ++count;
  }
  lp.centre = count ? Eigen::Vector3d(sum / static_cast<double>(count)) : Eigen::Vector3d::Zero();
  lp.jacobian.resize(n);
  lp.r0.assign(n, kInf);
  lp.across2.assign(n, 0.0);
  lp.found.assign(n, 0);
  lp.in_fit.assign(n, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const SurfacePoint& h = hits[i];
      if (!h.found) continue;
      const Eigen::Vector3d x = pose * refine[i];
      lp.jacobian[i].head<3>() = (x - lp.centre).cross(h.normal);
      lp.jacobian[i].tail<3>() = h.normal;
      lp.r0[i] = h.normal.dot(x - h.point);
      lp.across2[i] = std::max(0.0, h.distance_mm * h.distance_mm - lp.r0[i] * lp.r0[i]);
      lp.found[i] = 1;
      lp.in_fit[i] = h.on_boundary ? 0 : 1;
    }
  });
  return lp;
}

double MedianSquared(std::vector<double> d) {
  if (d.empty()) return kInf;
  const size_t k = d.size() / 2;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  return d[k] * d[k];
}

// Largest motion of the part under delta (CAD frame): the shift of its centre plus the turn
// over its RMS radius rho.
double Motion(const RigidTransform& delta, const Eigen::Vector3d& centre, double rho) {
  return (delta * centre - centre).norm() + delta.RotationAngleDeg() * M_PI / 180.0 * rho;
}

}  // namespace

bool InlierRefinementOptions::Check(std::string* error) const {
  auto fail = [&](const char* field, double value, const char* rule) {
    std::ostringstream m;
    m << "InlierRefinementOptions::" << field << " = " << value << ", must be " << rule;
    *error = m.str();
    return false;
  };
  if (!(inlier_factor > 0.0) || !std::isfinite(inlier_factor)) return fail("inlier_factor", inlier_factor, "> 0");
  if (max_passes < 1) return fail("max_passes", max_passes, ">= 1");
  if (max_rounds_per_pass < 1) return fail("max_rounds_per_pass", max_rounds_per_pass, ">= 1");
  if (!(coarse_settle_fraction > 0.0) || !std::isfinite(coarse_settle_fraction)) {
    return fail("coarse_settle_fraction", coarse_settle_fraction, "finite and > 0");
  }
  if (!(fine_settle_fraction > 0.0) || !std::isfinite(fine_settle_fraction)) {
    return fail("fine_settle_fraction", fine_settle_fraction, "finite and > 0");
  }
  return true;
}

InlierRefinementResult RefineOnInliers(const InlierRefinementOptions& o, const SurfaceModel& coarse,
                                       const SurfaceModel& fine, const std::vector<Eigen::Vector3d>& refine,
                                       const RigidTransform& start, double start_scale_mm, Progress* progress) {
  InlierRefinementResult res;
  res.cad_from_scan = start;
  double s = start_scale_mm;
  const size_t n = refine.size();
  const double rho = SampleScale(refine);
  Eigen::Vector3d centre_in_scan = Eigen::Vector3d::Zero();
  for (const auto& p : refine) centre_in_scan += p;
  centre_in_scan /= static_cast<double>(std::max<size_t>(1, n));
  // Inliers of the last selection: the next round's s is the robust scale of their distances
  // (Rousseeuw's formula; it shrinks to the noise level as the inliers stop containing
  // outliers), computed before the next selection.
  std::vector<uint8_t> inlier;
  std::vector<double> r(n), previous;
  std::vector<Eigen::Vector3d> moved(n);
  const int num_phases = &fine == &coarse ? 1 : 2;
  for (int phase = 0; phase < num_phases; ++phase) {
    const SurfaceModel& surface = phase == 0 ? coarse : fine;
    const bool final_phase = phase + 1 == num_phases;
    const double settle = final_phase ? o.fine_settle_fraction : o.coarse_settle_fraction;
    res.converged = false;
    for (int pass = 0; pass < o.max_passes; ++pass) {
      if (progress && progress->IsCancelled()) {
        res.cancelled = true;
        return res;
      }
      // Searched to twice the inlier threshold: s may grow a little from one pass to the next.
      const double radius = 2.0 * std::max(o.inlier_factor * s, 1e-9);
      const RigidTransform pass_pose = res.cad_from_scan;
      tbb::parallel_for(size_t{0}, n, [&](size_t i) { moved[i] = pass_pose * refine[i]; });
      surface.Closest(moved, radius, &res.hits);
      res.search_radius_mm = radius;
      ++res.passes;
      const LinearisedPass lp = Linearise(refine, pass_pose, res.hits);
      // Rounds on this pass's linearised distances, from the pass pose (x = 0). Each round's
      // inlier set is chosen at a pose that is still off and so favours points agreeing with
      // it: one round only goes part of the way (about a factor 3-4), which is why the rounds
      // repeat; they stop when a step moves the part by less than a tenth of the settling
      // distance. The linearisation errs by about motion^2 / (2 x radius of curvature), ~1e-6
      // mm for a 0.005 mm motion on a 10 mm radius, and the next pass removes it: the
      // refinement only ends after a pass whose rounds barely move the part (< settle * s),
      // where the linearised distances are the exact ones to ~1e-11 mm.
      Vector6d x = Vector6d::Zero();
      double pass_scale = s;
      std::vector<uint8_t> pass_inlier;
      RigidTransform delta;  // D(x) about lp.centre
      bool stuck = false;
      for (int round = 0; round <= o.max_rounds_per_pass; ++round) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
          for (size_t i = range.begin(); i != range.end(); ++i) {
            if (!lp.found[i]) {
              r[i] = kInf;
              continue;
            }
            const double along = lp.r0[i] + lp.jacobian[i].dot(x);
            r[i] = round == 0 ? res.hits[i].distance_mm : std::sqrt(along * along + lp.across2[i]);
          }
        });
        if (!inlier.empty()) {
          previous.clear();
          for (size_t i = 0; i < n; ++i) {
            if (inlier[i]) previous.push_back(r[i]);
          }
          s = RobustScale(MedianSquared(previous), previous.size());
        }
        if (round == 0) pass_scale = s;
        if (round == o.max_rounds_per_pass) break;
        const double t = std::max(o.inlier_factor * s, 1e-9);
        inlier.assign(n, 0);
        for (size_t i = 0; i < n; ++i) inlier[i] = r[i] <= t ? 1 : 0;
        if (round == 0) pass_inlier = inlier;
        // Pairs on a face boundary stay out of the fit (Turk and Levoy's boundary rejection):
        // clutter touching the part (a fixture plane flush with a face) projects there.
        // Fixed blocks, fixed reduction order: the same sums, and pose, on every run.
        PointToPlaneSystem system = tbb::parallel_deterministic_reduce(
            tbb::blocked_range<size_t>(0, n, 4096), PointToPlaneSystem(lp.centre),
            [&](const tbb::blocked_range<size_t>& range, PointToPlaneSystem acc) {
              for (size_t i = range.begin(); i != range.end(); ++i) {
                if (!inlier[i] || !lp.in_fit[i]) continue;
                const Vector6d& j = lp.jacobian[i];
                acc.jtj.selfadjointView<Eigen::Upper>().rankUpdate(j, 1.0);
                acc.jtr += lp.r0[i] * j;
                acc.sum_w += 1.0;
                acc.sum_wr2 += lp.r0[i] * lp.r0[i];
                ++acc.count;
              }
              return acc;
            },
            [](PointToPlaneSystem a, const PointToPlaneSystem& b) {
              a.Merge(b);
              return a;
            });
        // system is sum (r0 + J x)^2 at x = 0: its solution is the pose of least squares on
        // this inlier set, not a step from the previous round's.
        if (system.count < 7 || !SolvePointToPlaneParameters(system, &x)) {
          stuck = round == 0;
          break;
        }
        const RigidTransform next = MotionAbout(lp.centre, x);
        const double step = Motion(next * delta.Inverse(), pass_pose * centre_in_scan, rho);
        delta = next;
        ++res.iterations;
        if (round > 0 && step < 0.1 * settle * s) break;
      }
      res.cad_from_scan = delta * pass_pose;
      if (progress) progress->Update("registration", 0.5 + 0.2 * phase + 0.2 * (pass + 1) / o.max_passes);
      if (stuck) break;
      // Settled: the rounds after this pass move the part by less than settle * s. On the
      // final surface the result is the pass pose, whose hits and s the caller can reuse as
      // they are; on the tessellation the rounds' pose, where the next surface's pass starts.
      if (Motion(delta, pass_pose * centre_in_scan, rho) < settle * pass_scale) {
        if (final_phase) {
          res.cad_from_scan = pass_pose;
          s = pass_scale;
          inlier.swap(pass_inlier);
        }
        res.converged = true;
        break;
      }
    }
  }
  res.scale_mm = s;
  return res;
}

}  // namespace cadinspect
