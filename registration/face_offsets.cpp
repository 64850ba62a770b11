#include "registration/face_offsets.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace cadinspect {
namespace {

// Median absolute deviation to the standard deviation of Gaussian noise.
constexpr double kMadToSigma = 1.4826;

}  // namespace

bool FaceExclusionOptions::Check(std::string* error) const {
  auto fail = [&](const char* field, double value, const char* rule) {
    std::ostringstream m;
    m << "FaceExclusionOptions::" << field << " = " << value << ", must be " << rule;
    *error = m.str();
    return false;
  };
  if (!(exclude_scales > 0.0) || !std::isfinite(exclude_scales)) return fail("exclude_scales", exclude_scales, "> 0");
  if (!(readmit_scales > 0.0 && readmit_scales <= exclude_scales)) {
    return fail("readmit_scales", readmit_scales, "in (0, exclude_scales]");
  }
  if (!(max_spread_scales > 0.0) || !std::isfinite(max_spread_scales)) {
    return fail("max_spread_scales", max_spread_scales, "> 0");
  }
  if (min_points < 7) return fail("min_points", min_points, ">= 7");
  if (max_rounds < 0) return fail("max_rounds", max_rounds, ">= 0 (0: no exclusion)");
  if (!(search_distance_mm > 0.0) || !std::isfinite(search_distance_mm)) {
    return fail("search_distance_mm", search_distance_mm, "> 0");
  }
  if (!(max_unexplained_share > 0.0 && max_unexplained_share <= 1.0)) {
    return fail("max_unexplained_share", max_unexplained_share, "in (0, 1]");
  }
  return true;
}

std::vector<FaceOffset> MeasureFaceOffsets(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                                           const RigidTransform& pose, double radius_mm) {
  std::vector<Eigen::Vector3d> moved(points.size());
  tbb::parallel_for(size_t{0}, points.size(), [&](size_t i) { moved[i] = pose * points[i]; });
  std::vector<SurfacePoint> hits;
  surface.Closest(moved, radius_mm, &hits);
  std::map<int, std::vector<double>> by_face;
  size_t near = 0;
  for (size_t i = 0; i < hits.size(); ++i) {
    const SurfacePoint& h = hits[i];
    if (!h.found || h.on_boundary) continue;
    ++near;
    if (h.face_id > 0) by_face[h.face_id].push_back(h.normal.dot(moved[i] - h.point));
  }
  std::vector<FaceOffset> out;
  for (auto& [id, d] : by_face) {
    const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    const double median = *mid;
    for (double& v : d) v = std::abs(v - median);
    std::nth_element(d.begin(), mid, d.end());
    out.push_back({id, d.size(), median, kMadToSigma * *mid, static_cast<double>(d.size()) / static_cast<double>(near)});
  }
  return out;
}

std::vector<int> FacesToExclude(const FaceExclusionOptions& o, const std::vector<FaceOffset>& offsets,
                                const std::vector<int>& excluded, double scale_mm, const FaceMask& may_exclude) {
  std::vector<int> out;
  for (const FaceOffset& f : offsets) {
    if (!FaceTakesPart(may_exclude, f.face_id) || f.points < static_cast<size_t>(o.min_points)) continue;
    const bool was = std::binary_search(excluded.begin(), excluded.end(), f.face_id);
    const double limit = (was ? o.readmit_scales : o.exclude_scales) * scale_mm;
    if (std::abs(f.offset_mm) > limit && f.spread_mm <= o.max_spread_scales * scale_mm) out.push_back(f.face_id);
  }
  return out;
}

std::vector<FaceOffset> UnexplainedFaces(const FaceExclusionOptions& o, const std::vector<FaceOffset>& offsets,
                                         const std::vector<int>& excluded, double scale_mm,
                                         const FaceMask& may_exclude) {
  std::vector<FaceOffset> out;
  if (o.max_unexplained_share >= 1.0) return out;
  for (const FaceOffset& f : offsets) {
    if (!FaceTakesPart(may_exclude, f.face_id) || f.points < static_cast<size_t>(o.min_points)) continue;
    if (std::binary_search(excluded.begin(), excluded.end(), f.face_id)) continue;
    if (f.share >= o.max_unexplained_share && std::abs(f.offset_mm) > o.exclude_scales * scale_mm &&
        f.spread_mm > o.max_spread_scales * scale_mm) {
      out.push_back(f);
    }
  }
  return out;
}

}  // namespace cadinspect
