#include "registration/defect_hypotheses.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cadinspect {

bool DefectHypothesisOptions::Check(std::string* error) const {
  auto fail = [&](const char* field, double value, const char* rule) {
    std::ostringstream m;
    m << "DefectHypothesisOptions::" << field << " = " << value << ", must be " << rule;
    *error = m.str();
    return false;
  };
  if (max_faces < 0) return fail("max_faces", max_faces, ">= 0 (0: no face tried)");
  if (!(min_share > 0.0 && min_share < 1.0)) return fail("min_share", min_share, "in (0, 1)");
  if (!(tie_sigmas > 0.0) || !std::isfinite(tie_sigmas)) return fail("tie_sigmas", tie_sigmas, "> 0");
  return true;
}

std::vector<double> ExplanationCosts(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                                     const RigidTransform& pose, double radius_mm,
                                     const std::vector<FaceOffset>& excluded, double c_mm) {
  std::vector<Eigen::Vector3d> moved(points.size());
  tbb::parallel_for(size_t{0}, points.size(), [&](size_t i) { moved[i] = pose * points[i]; });
  std::vector<SurfacePoint> hits;
  surface.Closest(moved, radius_mm, &hits);
  int max_id = 0;
  for (const FaceOffset& f : excluded) max_id = std::max(max_id, f.face_id);
  std::vector<double> offset_of(static_cast<size_t>(max_id) + 1, 0.0);
  for (const FaceOffset& f : excluded) offset_of[static_cast<size_t>(f.face_id)] = f.offset_mm;
  std::vector<double> cost(points.size(), 1.0);
  tbb::parallel_for(size_t{0}, points.size(), [&](size_t i) {
    const SurfacePoint& h = hits[i];
    if (!h.found || h.on_boundary) return;
    double r = h.normal.dot(moved[i] - h.point);
    if (h.face_id > 0 && h.face_id <= max_id) r -= offset_of[static_cast<size_t>(h.face_id)];
    const double u = r / c_mm;
    if (!(std::abs(u) < 1.0)) return;
    const double v = 1.0 - u * u;
    cost[i] = 1.0 - v * v * v;
  });
  return cost;
}

CostDifference CompareCosts(const std::vector<double>& a, const std::vector<double>& b) {
  CostDifference out;
  const size_t n = std::min(a.size(), b.size());
  if (n < 2) return out;
  double sum2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double d = a[i] - b[i];
    out.sum += d;
    sum2 += d * d;
  }
  const double mean = out.sum / static_cast<double>(n);
  const double variance = std::max(0.0, (sum2 - n * mean * mean) / static_cast<double>(n - 1));
  out.standard_error = std::sqrt(variance * static_cast<double>(n));
  return out;
}

std::vector<int> CandidateDefectFaces(const DefectHypothesisOptions& o, const std::vector<FaceOffset>& offsets,
                                      const std::vector<int>& excluded, const FaceMask& may_exclude) {
  std::vector<const FaceOffset*> order;
  for (const FaceOffset& f : offsets) {
    if (f.share < o.min_share || !FaceTakesPart(may_exclude, f.face_id)) continue;
    if (std::find(excluded.begin(), excluded.end(), f.face_id) != excluded.end()) continue;
    order.push_back(&f);
  }
  std::stable_sort(order.begin(), order.end(), [](const FaceOffset* a, const FaceOffset* b) { return a->share > b->share; });
  std::vector<int> out;
  for (size_t k = 0; k < order.size() && k < static_cast<size_t>(o.max_faces); ++k) out.push_back(order[k]->face_id);
  return out;
}

bool LeavesFacesOff(const FaceExclusionOptions& exclusion, const std::vector<FaceOffset>& offsets,
                    const std::vector<int>& excluded, double scale_mm) {
  if (!excluded.empty()) return true;
  for (const FaceOffset& f : offsets) {
    if (f.points >= static_cast<size_t>(exclusion.min_points) &&
        std::abs(f.offset_mm) > exclusion.exclude_scales * scale_mm) {
      return true;
    }
  }
  return false;
}

}  // namespace cadinspect
