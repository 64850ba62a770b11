// RunRegistration: input checks, LMedS-ICP from the initial pose, coarse alignment when that
// is not enough, least-squares refinement on the inliers, covariance and flags.
#include "registration/registration.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>

#include "acquisition/scan.h"
#include "common/logging.h"
#include "common/stopwatch.h"
#include "registration/coarse_alignment.h"
#include "registration/lmeds_icp.h"
#include "registration/point_to_plane.h"
#include "registration/pose_covariance.h"
#include "registration/register_attempt.h"
#include "registration/surface_model.h"

namespace cadinspect {
namespace {

// Fewest points a registration is attempted on: 6 degrees of freedom plus one.
constexpr size_t kMinFitPairs = 7;
// Points per block of the final figures' deterministic reductions: fixed blocks and a fixed
// reduction order make the sums, and so the files, independent of the thread count.
constexpr size_t kReductionBlock = 16384;

using Termination = RegistrationSummary::Termination;

std::string Mm(double v) {
  char b[64];
  std::snprintf(b, sizeof b, v >= 100.0 ? "%.0f" : "%.3g", v);
  return b;
}

// " 3, 7" (or " none") for a message.
std::string FaceList(const std::vector<FaceOffset>& faces) {
  std::string out;
  for (const FaceOffset& f : faces) out += (out.empty() ? " " : ", ") + std::to_string(f.face_id);
  return out.empty() ? " none" : out;
}

// The closest exact-surface point of every point within radius_mm at a.pose on a face the pose
// was fitted on (a.fit_faces), as pointers into
// a.refine_hits (the refinement's last pass, at this pose, when it searched at least as far:
// the same projections) and into *rest (a new pass over the other points). Null: none found.
std::vector<const SurfacePoint*> HitsOfAll(const SurfaceModel& fine, const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<size_t>& refine_index, const Attempt& a,
                                           double radius_mm, std::vector<SurfacePoint>* rest) {
  std::vector<const SurfacePoint*> out;
  out.assign(points.size(), nullptr);
  const bool reuse = !a.refine_hits.empty() && a.refine_hits.size() == refine_index.size() &&
                     radius_mm <= a.refine_radius_mm;
  std::vector<uint8_t> known(points.size(), 0);
  if (reuse) {
    for (size_t k = 0; k < refine_index.size(); ++k) {
      known[refine_index[k]] = 1;
      const SurfacePoint& h = a.refine_hits[k];
      if (h.found && h.distance_mm <= radius_mm && FaceTakesPart(a.fit_faces, h.face_id)) out[refine_index[k]] = &h;
    }
  }
  std::vector<size_t> todo;
  todo.reserve(points.size() - (reuse ? refine_index.size() : 0));
  for (size_t i = 0; i < points.size(); ++i) {
    if (!known[i]) todo.push_back(i);
  }
  std::vector<Eigen::Vector3d> moved(todo.size());
  tbb::parallel_for(size_t{0}, todo.size(), [&](size_t k) { moved[k] = a.pose * points[todo[k]]; });
  fine.Closest(moved, radius_mm, rest);
  for (size_t k = 0; k < todo.size(); ++k) {
    const SurfacePoint& h = (*rest)[k];
    if (h.found && h.distance_mm <= radius_mm && FaceTakesPart(a.fit_faces, h.face_id)) out[todo[k]] = &h;
  }
  return out;
}

// Sums over the inliers for the final figures.
struct InlierSums {
  size_t count = 0;
  double sum2 = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};

// Final figures over every finite point: inlier mask, residuals, covariance, flags.
void Finish(const RegistrationOptions& o, const SurfaceModel& fine, const std::vector<Eigen::Vector3d>& points,
            const std::vector<size_t>& finite_index, const std::vector<size_t>& refine_index, const Attempt& a,
            RegistrationSummary* s) {
  const auto finish_start = std::chrono::steady_clock::now();
  s->cad_from_scan = a.pose;
  s->lmeds_median_mm = std::sqrt(a.lmeds_score_mm2);
  s->lmeds_trials += a.lmeds_trials;
  s->iterations = a.iterations;
  s->robust_scale_mm = a.scale_mm;
  s->high_breakdown_median_mm = a.high_breakdown_median_mm;
  s->high_breakdown_subsets += a.high_breakdown_subsets;
  s->alignment_face_ids = o.alignment_face_ids;
  s->excluded_faces = a.excluded_faces;
  s->termination = a.converged ? Termination::kConverged : Termination::kIterationLimit;
  const double threshold = o.refinement.inlier_factor * a.scale_mm;
  std::vector<SurfacePoint> rest;
  const std::vector<const SurfacePoint*> hits = HitsOfAll(fine, points, refine_index, a, threshold, &rest);
  s->inlier_mask.assign(s->num_points, 0);
  // Distances of the inliers, +inf for the others (which sort after every inlier).
  std::vector<double> d(points.size());
  // Fixed blocks and a fixed reduction order: the figures do not depend on the thread count.
  const tbb::blocked_range<size_t> all(0, points.size(), kReductionBlock);
  const InlierSums sums = tbb::parallel_deterministic_reduce(
      all, InlierSums(),
      [&](const tbb::blocked_range<size_t>& range, InlierSums acc) {
        for (size_t i = range.begin(); i != range.end(); ++i) {
          d[i] = hits[i] ? hits[i]->distance_mm : std::numeric_limits<double>::infinity();
          if (!hits[i]) continue;
          s->inlier_mask[finite_index[i]] = 1;
          ++acc.count;
          acc.sum2 += d[i] * d[i];
          acc.centre += a.pose * points[i];
        }
        return acc;
      },
      [](InlierSums x, const InlierSums& y) {
        x.count += y.count;
        x.sum2 += y.sum2;
        x.centre += y.centre;
        return x;
      });
  s->num_inliers = sums.count;
  s->inlier_fraction = points.empty() ? 0.0 : static_cast<double>(s->num_inliers) / points.size();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  if (sums.count > 0) {
    centre = sums.centre / static_cast<double>(sums.count);
    s->rms_residual_mm = std::sqrt(sums.sum2 / sums.count);
    const auto mid = d.begin() + static_cast<std::ptrdiff_t>(sums.count / 2);
    std::nth_element(d.begin(), mid, d.end());
    s->median_residual_mm = *mid;
  }
  s->outlier_free_sample_probability = OutlierFreeSampleProbability(s->inlier_fraction, o.lmeds.sample_size);
  s->outlier_free_trial_probability =
      OutlierFreeTrialProbability(s->inlier_fraction, o.lmeds.sample_size, s->lmeds_trials);
  // Covariance of the estimate from the pairs the final fit used (the refinement subset).
  // Weights 1/stride make J^T J that of the refinement set's points while taking the residual
  // variance from all inliers.
  const double stride = points.size() > refine_index.size()
                            ? static_cast<double>(points.size()) / refine_index.size() : 1.0;
  struct CovarianceSums {
    PointToPlaneSystem system;
    double rho2 = 0.0;
    size_t used = 0;
  };
  CovarianceSums init{PointToPlaneSystem(centre)};
  CovarianceSums cs = tbb::parallel_deterministic_reduce(
      all, init,
      [&](const tbb::blocked_range<size_t>& range, CovarianceSums acc) {
        for (size_t i = range.begin(); i != range.end(); ++i) {
          if (!hits[i] || hits[i]->on_boundary) continue;
          const Eigen::Vector3d p = a.pose * points[i];
          acc.system.Add(p, hits[i]->point, hits[i]->normal, 1.0 / stride);
          acc.rho2 += (p - centre).squaredNorm();
          ++acc.used;
        }
        return acc;
      },
      [](CovarianceSums x, const CovarianceSums& y) {
        x.system.Merge(y.system);
        x.rho2 += y.rho2;
        x.used += y.used;
        return x;
      });
  PointToPlaneSystem& system = cs.system;
  const double rho2 = cs.rho2;
  const size_t used = cs.used;
  system.sum_wr2 *= stride;
  const RegistrationReliabilityOptions& gate = o.reliability;
  const PoseCovariance cov = ComputePoseCovariance(system, used ? std::sqrt(rho2 / used) : 0.0,
                                                   gate.min_relative_eigenvalue);
  s->covariance = cov.covariance;
  s->covariance_centre_in_cad = centre;
  s->rotation_sigma_deg = cov.rotation_sigma_deg;
  s->translation_sigma_mm = cov.translation_sigma_mm;
  s->relative_eigenvalues = cov.relative_eigenvalues;
  s->flags.clear();
  std::ostringstream why;
  if (s->inlier_fraction < gate.min_inlier_fraction || s->num_inliers < static_cast<size_t>(gate.min_inliers)) {
    s->flags.push_back(RegistrationFlag::kTooFewInliers);
    why << "only " << s->num_inliers << " inliers (" << Mm(100.0 * s->inlier_fraction) << " %); ";
  }
  // The limits: the scan's noise when known, else the fixed ones.
  const bool noise = gate.noise_sigma_mm > 0.0;
  const double max_rms = noise ? gate.max_rms_residual_sigmas * gate.noise_sigma_mm : gate.max_rms_residual_mm;
  const double max_t = noise ? gate.max_pose_sigma_ratio * gate.noise_sigma_mm : gate.max_translation_sigma_mm;
  const double radius = used ? std::sqrt(rho2 / used) : 0.0;
  const double max_r = noise && radius > 0.0 ? max_t / radius * 180.0 / std::acos(-1.0) : gate.max_rotation_sigma_deg;
  if (!(s->rms_residual_mm <= max_rms)) {
    s->flags.push_back(RegistrationFlag::kResidualTooHigh);
    why << "inlier RMS " << Mm(s->rms_residual_mm) << " mm > " << Mm(max_rms) << " mm";
    why << (noise ? " (" + Mm(gate.max_rms_residual_sigmas) + " x the scan's noise sigma " + Mm(gate.noise_sigma_mm) + " mm); " : "; ");
  }
  if (cov.unobservable_dof > 0) {
    s->flags.push_back(RegistrationFlag::kUnobservableDof);
    why << cov.unobservable_dof << " degree(s) of freedom unobservable from this scan; ";
  } else if (!(s->rotation_sigma_deg <= max_r) || !(s->translation_sigma_mm <= max_t)) {
    s->flags.push_back(RegistrationFlag::kUncertainPose);
    why << "1-sigma " << s->rotation_sigma_deg << " deg / " << s->translation_sigma_mm << " mm; ";
  }
  if (!a.converged) {
    s->flags.push_back(RegistrationFlag::kNotConverged);
    why << "final refinement hit its pass cap; ";
  }
  // Faces left out as defects are a minority by construction: carrying more than the share the
  // high-breakdown stage tolerates off, they may as well be the reference and the rest off.
  double excluded_share = 0.0;
  for (const FaceOffset& f : a.excluded_faces) excluded_share += f.share;
  if (excluded_share > o.high_breakdown.max_outlier_fraction || a.ambiguous_defect) {
    s->flags.push_back(RegistrationFlag::kAmbiguousDefect);
    if (a.ambiguous_defect) {
      why << "the fit without face(s)" << FaceList(a.excluded_faces) << " and the one without face(s)"
          << FaceList(a.alternative_excluded) << " explain the scan equally well; ";
    } else {
      why << "the face(s) left out of the fit," << FaceList(a.excluded_faces) << ", carry " << Mm(100.0 * excluded_share)
          << " % of the points; ";
    }
  }
  s->unexplained_faces = a.unexplained_faces;
  if (!a.unexplained_faces.empty()) {
    s->flags.push_back(RegistrationFlag::kUnexplainedFace);
    why << "face(s)";
    for (const FaceOffset& f : a.unexplained_faces) {
      why << (&f == &a.unexplained_faces.front() ? " " : ", ") << f.face_id << " (" << Mm(100.0 * f.share)
          << " % of the points, median " << Mm(f.offset_mm) << " mm, spread " << Mm(f.spread_mm) << " mm)";
    }
    why << " sit off the surface, but not as one offset: neither the pose nor a face offset explains them; ";
  }
  s->has_alternative = a.ambiguous_defect;
  s->alternative_cad_from_scan = a.alternative_pose;
  s->alternative_excluded_faces = a.alternative_excluded;
  std::ostringstream m;
  m << "registered " << points.size() << " points: " << Mm(100.0 * s->inlier_fraction) << " % inliers, RMS "
    << Mm(s->rms_residual_mm) << " mm";
  if (!why.str().empty()) m << "; unreliable: " << why.str().substr(0, why.str().size() - 2);
  s->message = m.str();
  s->lmeds_seconds += a.lmeds_seconds;
  s->refine_seconds += a.refine_seconds;
  s->finish_seconds += SecondsSince(finish_start);
}

// Better = reliable first, then more inliers.
bool Better(const RegistrationSummary& a, const RegistrationSummary& b) {
  if (a.reliable() != b.reliable()) return a.reliable();
  return a.num_inliers > b.num_inliers;
}

}  // namespace

RegistrationSummary RunRegistration(const RegistrationOptions& options, const SurfaceModel& coarse,
                                    const SurfaceModel* fine_or_null, const Scan& scan,
                                    Progress* progress, const RigidTransform& initial_cad_from_scan) {
  const auto start_time = std::chrono::steady_clock::now();
  RegistrationSummary summary;
  auto done = [&](Termination t, const std::string& message) {
    summary.termination = t;
    summary.message = message;
    summary.seconds = SecondsSince(start_time);
    CI_LOG(kInfo) << summary.BriefReport();
    return summary;
  };
  summary.num_points = scan.size();
  summary.inlier_mask.assign(scan.size(), 0);
  std::string error;
  if (!options.Check(&error)) return done(Termination::kBadInput, error);
  try {
    const SurfaceModel& fine = fine_or_null ? *fine_or_null : coarse;
    summary.exact_surface = fine_or_null != nullptr && fine_or_null != &coarse;
    std::vector<size_t> finite_index;
    std::vector<Eigen::Vector3d> points;
    Eigen::AlignedBox3d box;
    finite_index.reserve(scan.points.size());
    points.reserve(scan.points.size());
    for (size_t i = 0; i < scan.points.size(); ++i) {
      if (!scan.points[i].allFinite()) continue;
      finite_index.push_back(i);
      points.push_back(scan.points[i]);
      box.extend(scan.points[i]);
    }
    summary.num_finite_points = points.size();
    summary.cad_extent_mm = coarse.BoundingBox().diagonal().norm();
    if (scan.size() == 0) return done(Termination::kBadInput, "the scan is empty");
    if (points.empty()) {
      return done(Termination::kBadInput,
                  "the scan has no finite point (all " + std::to_string(scan.size()) + " are NaN/Inf)");
    }
    const size_t needed = std::max<size_t>({static_cast<size_t>(options.lmeds.sample_size),
                                            static_cast<size_t>(options.reliability.min_inliers), kMinFitPairs});
    if (points.size() < needed) {
      return done(Termination::kBadInput,
                  "the scan has " + std::to_string(points.size()) + " finite points, fewer than the " +
                      std::to_string(needed) + " needed (sample_size N_S / min_inliers)");
    }
    summary.scan_extent_mm = box.diagonal().norm();
    const double ratio = summary.scan_extent_mm / summary.cad_extent_mm;
    if (!(summary.cad_extent_mm > 0.0)) return done(Termination::kBadInput, "the CAD model is empty");
    if (!(ratio <= options.max_extent_ratio && ratio * options.max_extent_ratio >= 1.0)) {
      return done(Termination::kBadInput, "scan extent " + Mm(summary.scan_extent_mm) +
                                                           " mm vs CAD " + Mm(summary.cad_extent_mm) +
                                                           " mm: check --units");
    }
    Rng rng(options.seed);
    auto subset_index = [&](int k) {
      if (k == 0 || static_cast<size_t>(k) >= points.size()) {
        std::vector<size_t> all(points.size());
        for (size_t i = 0; i < all.size(); ++i) all[i] = i;
        return all;
      }
      return SampleIndices(points.size(), static_cast<size_t>(k), &rng);
    };
    const std::vector<Eigen::Vector3d> score = Gather(points, subset_index(options.score_subset_size));
    const std::vector<size_t> refine_index = subset_index(options.max_refinement_points);
    const std::vector<Eigen::Vector3d> refine = Gather(points, refine_index);
    CI_LOG(kInfo) << "registration: " << points.size() << " points, scoring on " << score.size()
                  << ", refining on " << refine.size();

    auto attempt = [&](const RigidTransform& from, RegistrationSummary* out) {
      const Attempt a = RegisterFrom(options, coarse, fine, points, score, refine, from, &rng, progress);
      if (a.cancelled) return false;
      if (!std::isfinite(a.lmeds_score_mm2) || !std::isfinite(a.scale_mm)) {
        out->termination = Termination::kFailed;
        out->message = "no pose brings the scan near the CAD";
        return true;
      }
      Finish(options, fine, points, finite_index, refine_index, a, out);
      return true;
    };

    bool cancelled = false;
    if (options.coarse_alignment != CoarseAlignmentMode::kAlways) {
      cancelled = !attempt(initial_cad_from_scan, &summary);
    }
    // The LMedS median cannot tell a pose from one that fits all but a minority feature (a
    // block turned so that only its boss misfits), so kAuto always asks the coarse stage too,
    // with the first result as one candidate; the attempt explaining more points wins.
    if (options.coarse_alignment != CoarseAlignmentMode::kNever && !cancelled) {
      const RigidTransform seed_pose = summary.ok() ? summary.cad_from_scan : initial_cad_from_scan;
      const auto coarse_start = std::chrono::steady_clock::now();
      const CoarseAlignmentResult c =
          RunCoarseAlignment(options.coarse, coarse, points, seed_pose, options.seed + 1, progress);
      summary.coarse_seconds = SecondsSince(coarse_start);
      cancelled = c.cancelled;
      if (!cancelled && !c.candidates.empty()) {
        const RigidTransform& best = c.candidates.front().cad_from_scan;
        const PoseError e = ComparePoses(seed_pose, best, box.center());
        const bool same = summary.ok() && IsSamePose(options.coarse, e, summary.cad_extent_mm);
        RegistrationSummary global = summary;
        if (!same) cancelled = !attempt(best, &global);
        global.coarse_alignment_run = true;
        global.coarse_candidates = c.num_starts;
        if (!cancelled && (same || !summary.ok() || Better(global, summary))) {
          summary = std::move(global);
          if (summary.ok() && c.ambiguous) {
            summary.flags.push_back(RegistrationFlag::kAmbiguousPose);
            summary.message += (summary.flags.size() == 1 ? "; unreliable: " : "; ") +
                               std::string("ambiguous pose: ") + c.ambiguity;
          }
        } else {
          summary.coarse_alignment_run = true;
          summary.coarse_candidates = global.coarse_candidates;
          summary.lmeds_trials = global.lmeds_trials;
          summary.lmeds_seconds = global.lmeds_seconds;
          summary.refine_seconds = global.refine_seconds;
          summary.finish_seconds = global.finish_seconds;
        }
      }
    }
    if (cancelled) return done(Termination::kCancelled, "cancelled");
    if (progress) progress->Update("registration", 1.0);
    return done(summary.termination, summary.message);
  } catch (const std::exception& e) {
    return done(Termination::kFailed, std::string("internal error: ") + e.what());
  }
}

}  // namespace cadinspect
