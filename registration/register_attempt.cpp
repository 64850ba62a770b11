#include "registration/register_attempt.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/logging.h"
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

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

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
  const MinimalSubsetResult hb = RunMinimalSubsetLmeds(o.high_breakdown, coarse, score, a.pose, judge_radius, rng);
  a.high_breakdown_median_mm = hb.median_mm;
  a.high_breakdown_subsets = hb.subsets;
  if (std::isfinite(hb.scale_mm)) {
    a.pose = hb.cad_from_scan;
    s = hb.scale_mm;
  }
  // The M-estimator on the tessellation and the exact surface (inlier_refinement.h).
  const int num_faces = fine.NumFaces();
  a.fit_faces = AlignmentMask(o.alignment_face_ids, num_faces);
  InlierRefinementResult refined =
      RefineOnInliers(o.refinement, coarse, fine, refine, a.pose, s, a.fit_faces, progress);
  a.iterations = refined.iterations;
  // Faces whose points sit together off the surface leave the fit and are measured against
  // the pose fitted on the rest, until the excluded set settles (face_offsets.h).
  std::vector<int> excluded;
  std::vector<FaceOffset> offsets;
  for (int round = 0; !refined.cancelled && std::isfinite(refined.scale_mm); ++round) {
    offsets = MeasureFaceOffsets(fine, score, refined.cad_from_scan, o.exclusion.search_distance_mm);
    const std::vector<int> next = FacesToExclude(o.exclusion, offsets, excluded, refined.scale_mm, a.fit_faces);
    if (next == excluded || round == o.exclusion.max_rounds) break;
    excluded = next;
    CI_LOG(kDebug) << "registration: " << excluded.size() << " face(s) excluded from the fit";
    refined = RefineOnInliers(o.refinement, fine, fine, refine, refined.cad_from_scan, refined.scale_mm,
                              Without(AlignmentMask(o.alignment_face_ids, num_faces), excluded, num_faces),
                              progress);
    a.iterations += refined.iterations;
  }
  a.cancelled = refined.cancelled;
  if (a.cancelled) return a;
  a.fit_faces = Without(a.fit_faces, excluded, num_faces);
  for (const FaceOffset& f : offsets) {
    if (std::binary_search(excluded.begin(), excluded.end(), f.face_id)) a.excluded_faces.push_back(f);
  }
  a.pose = refined.cad_from_scan;
  a.converged = refined.converged;
  a.scale_mm = refined.scale_mm;
  if (refined.converged) {
    a.refine_hits.swap(refined.hits);
    a.refine_radius_mm = refined.search_radius_mm;
  }
  a.refine_seconds = SecondsSince(refine_start);
  return a;
}

}  // namespace cadinspect
