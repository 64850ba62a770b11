#include "registration/coarse_alignment.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/logging.h"
#include "registration/icp.h"
#include "registration/lmeds_icp.h"
#include "registration/surface_model.h"

namespace cadinspect {

bool CoarseAlignmentOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& field, double value, const char* rule) {
    std::ostringstream m;
    m << "CoarseAlignmentOptions::" << field << " = " << value << ", must be " << rule;
    *error = m.str();
    return false;
  };
  if (sample_size < 6) return fail("sample_size", sample_size, ">= 6");
  if (max_icp_iterations < 1) return fail("max_icp_iterations", max_icp_iterations, ">= 1");
  if (score_subset_size < 7) return fail("score_subset_size", score_subset_size, ">= 7");
  if (cad_sample_size < 100) return fail("cad_sample_size", cad_sample_size, ">= 100");
  if (!(degenerate_moment_ratio >= 0.0 && degenerate_moment_ratio < 1.0)) {
    return fail("degenerate_moment_ratio", degenerate_moment_ratio, "in [0, 1)");
  }
  if (!(ambiguity_score_ratio >= 1.0)) return fail("ambiguity_score_ratio", ambiguity_score_ratio, ">= 1");
  if (!(same_pose_rotation_deg > 0.0 && same_pose_rotation_deg < 180.0)) {
    return fail("same_pose_rotation_deg", same_pose_rotation_deg, "in (0, 180)");
  }
  if (!(same_pose_translation_fraction > 0.0 && same_pose_translation_fraction < 1.0)) {
    return fail("same_pose_translation_fraction", same_pose_translation_fraction, "in (0, 1)");
  }
  return true;
}

bool IsSamePose(const CoarseAlignmentOptions& options, const PoseError& e, double cad_extent_mm) {
  return e.rotation_deg < options.same_pose_rotation_deg &&
         e.translation_mm < options.same_pose_translation_fraction * cad_extent_mm;
}

std::vector<Eigen::Matrix3d> ProperAxisPermutations() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (m.determinant() > 0.0) out.push_back(m);
    }
  }
  return out;
}

void PrincipalAxes(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* centroid,
                   Eigen::Matrix3d* axes, Eigen::Vector3d* moments) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= std::max<size_t>(1, points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - c) * (p - c).transpose();
  cov /= std::max<size_t>(1, points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d a;
  for (int k = 0; k < 3; ++k) a.col(k) = eig.eigenvectors().col(2 - k);
  if (a.determinant() < 0.0) a.col(2) *= -1.0;
  *centroid = c;
  *axes = a;
  *moments = eig.eigenvalues().reverse();
}

bool IsSymmetry(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& cad_samples,
                const RigidTransform& cad_from_cad, double tolerance_mm) {
  return QuantileSquaredDistance(surface, cad_samples, cad_from_cad, 0.999, 4.0 * tolerance_mm) <=
         tolerance_mm * tolerance_mm;
}

namespace {

// Local rotations (in the principal frame) to try: the 24 signed permutations, plus turns
// about a distinct axis when the other two moments are nearly equal, plus random rotations
// when all three are.
std::vector<Eigen::Matrix3d> LocalRotations(const Eigen::Vector3d& scan_m, const Eigen::Vector3d& cad_m,
                                            double ratio, Rng* rng) {
  std::vector<Eigen::Matrix3d> out = ProperAxisPermutations();
  auto close = [&](double a, double b) { return std::abs(a - b) <= ratio * std::max(a, b); };
  const bool d01 = close(scan_m(0), scan_m(1)) || close(cad_m(0), cad_m(1));
  const bool d12 = close(scan_m(1), scan_m(2)) || close(cad_m(1), cad_m(2));
  if (d01 && d12) {
    for (int k = 0; k < 48; ++k) {
      Eigen::Quaterniond q(rng->Normal(), rng->Normal(), rng->Normal(), rng->Normal());
      out.push_back(q.normalized().toRotationMatrix());
    }
  } else if (d01 || d12) {
    const Eigen::Vector3d axis = d01 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d perp = d01 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    for (int flip = 0; flip < 2; ++flip) {
      const Eigen::Matrix3d f = flip ? Eigen::AngleAxisd(M_PI, perp).toRotationMatrix()
                                     : Eigen::Matrix3d::Identity();
      for (int k = 0; k < 12; ++k) {
        out.push_back(Eigen::AngleAxisd(k * M_PI / 6.0, axis).toRotationMatrix() * f);
      }
    }
  }
  return out;
}

// Part of a round of the candidates' trimmed point-to-point ICP: pairs beyond 2.5 s of the
// round's starting median med_mm2 (r^2 over sample) are ignored, so that clutter cannot drag
// it. A round split into calls of k1 and k2 iterations does the fits of one of k1 + k2 - 1.
RigidTransform RefineRound(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& sample,
                           const RigidTransform& pose, double med_mm2, int iterations) {
  if (!std::isfinite(med_mm2)) return pose;
  IcpOptions icp;
  icp.max_iterations = std::max(1, iterations);
  icp.max_correspondence_distance_mm = std::max(2.5 * RobustScale(med_mm2, sample.size()), 1e-6);
  return RunIcp(icp, IcpMetric::kPointToPoint, surface, sample, pose).cad_from_scan;
}

// Of the starts ids, those whose median med (r^2) ranks within the best fraction (at least
// min_keep of them) or is within 100x (10x in distance) of the best one's.
std::vector<size_t> KeepBest(std::vector<size_t> ids, const std::vector<double>& med, double fraction,
                             size_t min_keep) {
  std::stable_sort(ids.begin(), ids.end(), [&](size_t a, size_t b) { return med[a] < med[b]; });
  const size_t top = std::min(ids.size(), std::max(min_keep, static_cast<size_t>(std::ceil(fraction * ids.size()))));
  std::vector<size_t> kept;
  for (size_t k = 0; k < ids.size(); ++k) {
    if (k < top || med[ids[k]] <= 100.0 * med[ids.front()]) kept.push_back(ids[k]);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

size_t CountWithin(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                   const RigidTransform& pose, double threshold_mm) {
  std::vector<Eigen::Vector3d> moved(points.size());
  for (size_t i = 0; i < points.size(); ++i) moved[i] = pose * points[i];
  std::vector<SurfacePoint> hits;
  surface.Closest(moved, threshold_mm, &hits);
  return static_cast<size_t>(std::count_if(hits.begin(), hits.end(),
                                           [](const SurfacePoint& h) { return h.found; }));
}

}  // namespace

CoarseAlignmentResult RunCoarseAlignment(const CoarseAlignmentOptions& options,
                                         const SurfaceModel& surface,
                                         const std::vector<Eigen::Vector3d>& points,
                                         const RigidTransform& initial_cad_from_scan, uint64_t seed,
                                         Progress* progress) {
  CoarseAlignmentResult result;
  Rng rng(seed);
  auto subset = [&](size_t k) {
    std::vector<Eigen::Vector3d> out;
    for (size_t i : SampleIndices(points.size(), k, &rng)) out.push_back(points[i]);
    return out;
  };
  const std::vector<Eigen::Vector3d> sample = subset(static_cast<size_t>(options.sample_size));
  const std::vector<Eigen::Vector3d> score = subset(static_cast<size_t>(options.score_subset_size));
  const std::vector<Eigen::Vector3d> axes_points = subset(20000);
  const std::vector<Eigen::Vector3d> cad = surface.SamplePoints(static_cast<size_t>(options.cad_sample_size), seed);

  Eigen::Vector3d scan_c, cad_c, scan_m, cad_m;
  Eigen::Matrix3d scan_a, cad_a;
  PrincipalAxes(axes_points, &scan_c, &scan_a, &scan_m);
  PrincipalAxes(cad, &cad_c, &cad_a, &cad_m);
  std::vector<RigidTransform> starts = {initial_cad_from_scan};
  const std::vector<Eigen::Matrix3d> locals = LocalRotations(scan_m, cad_m, options.degenerate_moment_ratio, &rng);
  for (const Eigen::Matrix3d& local : locals) {
    const Eigen::Matrix3d r = cad_a * local * scan_a.transpose();
    starts.emplace_back(r, cad_c - r * scan_c);
  }
  // The initial pose turned by the CAD's principal-axis flips about its centroid: when the
  // initial pose is a previous result that fits all but a minority feature, the right pose is
  // one of these (the scan's own axes are skewed by clutter, the CAD's are not).
  for (size_t k = 1; k < locals.size(); ++k) {
    const Eigen::Matrix3d g = cad_a * locals[k] * cad_a.transpose();
    starts.push_back(RigidTransform(g, cad_c - g * cad_c) * initial_cad_from_scan);
  }
  // Two rounds per start, by successive halving: after the first quarter of the first round
  // the starts below the best half (at least 16) go no further, after the first round those
  // below the best quarter of all starts (at least 8), unless their sample median is within
  // 10x (in distance) of the best one's. Far-off starts are the costliest (long closest-point
  // searches, every iteration used) and rarely win. A start that is to win, or to rival the
  // winner (a symmetric equivalent, a turn misfitting only a boss), converges fastest: its
  // median then is within a small factor of the best's, or at least among the best ones.
  const size_t n = starts.size();
  const int round_iterations = std::max(1, options.max_icp_iterations / 2);
  const int first = std::max(1, round_iterations / 4);
  std::vector<RigidTransform> poses = starts;
  std::vector<double> start_med(n), med(n);
  auto run = [&](const std::vector<size_t>& ids, auto&& body) {
    tbb::parallel_for(size_t{0}, ids.size(), [&](size_t k) {
      if (progress && progress->IsCancelled()) return;
      body(ids[k]);
    });
    return !(progress && progress->IsCancelled());
  };
  std::vector<size_t> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = i;
  bool going = run(all, [&](size_t i) {
    start_med[i] = QuantileSquaredDistance(surface, sample, starts[i], 0.5);
    poses[i] = RefineRound(surface, sample, starts[i], start_med[i], first);
    med[i] = QuantileSquaredDistance(surface, sample, poses[i], 0.5);
  });
  const std::vector<size_t> half = going ? KeepBest(all, med, 0.5, 16) : std::vector<size_t>();
  going = going && run(half, [&](size_t i) {
    poses[i] = RefineRound(surface, sample, poses[i], start_med[i], round_iterations - first + 1);
    med[i] = QuantileSquaredDistance(surface, sample, poses[i], 0.5);
  });
  if (!going) {
    result.cancelled = true;
    return result;
  }
  const std::vector<size_t> kept = KeepBest(half, med, 0.25 * n / std::max<size_t>(1, half.size()), 8);
  result.num_starts = static_cast<int>(n);
  result.num_stopped_early = static_cast<int>(n - kept.size());
  result.candidates.resize(kept.size());
  tbb::parallel_for(size_t{0}, kept.size(), [&](size_t k) {
    if (progress && progress->IsCancelled()) return;
    const size_t i = kept[k];
    const RigidTransform pose = RefineRound(surface, sample, poses[i], med[i], round_iterations);
    result.candidates[k] = {pose, QuantileSquaredDistance(surface, score, pose, 0.5)};
  });
  if (progress && progress->IsCancelled()) {
    result.cancelled = true;
    return result;
  }
  std::sort(result.candidates.begin(), result.candidates.end(),
            [](const CoarseCandidate& a, const CoarseCandidate& b) { return a.score_mm2 < b.score_mm2; });
  // The median cannot tell poses apart that differ only on a minority of the points (a small
  // boss on a box): among the candidates whose median is close to the best, prefer the one
  // with the most points within 2.5 s of the best's scale.
  const double best = result.candidates.front().score_mm2;
  if (!std::isfinite(best)) return result;
  const double threshold = std::max(2.5 * RobustScale(best, score.size()), 1e-6);
  const double extent = surface.BoundingBox().diagonal().norm();
  std::vector<std::pair<size_t, size_t>> close;  // (points within threshold, index)
  size_t num_close = 0;
  while (num_close < result.candidates.size() &&
         result.candidates[num_close].score_mm2 <= options.ambiguity_score_ratio * best) {
    ++num_close;
  }
  close.resize(num_close);
  // Candidates differ in how well the quick refinement converged; a few point-to-plane steps
  // on the score subset bring each to its own optimum before they are compared.
  IcpOptions polish;
  polish.max_iterations = 10;
  polish.max_correspondence_distance_mm = 4.0 * threshold;
  tbb::parallel_for(size_t{0}, num_close, [&](size_t i) {
    CoarseCandidate& c = result.candidates[i];
    c.cad_from_scan = RunIcp(polish, IcpMetric::kPointToPlane, surface, score, c.cad_from_scan).cad_from_scan;
    close[i] = {CountWithin(surface, score, c.cad_from_scan, threshold), i};
  });
  std::stable_sort(close.begin(), close.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<CoarseCandidate> reordered;
  for (const auto& c : close) reordered.push_back(result.candidates[c.second]);
  for (size_t i = num_close; i < result.candidates.size(); ++i) reordered.push_back(result.candidates[i]);
  result.candidates.swap(reordered);
  const RigidTransform& top = result.candidates.front().cad_from_scan;
  const double tolerance = std::max(4.0 * threshold, 1e-3 * extent);
  for (size_t k = 1; k < close.size(); ++k) {
    // Only a runner-up that explains (nearly) as many points as the best is a real rival.
    if (static_cast<double>(close[k].first) < 0.98 * static_cast<double>(close.front().first)) continue;
    const RigidTransform& other = result.candidates[k].cad_from_scan;
    const RigidTransform cad_from_cad = other * top.Inverse();
    const PoseError e = ComparePoses(top, other, cad_c);
    if (IsSamePose(options, e, extent)) continue;
    if (IsSymmetry(surface, cad, cad_from_cad, tolerance)) continue;      // equivalent pose
    result.ambiguous = true;
    std::ostringstream m;
    m << "a pose " << e.rotation_deg << " deg / " << e.translation_mm
      << " mm away explains as many points (" << close[k].first << " vs " << close.front().first << ")";
    result.ambiguity = m.str();
    break;
  }
  CI_LOG(kDebug) << "coarse alignment: " << result.num_starts << " starts, " << result.num_stopped_early
                 << " stopped after the first round, best median "
                 << std::sqrt(best) << " mm";
  return result;
}

}  // namespace cadinspect
