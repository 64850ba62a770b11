// RunRegistration: input checks, LMedS-ICP from the initial pose, coarse alignment when that
// is not enough, least-squares refinement on the inliers, covariance and flags.
#include "registration/registration.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>

#include "acquisition/scan.h"
#include "common/logging.h"
#include "registration/coarse_alignment.h"
#include "registration/icp.h"
#include "registration/lmeds_icp.h"
#include "registration/point_to_plane.h"
#include "registration/pose_covariance.h"
#include "registration/surface_model.h"

namespace cadinspect {
namespace {

std::string Mm(double v) {
  char b[64];
  std::snprintf(b, sizeof b, v >= 100.0 ? "%.0f" : "%.3g", v);
  return b;
}

std::vector<Eigen::Vector3d> Gather(const std::vector<Eigen::Vector3d>& points, const std::vector<size_t>& idx) {
  std::vector<Eigen::Vector3d> out(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) out[i] = points[idx[i]];
  return out;
}

std::vector<double> Distances(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                              const RigidTransform& pose, double max_distance_mm,
                              std::vector<SurfacePoint>* hits_out = nullptr) {
  std::vector<Eigen::Vector3d> moved(points.size());
  for (size_t i = 0; i < points.size(); ++i) moved[i] = pose * points[i];
  std::vector<SurfacePoint> hits;
  surface.Closest(moved, max_distance_mm, &hits);
  std::vector<double> d(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    d[i] = hits[i].found ? hits[i].distance_mm : std::numeric_limits<double>::infinity();
  }
  if (hits_out) hits_out->swap(hits);
  return d;
}

double MedianSquared(std::vector<double> d) {
  if (d.empty()) return std::numeric_limits<double>::infinity();
  const size_t k = d.size() / 2;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  return d[k] * d[k];
}

// One registration from a starting pose: LMedS stage, then least-squares rounds on the inliers.
struct Attempt {
  RigidTransform pose;
  double lmeds_score_mm2 = std::numeric_limits<double>::infinity();
  int lmeds_trials = 0;
  double scale_mm = std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool converged = false;
  bool cancelled = false;
  double lmeds_seconds = 0.0;
  double refine_seconds = 0.0;
};

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

Attempt RegisterFrom(const RegistrationOptions& o, const SurfaceModel& coarse, const SurfaceModel& fine,
                     const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& score,
                     const std::vector<Eigen::Vector3d>& refine, const RigidTransform& start, Rng* rng,
                     Progress* progress) {
  Attempt a;
  LmedsOptions lo;
  lo.sample_size = o.sample_size;
  lo.num_trials = o.num_trials;
  lo.icp.max_iterations = o.max_icp_iterations;
  lo.icp.convergence_tolerance = o.convergence_tolerance;
  lo.score_quantile = o.score_quantile;
  lo.inlier_factor = o.inlier_factor;
  const auto lmeds_start = std::chrono::steady_clock::now();
  const LmedsResult lmeds = RunLmedsIcp(lo, coarse, points, score, start, rng, progress);
  a.lmeds_seconds = SecondsSince(lmeds_start);
  const auto refine_start = std::chrono::steady_clock::now();
  a.pose = lmeds.cad_from_scan;
  a.lmeds_score_mm2 = lmeds.score_mm2;
  a.lmeds_trials = lmeds.trials;
  a.cancelled = lmeds.cancelled;
  if (a.cancelled || !std::isfinite(lmeds.score_mm2)) return a;
  // Paper §4.1: s from the LMedS median over the whole (scoring) set.
  double s = RobustScale(lmeds.score_mm2, score.size());
  // Paper §4 step 3: least-squares (Horn, point-to-point) ICP on the inliers, on a subset.
  {
    const double threshold = std::max(o.inlier_factor * s, 1e-9);
    const std::vector<double> d = Distances(coarse, refine, a.pose, threshold);
    std::vector<Eigen::Vector3d> p2p;
    for (size_t i = 0; i < refine.size(); ++i) {
      if (d[i] <= threshold) p2p.push_back(refine[i]);
    }
    if (p2p.size() >= 7) {
      if (p2p.size() > 5000) p2p = Gather(p2p, SampleIndices(p2p.size(), 5000, rng));
      IcpOptions icp;
      icp.max_iterations = o.max_icp_iterations;
      icp.convergence_tolerance = o.convergence_tolerance;
      a.pose = RunIcp(icp, IcpMetric::kPointToPoint, coarse, p2p, a.pose).cad_from_scan;
    }
  }
  // Then rounds of (select inliers, one point-to-plane step on them), each from one closest-
  // point pass over the refinement set: the pass at the new pose gives both the robust scale
  // of the previous inliers (Rousseeuw's formula: it shrinks to the noise level as the inliers
  // stop containing outliers) and the next inlier set. An inlier set chosen at a pose that is
  // still off favours points agreeing with that pose, so one round only goes part of the way
  // (about a factor 3-4 per round). Rounds stop once one moves no point of the part by more
  // than a fraction of s: 0.1 s on the tessellation when the exact surface follows (its chord
  // error, ~0.005 mm, biases the pose at that level anyway), 1e-3 s on the final surface.
  const double rho = SampleScale(refine);
  Eigen::Vector3d centre_in_scan = Eigen::Vector3d::Zero();
  for (const auto& p : refine) centre_in_scan += p;
  centre_in_scan /= static_cast<double>(std::max<size_t>(1, refine.size()));
  std::vector<uint8_t> inlier;  // of refine, at the previous pass
  std::vector<SurfacePoint> hits;
  for (int phase = 0; phase < 2; ++phase) {
    const SurfaceModel& surface = phase == 0 ? coarse : fine;
    if (phase == 1 && &fine == &coarse) break;
    const bool final_phase = phase == 1 || &fine == &coarse;
    const double settle = final_phase ? 1e-3 : 0.1;
    double last_move_mm = std::numeric_limits<double>::infinity();
    a.converged = false;
    for (int round = 0; round <= o.refinement_rounds; ++round) {
      if (progress && progress->IsCancelled()) {
        a.cancelled = true;
        return a;
      }
      // Searched to twice the inlier threshold: s may grow a little from one pass to the next.
      const double threshold = std::max(o.inlier_factor * s, 1e-9);
      const std::vector<double> d = Distances(surface, refine, a.pose, 2.0 * threshold, &hits);
      if (!inlier.empty()) {
        std::vector<double> previous;
        for (size_t i = 0; i < refine.size(); ++i) {
          if (inlier[i]) previous.push_back(d[i]);
        }
        s = RobustScale(MedianSquared(previous), previous.size());
      }
      if (round > 0 && last_move_mm < settle * s) {
        a.converged = true;
        break;
      }
      if (round == o.refinement_rounds) break;  // rounds did not settle
      const double t = std::max(o.inlier_factor * s, 1e-9);
      inlier.assign(refine.size(), 0);
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      size_t count = 0;
      // Pairs on a face boundary stay out of the fit (Turk and Levoy's boundary rejection):
      // clutter touching the part (a fixture plane flush with a face) projects there.
      for (size_t i = 0; i < refine.size(); ++i) {
        if (!(d[i] <= t)) continue;
        inlier[i] = 1;
        if (hits[i].on_boundary) continue;
        centre += a.pose * refine[i];
        ++count;
      }
      if (count < 7) break;
      PointToPlaneSystem system(centre / static_cast<double>(count));
      for (size_t i = 0; i < refine.size(); ++i) {
        if (inlier[i] && !hits[i].on_boundary) system.Add(a.pose * refine[i], hits[i].point, hits[i].normal);
      }
      RigidTransform delta;
      if (!SolvePointToPlane(system, &delta)) break;
      a.pose = delta * a.pose;
      ++a.iterations;
      // Largest motion of the part: the shift of its centroid plus the turn over its size.
      const Eigen::Vector3d c = a.pose * centre_in_scan;
      last_move_mm = (delta * c - c).norm() + delta.RotationAngleDeg() * M_PI / 180.0 * rho;
      if (progress) {
        progress->Update("registration", 0.5 + 0.2 * phase + 0.2 * (round + 1) / o.refinement_rounds);
      }
    }
  }
  a.scale_mm = s;
  a.refine_seconds = SecondsSince(refine_start);
  return a;
}

// Final figures over every finite point: inlier mask, residuals, covariance, flags.
void Finish(const RegistrationOptions& o, const SurfaceModel& fine, const std::vector<Eigen::Vector3d>& points,
            const std::vector<size_t>& finite_index, size_t refine_count, const Attempt& a,
            RegistrationSummary* s) {
  const auto finish_start = std::chrono::steady_clock::now();
  s->cad_from_scan = a.pose;
  s->lmeds_median_mm = std::sqrt(a.lmeds_score_mm2);
  s->lmeds_trials += a.lmeds_trials;
  s->iterations = a.iterations;
  s->robust_scale_mm = a.scale_mm;
  s->termination = a.converged ? RegistrationTermination::kConverged : RegistrationTermination::kIterationLimit;
  const double threshold = o.inlier_factor * a.scale_mm;
  std::vector<SurfacePoint> hits;
  const std::vector<double> d = Distances(fine, points, a.pose, threshold, &hits);
  s->inlier_mask.assign(s->num_points, 0);
  std::vector<double> inlier_d;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double sum2 = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!(d[i] <= threshold)) continue;
    s->inlier_mask[finite_index[i]] = 1;
    inlier_d.push_back(d[i]);
    sum2 += d[i] * d[i];
    centre += a.pose * points[i];
  }
  s->num_inliers = inlier_d.size();
  s->inlier_fraction = points.empty() ? 0.0 : static_cast<double>(s->num_inliers) / points.size();
  if (!inlier_d.empty()) {
    centre /= static_cast<double>(inlier_d.size());
    s->rms_residual_mm = std::sqrt(sum2 / inlier_d.size());
    s->median_residual_mm = std::sqrt(MedianSquared(inlier_d));
  }
  s->outlier_free_sample_probability = OutlierFreeSampleProbability(s->inlier_fraction, o.sample_size);
  s->outlier_free_trial_probability = OutlierFreeTrialProbability(s->inlier_fraction, o.sample_size, s->lmeds_trials);
  // Covariance of the estimate from the pairs the final fit used (the refinement subset).
  PointToPlaneSystem system(centre);
  double rho2 = 0.0;
  size_t used = 0;
  const double stride = points.size() > refine_count ? static_cast<double>(points.size()) / refine_count : 1.0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!(d[i] <= threshold) || hits[i].on_boundary) continue;
    const Eigen::Vector3d p = a.pose * points[i];
    system.Add(p, hits[i].point, hits[i].normal, 1.0 / stride);
    rho2 += (p - centre).squaredNorm();
    ++used;
  }
  // Weights 1/stride make J^T J that of the refine_count points the fit used while taking the
  // residual variance from all inliers.
  system.sum_wr2 *= stride;
  const PoseCovariance cov = ComputePoseCovariance(system, used ? std::sqrt(rho2 / used) : 0.0,
                                                   o.min_relative_eigenvalue);
  s->covariance = cov.covariance;
  s->covariance_centre_in_cad = centre;
  s->rotation_sigma_deg = cov.rotation_sigma_deg;
  s->translation_sigma_mm = cov.translation_sigma_mm;
  s->relative_eigenvalues = cov.relative_eigenvalues;
  s->flags.clear();
  std::ostringstream why;
  if (s->inlier_fraction < o.min_inlier_fraction || s->num_inliers < static_cast<size_t>(o.min_inliers)) {
    s->flags.push_back(RegistrationFlag::kTooFewInliers);
    why << "only " << s->num_inliers << " inliers (" << Mm(100.0 * s->inlier_fraction) << " %); ";
  }
  if (!(s->rms_residual_mm <= o.max_rms_residual_mm)) {
    s->flags.push_back(RegistrationFlag::kResidualTooHigh);
    why << "inlier RMS " << Mm(s->rms_residual_mm) << " mm > " << Mm(o.max_rms_residual_mm) << " mm; ";
  }
  if (cov.unobservable_dof > 0) {
    s->flags.push_back(RegistrationFlag::kUnobservableDof);
    why << cov.unobservable_dof << " degree(s) of freedom unobservable from this scan; ";
  } else if (!(s->rotation_sigma_deg <= o.max_rotation_sigma_deg) ||
             !(s->translation_sigma_mm <= o.max_translation_sigma_mm)) {
    s->flags.push_back(RegistrationFlag::kUncertainPose);
    why << "1-sigma " << s->rotation_sigma_deg << " deg / " << s->translation_sigma_mm << " mm; ";
  }
  if (!a.converged) {
    s->flags.push_back(RegistrationFlag::kNotConverged);
    why << "final ICP hit the iteration cap; ";
  }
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
  auto done = [&](RegistrationTermination t, const std::string& message) {
    summary.termination = t;
    summary.message = message;
    summary.seconds = SecondsSince(start_time);
    CI_LOG(kInfo) << summary.BriefReport();
    return summary;
  };
  summary.num_points = scan.size();
  summary.inlier_mask.assign(scan.size(), 0);
  std::string error;
  if (!options.Check(&error)) return done(RegistrationTermination::kBadInput, error);
  try {
    const SurfaceModel& fine = fine_or_null ? *fine_or_null : coarse;
    summary.exact_surface = fine_or_null != nullptr && fine_or_null != &coarse;
    std::vector<size_t> finite_index;
    std::vector<Eigen::Vector3d> points;
    Eigen::AlignedBox3d box;
    for (size_t i = 0; i < scan.points.size(); ++i) {
      if (!scan.points[i].allFinite()) continue;
      finite_index.push_back(i);
      points.push_back(scan.points[i]);
      box.extend(scan.points[i]);
    }
    summary.num_finite_points = points.size();
    summary.cad_extent_mm = coarse.BoundingBox().diagonal().norm();
    if (scan.size() == 0) return done(RegistrationTermination::kBadInput, "the scan is empty");
    if (points.empty()) {
      return done(RegistrationTermination::kBadInput,
                  "the scan has no finite point (all " + std::to_string(scan.size()) + " are NaN/Inf)");
    }
    const size_t needed = std::max<size_t>({static_cast<size_t>(options.sample_size),
                                            static_cast<size_t>(options.min_inliers), 7});
    if (points.size() < needed) {
      return done(RegistrationTermination::kBadInput,
                  "the scan has " + std::to_string(points.size()) + " finite points, fewer than the " +
                      std::to_string(needed) + " needed (sample_size N_S / min_inliers)");
    }
    summary.scan_extent_mm = box.diagonal().norm();
    const double ratio = summary.scan_extent_mm / summary.cad_extent_mm;
    if (!(summary.cad_extent_mm > 0.0)) return done(RegistrationTermination::kBadInput, "the CAD model is empty");
    if (!(ratio <= options.max_extent_ratio && ratio * options.max_extent_ratio >= 1.0)) {
      return done(RegistrationTermination::kBadInput, "scan extent " + Mm(summary.scan_extent_mm) +
                                                           " mm vs CAD " + Mm(summary.cad_extent_mm) +
                                                           " mm: check --units");
    }
    Rng rng(options.seed);
    auto subset = [&](int k) {
      if (k == 0 || static_cast<size_t>(k) >= points.size()) return points;
      return Gather(points, SampleIndices(points.size(), static_cast<size_t>(k), &rng));
    };
    const std::vector<Eigen::Vector3d> score = subset(options.score_subset_size);
    const std::vector<Eigen::Vector3d> refine = subset(options.max_refinement_points);
    CI_LOG(kInfo) << "registration: " << points.size() << " points, scoring on " << score.size()
                  << ", refining on " << refine.size();

    auto attempt = [&](const RigidTransform& from, RegistrationSummary* out) {
      const Attempt a = RegisterFrom(options, coarse, fine, points, score, refine, from, &rng, progress);
      if (a.cancelled) return false;
      if (!std::isfinite(a.lmeds_score_mm2) || !std::isfinite(a.scale_mm)) {
        out->termination = RegistrationTermination::kFailed;
        out->message = "no pose brings the scan near the CAD";
        return true;
      }
      Finish(options, fine, points, finite_index, refine.size(), a, out);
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
      CoarseAlignmentOptions co;
      co.sample_size = options.coarse_sample_size;
      const RigidTransform seed_pose = summary.has_pose() ? summary.cad_from_scan : initial_cad_from_scan;
      const auto coarse_start = std::chrono::steady_clock::now();
      const CoarseAlignmentResult c =
          RunCoarseAlignment(co, coarse, points, seed_pose, options.seed + 1, progress);
      summary.coarse_seconds = SecondsSince(coarse_start);
      cancelled = c.cancelled;
      if (!cancelled && !c.candidates.empty()) {
        const RigidTransform& best = c.candidates.front().cad_from_scan;
        const PoseError e = ComparePoses(seed_pose, best, box.center());
        const bool same = summary.has_pose() && e.rotation_deg < 2.0 &&
                          e.translation_mm < 0.01 * summary.cad_extent_mm;
        RegistrationSummary global = summary;
        if (!same) cancelled = !attempt(best, &global);
        global.coarse_alignment_run = true;
        global.coarse_candidates = static_cast<int>(c.candidates.size());
        if (!cancelled && (same || !summary.has_pose() || Better(global, summary))) {
          summary = std::move(global);
          if (summary.has_pose() && c.ambiguous) {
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
    if (cancelled) return done(RegistrationTermination::kCancelled, "cancelled");
    if (progress) progress->Update("registration", 1.0);
    return done(summary.termination, summary.message);
  } catch (const std::exception& e) {
    return done(RegistrationTermination::kFailed, std::string("internal error: ") + e.what());
  }
}

}  // namespace cadinspect
