#include "scene/scene_preprocessing.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "acquisition/scan.h"
#include "common/logging.h"
#include "common/stopwatch.h"

namespace cadinspect {
namespace {

using Clock = std::chrono::steady_clock;
using T = ScenePreprocessingSummary::Termination;

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

size_t CountKept(const std::vector<SceneReason>& reasons) {
  return static_cast<size_t>(std::count(reasons.begin(), reasons.end(), SceneReason::kKept));
}

// Marks the kept points with remove[i] as reason; returns how many.
size_t Mark(const std::vector<uint8_t>& remove, SceneReason reason, std::vector<SceneReason>* reasons) {
  size_t n = 0;
  for (size_t i = 0; i < reasons->size(); ++i) {
    if (remove[i] && (*reasons)[i] == SceneReason::kKept) {
      (*reasons)[i] = reason;
      ++n;
    }
  }
  return n;
}

std::vector<uint8_t> KeptMask(const std::vector<SceneReason>& reasons) {
  std::vector<uint8_t> m(reasons.size());
  for (size_t i = 0; i < reasons.size(); ++i) m[i] = reasons[i] == SceneReason::kKept;
  return m;
}

// Where the sensor looked from (see SceneData::viewpoints): the scan's own sensor origins;
// else the scan frame's origin when it lies outside the points and in front of the support
// plane (a camera's own frame: a sensor sees the table from the side the objects stand on);
// else above the support plane's inliers at the distance of their span; else above the points.
std::vector<Eigen::Vector3d> Viewpoints(const Scan& scan, const VoxelCloud& search,
                                        const std::vector<SupportPlane>& planes, const Eigen::AlignedBox3d& box,
                                        const Eigen::Vector3d& plane_centre) {
  if (scan.sensor_origins.size() == scan.size()) {
    std::vector<Eigen::Vector3d> eyes(search.size(), Eigen::Vector3d::Zero());
    std::vector<double> n(search.size(), 0.0);
    for (size_t i = 0; i < scan.size(); ++i) {
      const uint32_t v = search.voxel_of_point[i];
      if (v == VoxelCloud::kNoVoxel) continue;
      eyes[v] += scan.sensor_origins[i];
      n[v] += 1.0;
    }
    for (size_t v = 0; v < eyes.size(); ++v) eyes[v] /= std::max(n[v], 1.0);
    return eyes;
  }
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  if (!box.contains(origin) && (planes.empty() || planes.front().SignedDistance(origin) > planes.front().threshold_mm)) {
    return {origin};
  }
  if (!planes.empty()) {
    return {plane_centre + std::max(planes.front().span_mm[0], planes.front().span_mm[1]) * planes.front().normal};
  }
  return {box.center() + Eigen::Vector3d(0.0, 0.0, box.diagonal().norm())};
}

// The box from the 0.5th to the 99.5th percentile of the kept points on each axis (of at most
// 100 000 of them, evenly strided): a few stray points far away do not make a scan a scene.
Eigen::AlignedBox3d RobustBox(const std::vector<Eigen::Vector3d>& pts, const std::vector<SceneReason>& reasons) {
  std::vector<size_t> kept;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (reasons[i] == SceneReason::kKept) kept.push_back(i);
  }
  Eigen::AlignedBox3d box;
  if (kept.empty()) return box;
  const size_t stride = std::max<size_t>(1, kept.size() / 100000);
  std::vector<double> v;
  for (int axis = 0; axis < 3; ++axis) {
    v.clear();
    for (size_t k = 0; k < kept.size(); k += stride) v.push_back(pts[kept[k]][axis]);
    const auto lo = v.begin() + static_cast<std::ptrdiff_t>(0.005 * static_cast<double>(v.size() - 1));
    const auto hi = v.begin() + static_cast<std::ptrdiff_t>(0.995 * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), lo, v.end());
    box.min()[axis] = *lo;
    std::nth_element(v.begin(), hi, v.end());
    box.max()[axis] = *hi;
  }
  return box;
}

}  // namespace

const char* ToString(ScenePreprocessingSummary::Termination t) {
  switch (t) {
    case T::kNotRun: return "not_run";
    case T::kSkipped: return "skipped";
    case T::kSuccess: return "success";
    case T::kNothingLeft: return "nothing_left";
    case T::kInvalidInput: return "invalid_input";
    case T::kCancelled: return "cancelled";
  }
  return "not_run";
}

bool FromString(const std::string& text, ScenePreprocessingSummary::Termination* t) {
  for (T v : {T::kNotRun, T::kSkipped, T::kSuccess, T::kNothingLeft, T::kInvalidInput, T::kCancelled}) {
    if (text == ToString(v)) {
      *t = v;
      return true;
    }
  }
  return false;
}

std::string ScenePreprocessingSummary::BriefReport() const {
  std::ostringstream s;
  s << "scene: " << ToString(termination);
  if (termination == T::kSuccess || termination == T::kNothingLeft) {
    s << ", kept " << num_kept << " of " << num_points << " points";
    for (const SceneStepLog& step : steps) {
      if (step.removed > 0) s << ", " << step.step << " -" << step.removed;
    }
    if (sigma_mm > 0.0) s << ", sigma " << Fmt(sigma_mm) << " mm";
  }
  if (!message.empty()) s << ": " << message;
  return s.str();
}

std::string ScenePreprocessingSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  s << "  scan extent " << Fmt(scan_extent_mm) << " mm, CAD " << Fmt(cad_extent_mm) << " mm, "
    << (scene ? "scene" : "isolated scan") << "\n";
  if (noise.ok) s << "  " << noise.message << "\n";
  for (const SceneStepLog& step : steps) {
    s << "  " << step.step << ": removed " << step.removed << " (" << Fmt(step.seconds) << " s)";
    if (!step.detail.empty()) s << ", " << step.detail;
    s << "\n";
  }
  for (size_t k = 0; k < clusters.size() && k < 8; ++k) {
    const SceneCluster& c = clusters[k];
    s << "  cluster " << k + 1 << ": " << c.points << " points, extent " << Fmt(c.extent_mm) << " mm ("
      << Fmt(c.extent_ratio) << " x CAD)" << (c.kept ? "" : ", left out") << "\n";
  }
  if (search_points > 0) s << "  search cloud: " << search_points << " points, voxel " << Fmt(search_voxel_mm) << " mm\n";
  return s.str();
}

void RemoveKeptPoints(const std::string& step, SceneReason reason, const std::vector<uint8_t>& remove, double seconds,
                      const std::string& detail, SceneData* data, ScenePreprocessingSummary* summary) {
  if (data->reasons.empty()) data->reasons.assign(remove.size(), SceneReason::kKept);
  const size_t before = CountKept(data->reasons);
  const size_t removed = Mark(remove, reason, &data->reasons);
  summary->steps.push_back({step, reason, removed, seconds, detail});
  summary->num_kept = before - removed;
  CI_LOG(kInfo) << "scene: " << step << " removed " << removed << " points" << (detail.empty() ? "" : " (" + detail + ")");
  if (summary->num_kept == 0 && before > 0) {
    summary->termination = T::kNothingLeft;
    std::string earlier;
    for (size_t k = 0; k + 1 < summary->steps.size(); ++k) {
      const SceneStepLog& e = summary->steps[k];
      if (e.removed > 0) earlier += (earlier.empty() ? "" : ", ") + e.step + " " + std::to_string(e.removed);
    }
    summary->message = step + " removed the last " + std::to_string(removed) + " points" +
                       (detail.empty() ? "" : " (" + detail + ")") +
                       (earlier.empty() ? "" : "; removed before it: " + earlier);
  } else if (summary->termination == T::kSkipped && removed > 0) {
    summary->termination = T::kSuccess;
  }
}

ScenePreprocessingSummary RunScenePreprocessing(const SceneOptions& options, const Scan& scan, double cad_extent_mm,
                                                SceneData* data, Progress* progress) {
  const auto start = Clock::now();
  Progress& prog = progress ? *progress : NullProgress();
  ScenePreprocessingSummary s;
  *data = SceneData();
  s.num_points = scan.size();
  s.num_kept = scan.size();
  s.cad_extent_mm = cad_extent_mm;
  auto finish = [&](T t, const std::string& message) {
    s.termination = t;
    if (!message.empty()) s.message = message;
    s.seconds = SecondsSince(start);
    CI_LOG(kInfo) << s.BriefReport();
    return s;
  };
  std::string error;
  if (!options.Check(&error)) return finish(T::kInvalidInput, error);
  if (scan.size() == 0) return finish(T::kInvalidInput, "the scan is empty");
  if (!(cad_extent_mm > 0.0)) return finish(T::kInvalidInput, "the CAD model is empty");
  const std::vector<Eigen::Vector3d>& pts = scan.points;
  const size_t n = pts.size();
  // The scan-frame crop, then the extent test.
  const bool crop = options.crop.shape != CropShape::kNone && options.crop.frame == CropFrame::kScan;
  std::vector<SceneReason> reasons(n, SceneReason::kKept);
  for (size_t i = 0; i < n; ++i) {
    if (!pts[i].allFinite()) reasons[i] = SceneReason::kNonFinite;
  }
  size_t removed_crop = 0;
  auto t0 = Clock::now();
  if (crop) {
    std::vector<uint8_t> out(n, 0);
    tbb::parallel_for(size_t{0}, n, [&](size_t i) { out[i] = !InsideCrop(options.crop, pts[i]); });
    removed_crop = Mark(out, SceneReason::kCrop, &reasons);
  }
  const Eigen::AlignedBox3d box = RobustBox(pts, reasons);
  s.scan_extent_mm = box.isEmpty() ? 0.0 : box.diagonal().norm();
  s.scene = options.mode == SceneMode::kOn ||
            (options.mode == SceneMode::kAuto && s.scan_extent_mm > options.auto_extent_ratio * cad_extent_mm);
  if (!crop && !s.scene) {
    s.num_kept = n;
    return finish(T::kSkipped, "");
  }
  s.termination = T::kSkipped;
  data->reasons = std::move(reasons);
  const size_t non_finite = static_cast<size_t>(std::count(data->reasons.begin(), data->reasons.end(), SceneReason::kNonFinite));
  if (non_finite > 0) s.steps.push_back({"non_finite", SceneReason::kNonFinite, non_finite, 0.0, ""});
  s.num_kept = CountKept(data->reasons);
  if (crop) {
    const size_t before = s.num_kept + removed_crop;
    s.steps.push_back({"crop", SceneReason::kCrop, removed_crop, SecondsSince(t0), Describe(options.crop)});
    if (s.num_kept == 0) {
      return finish(T::kNothingLeft, "the crop (" + Describe(options.crop) + ") left none of the " +
                                         std::to_string(before) + " finite points");
    }
    if (removed_crop > 0) s.termination = T::kSuccess;
  }
  if (s.num_kept == 0) return finish(T::kNothingLeft, "the scan has no finite point");
  if (!s.scene) return finish(s.termination, "");

  // Noise and spacing of the kept points.
  t0 = Clock::now();
  {
    std::vector<Eigen::Vector3d> kept;
    kept.reserve(s.num_kept);
    for (size_t i = 0; i < n; ++i) {
      if (data->reasons[i] == SceneReason::kKept) kept.push_back(pts[i]);
    }
    s.noise = EstimateScanNoise(options.noise, kept);
  }
  if (!s.noise.ok) return finish(T::kNothingLeft, s.noise.message);
  s.sigma_mm = options.sigma_mm > 0.0 ? options.sigma_mm : s.noise.sigma_mm;
  s.steps.push_back({"noise_estimate", SceneReason::kKept, 0, SecondsSince(t0), s.noise.message});
  if (prog.IsCancelled()) return finish(T::kCancelled, "cancelled");
  prog.Update("scene", 0.2);

  s.search_voxel_mm = std::max(options.search_voxel_ratio * cad_extent_mm, options.min_search_voxel_spacings * s.noise.spacing_mm);
  const double voxel = s.search_voxel_mm;
  // Support planes on a voxel cloud of every kept point.
  if (options.support_plane.enabled) {
    t0 = Clock::now();
    VoxelCloud all = VoxelDownsample(pts, KeptMask(data->reasons), voxel);
    std::vector<uint8_t> active(all.size(), 1);
    s.planes = FindSupportPlanes(options.support_plane, all, s.sigma_mm, cad_extent_mm, &active);
    std::vector<uint8_t> out(n, 0);
    tbb::parallel_for(size_t{0}, n, [&](size_t i) {
      const uint32_t v = all.voxel_of_point[i];
      if (v == VoxelCloud::kNoVoxel) return;
      for (const SupportPlane& p : s.planes) {
        if (RemovedByPlane(p, pts[i], all.normals[v], options.support_plane.remove_behind)) {
          out[i] = 1;
          return;
        }
      }
    });
    std::ostringstream detail;
    detail << s.planes.size() << " plane(s)";
    for (const SupportPlane& p : s.planes) {
      detail << "; n = [" << Fmt(p.normal.x()) << ", " << Fmt(p.normal.y()) << ", " << Fmt(p.normal.z()) << "], band "
             << Fmt(p.threshold_mm) << " mm, span " << Fmt(p.span_mm[0]) << " x " << Fmt(p.span_mm[1]) << " mm";
    }
    RemoveKeptPoints("support_plane", SceneReason::kSupportPlane, out, SecondsSince(t0), detail.str(), data, &s);
    if (s.termination == T::kNothingLeft) {
      s.message += ": the scan holds nothing but its support plane";
      return finish(T::kNothingLeft, "");
    }
  }
  if (prog.IsCancelled()) return finish(T::kCancelled, "cancelled");
  prog.Update("scene", 0.5);
  if (options.statistical_outliers.enabled) {
    t0 = Clock::now();
    std::vector<uint8_t> out(n, 0);
    MarkStatisticalOutliers(options.statistical_outliers, pts, KeptMask(data->reasons), &out);
    RemoveKeptPoints("statistical_outliers", SceneReason::kStatisticalOutlier, out, SecondsSince(t0), "", data, &s);
    if (s.termination == T::kNothingLeft) return finish(T::kNothingLeft, "");
  }
  if (options.radius_outliers.enabled) {
    t0 = Clock::now();
    std::vector<uint8_t> out(n, 0);
    MarkRadiusOutliers(options.radius_outliers, s.noise.spacing_mm, pts, KeptMask(data->reasons), &out);
    RemoveKeptPoints("radius_outliers", SceneReason::kRadiusOutlier, out, SecondsSince(t0),
                     "radius " + Fmt(options.radius_outliers.radius_spacings * s.noise.spacing_mm) + " mm", data, &s);
    if (s.termination == T::kNothingLeft) return finish(T::kNothingLeft, "");
  }
  if (prog.IsCancelled()) return finish(T::kCancelled, "cancelled");
  prog.Update("scene", 0.7);

  // The search cloud of the kept points; clusters on it.
  t0 = Clock::now();
  data->search = VoxelDownsample(pts, KeptMask(data->reasons), voxel);
  if (options.clusters.enabled) {
    std::vector<uint8_t> active(data->search.size(), 1);
    s.clusters = FindClusters(options.clusters, data->search, active, cad_extent_mm);
    std::vector<uint8_t> dropped_voxel(data->search.size(), 0);
    size_t kept_clusters = 0;
    for (const SceneCluster& c : s.clusters) {
      kept_clusters += c.kept;
      if (!c.kept) {
        for (uint32_t v : c.voxels) dropped_voxel[v] = 1;
      }
    }
    std::vector<uint8_t> out(n, 0);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t v = data->search.voxel_of_point[i];
      out[i] = v != VoxelCloud::kNoVoxel && dropped_voxel[v];
    }
    RemoveKeptPoints("clusters", SceneReason::kCluster, out, SecondsSince(t0),
                     std::to_string(s.clusters.size()) + " clusters, " + std::to_string(kept_clusters) +
                         " large enough (>= " + Fmt(options.clusters.min_extent_ratio) + " x the CAD's extent)",
                     data, &s);
    if (s.termination == T::kNothingLeft) {
      s.message += ": no cluster is large enough to hold the part";
      return finish(T::kNothingLeft, "");
    }
    if (s.steps.back().removed > 0) data->search = VoxelDownsample(pts, KeptMask(data->reasons), voxel);
  }
  Eigen::Vector3d plane_centre = box.center();
  if (!s.planes.empty()) {
    // The support plane's centre: the kept points' centre dropped onto it.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (size_t v = 0; v < data->search.size(); ++v) c += data->search.points[v];
    c /= static_cast<double>(std::max<size_t>(data->search.size(), 1));
    plane_centre = c - s.planes.front().SignedDistance(c) * s.planes.front().normal;
  }
  data->viewpoints = Viewpoints(scan, data->search, s.planes, box, plane_centre);
  OrientNormals(data->viewpoints, &data->search);
  s.search_points = data->search.size();
  s.num_kept = CountKept(data->reasons);
  if (s.termination == T::kSkipped) s.termination = T::kSuccess;
  prog.Update("scene", 1.0);
  return finish(s.termination, "");
}

}  // namespace cadinspect
