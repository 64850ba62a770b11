#include "registration/register_attempt.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/logging.h"
#include "common/stopwatch.h"
#include "registration/defect_hypotheses.h"
#include "registration/icp.h"
#include "registration/inlier_refinement.h"
#include "registration/lmeds_icp.h"
#include "registration/minimal_subset_lmeds.h"

namespace cadinspect {
namespace {

// Floor of every inlier threshold, mm: a zero scale (a noise-free synthetic scan fitted
// exactly) must not reject every point.
constexpr double kMinThresholdMm = 1e-9;
// Fewest pairs a rigid fit is attempted on: 6 degrees of freedom plus one.
constexpr size_t kMinFitPairs = 7;

// The points of the set within max_distance_mm of the surface at pose.
std::vector<Eigen::Vector3d> Near(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                                  const RigidTransform& pose, double max_distance_mm) {
  std::vector<Eigen::Vector3d> moved(points.size());
  tbb::parallel_for(size_t{0}, points.size(), [&](size_t i) { moved[i] = pose * points[i]; });
  std::vector<SurfacePoint> hits;
  surface.Closest(moved, max_distance_mm, &hits);
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < points.size(); ++i) {
    if (hits[i].found) out.push_back(points[i]);
  }
  return out;
}

// The alignment faces as a mask over the surface's faces (empty: every face).
FaceMask AlignmentMask(const std::vector<int>& face_ids, int num_faces) {
  if (face_ids.empty()) return {};
  FaceMask mask(static_cast<size_t>(std::max(num_faces, *std::max_element(face_ids.begin(), face_ids.end())) + 1), 0);
  for (int id : face_ids) mask[static_cast<size_t>(id)] = 1;
  return mask;
}

// base without the excluded faces.
FaceMask Without(FaceMask base, const std::vector<int>& excluded, int num_faces) {
  if (excluded.empty()) return base;
  if (base.empty()) base.assign(static_cast<size_t>(num_faces) + 1, 1);
  for (int id : excluded) {
    if (static_cast<size_t>(id) < base.size()) base[static_cast<size_t>(id)] = 0;
  }
  return base;
}

// One explanation of the scan: a pose fitted without some faces, and every face's offset there.
struct Fit {
  RigidTransform pose;
  double scale_mm = std::numeric_limits<double>::infinity();
  std::vector<int> excluded;  // sorted face ids
  std::vector<FaceOffset> offsets;
  InlierRefinementResult refined;
  int iterations = 0;
};

// The M-estimator on fit_points from start (scale s) without the faces of excluded, then rounds
// of (measure every face on score, exclude those whose points sit together off the surface,
// refit on the rest) until the excluded set settles (face_offsets.h). first may be &fine.
Fit Refit(const RegistrationOptions& o, const SurfaceModel& first, const SurfaceModel& fine,
          const std::vector<Eigen::Vector3d>& score, const std::vector<Eigen::Vector3d>& fit_points,
          const RigidTransform& start, double s, const FaceMask& base, std::vector<int> excluded, Progress* progress) {
  const int num_faces = fine.NumFaces();
  Fit f;
  f.refined = RefineOnInliers(o.refinement, first, fine, fit_points, start, s, Without(base, excluded, num_faces),
                              progress);
  f.iterations = f.refined.iterations;
  for (int round = 0; !f.refined.cancelled && std::isfinite(f.refined.scale_mm); ++round) {
    f.offsets = MeasureFaceOffsets(fine, score, f.refined.cad_from_scan, o.exclusion.search_distance_mm);
    const std::vector<int> next = FacesToExclude(o.exclusion, f.offsets, excluded, f.refined.scale_mm, base);
    if (next == excluded || round == o.exclusion.max_rounds) break;
    excluded = next;
    CI_LOG(kDebug) << "registration: " << excluded.size() << " face(s) excluded from the fit";
    f.refined = RefineOnInliers(o.refinement, fine, fine, fit_points, f.refined.cad_from_scan, f.refined.scale_mm,
                                Without(base, excluded, num_faces), progress);
    f.iterations += f.refined.iterations;
  }
  f.pose = f.refined.cad_from_scan;
  f.scale_mm = f.refined.scale_mm;
  f.excluded = std::move(excluded);
  return f;
}

std::vector<FaceOffset> ExcludedOffsets(const Fit& f) {
  std::vector<FaceOffset> out;
  for (const FaceOffset& x : f.offsets) {
    if (std::binary_search(f.excluded.begin(), f.excluded.end(), x.face_id)) out.push_back(x);
  }
  return out;
}

// RMS displacement of the points between two poses, mm.
double RmsDisplacement(const std::vector<Eigen::Vector3d>& points, const RigidTransform& a, const RigidTransform& b) {
  double sum2 = 0.0;
  for (const Eigen::Vector3d& p : points) sum2 += (a * p - b * p).squaredNorm();
  return points.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(points.size()));
}

}  // namespace

std::vector<Eigen::Vector3d> Gather(const std::vector<Eigen::Vector3d>& points, const std::vector<size_t>& idx) {
  std::vector<Eigen::Vector3d> out(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) out[i] = points[idx[i]];
  return out;
}

Attempt RegisterFrom(const RegistrationOptions& o, const SurfaceModel& coarse, const SurfaceModel& fine,
                     const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& score,
                     const std::vector<Eigen::Vector3d>& refine, const RigidTransform& start, Rng* rng,
                     Progress* progress) {
  Attempt a;
  const auto lmeds_start = std::chrono::steady_clock::now();
  const LmedsResult lmeds = RunLmedsIcp(o.lmeds, coarse, points, score, start, rng, progress);
  a.lmeds_seconds = SecondsSince(lmeds_start);
  const auto refine_start = std::chrono::steady_clock::now();
  a.pose = lmeds.cad_from_scan;
  a.lmeds_score_mm2 = lmeds.score_mm2;
  a.lmeds_trials = lmeds.trials;
  a.cancelled = lmeds.cancelled;
  if (a.cancelled || !std::isfinite(lmeds.score_mm2)) return a;
  // Paper §4.1: s from the LMedS median over the whole (scoring) set.
  double s = RobustScale(lmeds.score_mm2, score.size());
  // How far from the surface a point may lie and still take part in the high-breakdown stage:
  // at least as far as defects are measured (exclusion.search_distance_mm), so that the points
  // a defect-free hypothesis would fit are there to vote for it, and at least twice the LMedS
  // stage's inlier threshold, whose median spans whatever misfit the majority still has.
  const double judge_radius =
      std::max(2.0 * std::max(o.lmeds.inlier_factor * s, kMinThresholdMm), o.exclusion.search_distance_mm);
  // Paper §4 step 3: least-squares (Horn, point-to-point) ICP on the inliers, on a subset:
  // up to inlier_icp_max_points random inliers, taken from the scoring set (itself a random
  // subset).
  std::vector<Eigen::Vector3d> p2p = Near(coarse, score, a.pose, std::max(o.lmeds.inlier_factor * s, kMinThresholdMm));
  if (p2p.size() >= kMinFitPairs) {
    const size_t most = static_cast<size_t>(o.inlier_icp_max_points);
    if (p2p.size() > most) p2p = Gather(p2p, SampleIndices(p2p.size(), most, rng));
    a.pose = RunIcp(o.inlier_icp, IcpMetric::kPointToPoint, coarse, p2p, a.pose).cad_from_scan;
  }
  // Those inliers still hold whatever the LMedS median let in (a face machined 0.3 mm too deep
  // with 30 % of the points): minimal subsets find the majority's pose and its scale.
  const FaceMask base = AlignmentMask(o.alignment_face_ids, fine.NumFaces());
  const MinimalSubsetResult hb =
      RunMinimalSubsetLmeds(o.high_breakdown, coarse, score, a.pose, judge_radius, base, rng);
  a.high_breakdown_median_mm = hb.median_mm;
  a.high_breakdown_subsets = hb.subsets;
  if (std::isfinite(hb.scale_mm)) {
    a.pose = hb.cad_from_scan;
    s = hb.scale_mm;
  }
  // The M-estimator on the tessellation and the exact surface (inlier_refinement.h), with the
  // faces whose points sit together off the surface left out.
  Fit best = Refit(o, coarse, fine, score, refine, a.pose, s, base, {}, progress);
  a.iterations = best.iterations;
  // When that fit leaves faces off, the largest faces are each tried as the defect instead
  // (defect_hypotheses.h), on the scoring set: the high-breakdown stage without the face, the
  // M-estimator and the exclusion rounds from there. All are scored at the first fit's scale.
  if (!best.refined.cancelled && std::isfinite(best.scale_mm) &&
      LeavesFacesOff(o.exclusion, best.offsets, best.excluded, best.scale_mm)) {
    const double c = std::max(o.refinement.tukey_factor * best.scale_mm, kMinThresholdMm);
    const double radius = o.exclusion.search_distance_mm;
    std::vector<double> best_cost = ExplanationCosts(fine, score, best.pose, radius, ExcludedOffsets(best), c);
    bool from_hypothesis = false;
    std::vector<std::pair<Fit, std::vector<double>>> others;
    for (int face : CandidateDefectFaces(o.defects, best.offsets, best.excluded, base)) {
      const MinimalSubsetResult h = RunMinimalSubsetLmeds(o.high_breakdown, coarse, score, best.pose, judge_radius,
                                                          Without(base, {face}, fine.NumFaces()), rng);
      a.high_breakdown_subsets += h.subsets;
      if (!std::isfinite(h.scale_mm)) continue;
      Fit f = Refit(o, coarse, fine, score, score, h.cad_from_scan, h.scale_mm, base, {face}, progress);
      a.iterations += f.iterations;
      if (f.refined.cancelled) {
        best.refined.cancelled = true;
        break;
      }
      if (!std::isfinite(f.scale_mm) || f.excluded == best.excluded) continue;
      std::vector<double> cost = ExplanationCosts(fine, score, f.pose, radius, ExcludedOffsets(f), c);
      const CostDifference d = CompareCosts(cost, best_cost);
      CI_LOG(kDebug) << "registration: face " << face << " as the defect: cost " << d.sum << " +- "
                     << d.standard_error << " against the best so far";
      if (d.sum < 0.0) {
        others.emplace_back(std::move(best), std::move(best_cost));
        best = std::move(f);
        best_cost = std::move(cost);
        from_hypothesis = true;
      } else {
        others.emplace_back(std::move(f), std::move(cost));
      }
    }
    // Another explanation as good as the best, with a clearly different pose: the scan cannot
    // tell which faces are the defects.
    for (const auto& [f, cost] : others) {
      const CostDifference d = CompareCosts(cost, best_cost);
      if (d.sum <= o.defects.tie_sigmas * d.standard_error && f.excluded != best.excluded &&
          RmsDisplacement(score, f.pose, best.pose) > best.scale_mm) {
        a.ambiguous_defect = true;
        a.alternative_pose = f.pose;
        a.alternative_excluded = ExcludedOffsets(f);
        break;
      }
    }
    // The winner's pose from the scoring set, refitted on the refinement set.
    if (from_hypothesis && !best.refined.cancelled) {
      Fit f = Refit(o, fine, fine, score, refine, best.pose, best.scale_mm, base, best.excluded, progress);
      a.iterations += f.iterations;
      best = std::move(f);
    }
  }
  a.cancelled = best.refined.cancelled;
  if (a.cancelled) return a;
  a.fit_faces = Without(base, best.excluded, fine.NumFaces());
  a.excluded_faces = ExcludedOffsets(best);
  a.unexplained_faces = UnexplainedFaces(o.exclusion, best.offsets, best.excluded, best.scale_mm, base);
  a.pose = best.pose;
  a.converged = best.refined.converged;
  a.scale_mm = best.scale_mm;
  if (best.refined.converged) {
    a.refine_hits.swap(best.refined.hits);
    a.refine_radius_mm = best.refined.search_radius_mm;
  }
  a.refine_seconds = SecondsSince(refine_start);
  return a;
}

}  // namespace cadinspect
