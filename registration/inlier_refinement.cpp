#include "registration/inlier_refinement.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "registration/icp.h"
#include "registration/linearised_pass.h"
#include "registration/point_to_plane.h"
#include "registration/robust_scale.h"

namespace cadinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Floor of the scale in thresholds, mm: a noise-free synthetic scan fitted exactly has s = 0.
constexpr double kMinScaleMm = 1e-9;
// Fewest weighted pairs a step is solved from: 6 degrees of freedom plus one.
constexpr size_t kMinFitPairs = 7;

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
  if (!(tukey_factor > 0.0 && tukey_factor <= 2.0 * inlier_factor)) {
    return fail("tukey_factor", tukey_factor, "in (0, 2 inlier_factor] (the passes search to 2 inlier_factor s)");
  }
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
                                       const RigidTransform& start, double start_scale_mm, const FaceMask& fit_faces,
                                       Progress* progress) {
  InlierRefinementResult res;
  res.cad_from_scan = start;
  double s = start_scale_mm;
  const size_t n = refine.size();
  const double rho = SampleScale(refine);
  Eigen::Vector3d centre_in_scan = Eigen::Vector3d::Zero();
  for (const auto& p : refine) centre_in_scan += p;
  centre_in_scan /= static_cast<double>(std::max<size_t>(1, n));
  std::vector<double> r(n), majority;
  std::vector<Eigen::Vector3d> moved(n);
  std::vector<uint8_t> counts(n, 0);  // found, on a fitted face: in the scale and the fit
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
      const double radius = 2.0 * std::max(o.inlier_factor * s, kMinScaleMm);
      const RigidTransform pass_pose = res.cad_from_scan;
      tbb::parallel_for(size_t{0}, n, [&](size_t i) { moved[i] = pass_pose * refine[i]; });
      surface.Closest(moved, radius, &res.hits);
      res.search_radius_mm = radius;
      ++res.passes;
      const LinearisedPass lp = Linearise(refine, pass_pose, res.hits);
      for (size_t i = 0; i < n; ++i) counts[i] = lp.found[i] && FaceTakesPart(fit_faces, lp.face_id[i]);
      // Rounds of iteratively reweighted least squares on this pass's linearised distances,
      // from the pass pose (x = 0): each round takes the majority's scale s of the current
      // distances (robust_scale.h: at most half the points may lie anywhere, and s does not
      // grow with them) and Tukey weights within tukey_factor * s. Weights chosen at a pose
      // that is still off favour the points agreeing with it: one round only goes part of the
      // way (about a factor 3-4), which is why the rounds repeat; they stop when a step moves
      // the part by less than a tenth of the settling distance. The linearisation errs by about
      // motion^2 / (2 x radius of curvature), ~1e-6 mm for a 0.005 mm motion on a 10 mm
      // radius, and the next pass removes it: the refinement only ends after a pass whose
      // rounds barely move the part (< settle * s), where the linearised distances are the
      // exact ones to ~1e-11 mm.
      Vector6d x = Vector6d::Zero();
      double pass_scale = s;
      RigidTransform delta;  // D(x) about lp.centre
      bool stuck = false;
      for (int round = 0; round <= o.max_rounds_per_pass; ++round) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
          for (size_t i = range.begin(); i != range.end(); ++i) {
            r[i] = round == 0 ? (lp.found[i] ? res.hits[i].distance_mm : kInf) : lp.Distance(i, x);
          }
        });
        majority.clear();
        for (size_t i = 0; i < n; ++i) {
          if (counts[i]) majority.push_back(r[i]);
        }
        s = MajorityScale(majority, o.inlier_factor);
        if (round == 0) pass_scale = s;
        if (round == o.max_rounds_per_pass || !std::isfinite(s)) break;
        const double c = std::max(o.tukey_factor * s, kMinScaleMm);
        // Pairs on a face boundary stay out of the fit (Turk and Levoy's boundary rejection):
        // clutter touching the part (a fixture plate flush with a face) projects there.
        // Fixed blocks, fixed reduction order: the same sums, and pose, on every run.
        PointToPlaneSystem system = tbb::parallel_deterministic_reduce(
            tbb::blocked_range<size_t>(0, n, 4096), PointToPlaneSystem(lp.centre),
            [&](const tbb::blocked_range<size_t>& range, PointToPlaneSystem acc) {
              for (size_t i = range.begin(); i != range.end(); ++i) {
                if (!counts[i] || !lp.in_fit[i]) continue;
                const double w = TukeyWeight(r[i], c);
                if (!(w > 0.0)) continue;
                const Vector6d& j = lp.jacobian[i];
                acc.jtj.selfadjointView<Eigen::Upper>().rankUpdate(j, w);
                acc.jtr += w * lp.r0[i] * j;
                acc.sum_w += w;
                acc.sum_wr2 += w * lp.r0[i] * lp.r0[i];
                ++acc.count;
              }
              return acc;
            },
            [](PointToPlaneSystem a, const PointToPlaneSystem& b) {
              a.Merge(b);
              return a;
            });
        // system is sum w (r0 + J x)^2 at x = 0: its solution is the weighted least-squares
        // pose for these weights, not a step from the previous round's.
        if (system.count < kMinFitPairs || !SolvePointToPlaneParameters(system, &x)) {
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
