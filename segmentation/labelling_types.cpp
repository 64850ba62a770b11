// SegmentationOptions::Check, the enums' names and the summary's reports.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "segmentation/labelling.h"

namespace cadinspect {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

std::string Field(const char* name, double value) {
  std::ostringstream m;
  m << "SegmentationOptions::" << name << " = " << value;
  return m.str();
}

}  // namespace

const char* ToString(LabelReason reason) {
  switch (reason) {
    case LabelReason::kLabelled: return "LABELLED";
    case LabelReason::kOutlier: return "OUTLIER";
    case LabelReason::kAmbiguous: return "AMBIGUOUS";
    case LabelReason::kDisagrees: return "DISAGREES";
  }
  return "UNKNOWN";
}

bool FromString(const std::string& text, LabelReason* reason) {
  for (LabelReason r : {LabelReason::kLabelled, LabelReason::kOutlier, LabelReason::kAmbiguous,
                        LabelReason::kDisagrees}) {
    if (text == ToString(r)) {
      *reason = r;
      return true;
    }
  }
  return false;
}

const char* ToString(SegmentationSummary::Termination termination) {
  using T = SegmentationSummary::Termination;
  switch (termination) {
    case T::kNotRun: return "not_run";
    case T::kSuccess: return "success";
    case T::kInvalidOptions: return "invalid_options";
    case T::kPoseMismatch: return "pose_mismatch";
    case T::kCancelled: return "cancelled";
  }
  return "unknown";
}

bool FromString(const std::string& text, SegmentationSummary::Termination* termination) {
  using T = SegmentationSummary::Termination;
  for (T t : {T::kNotRun, T::kSuccess, T::kInvalidOptions, T::kPoseMismatch, T::kCancelled}) {
    if (text == ToString(t)) {
      *termination = t;
      return true;
    }
  }
  return false;
}

bool SegmentationOptions::Check(std::string* error) const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (neighbours < 6) return Fail(error, Field("neighbours", neighbours) + ", must be >= 6 (a quadric has 6 coefficients)");
  if (!(std::isfinite(neighbourhood_radius_mm) && neighbourhood_radius_mm >= 0.0))
    return Fail(error, Field("neighbourhood_radius_mm", neighbourhood_radius_mm) + ", must be >= 0 (0: k nearest)");
  if (max_neighbours < neighbours)
    return Fail(error, Field("max_neighbours", max_neighbours) + ", must be >= neighbours (" + std::to_string(neighbours) + ")");
  if (grid_window < 3 || grid_window % 2 == 0)
    return Fail(error, Field("grid_window", grid_window) + ", must be odd and >= 3");
  if (!(std::isfinite(grid_jump_factor) && grid_jump_factor >= 1.0))
    return Fail(error, Field("grid_jump_factor", grid_jump_factor) + ", must be >= 1");
  std::string fit_error;
  if (!local_fit.Check(&fit_error)) return Fail(error, "SegmentationOptions::local_fit: " + fit_error);
  if (!positive(outlier_distance_mm)) return Fail(error, Field("outlier_distance_mm", outlier_distance_mm) + ", must be > 0");
  if (!(max_angle_deg > 0.0 && max_angle_deg <= 180.0))
    return Fail(error, Field("max_angle_deg", max_angle_deg) + ", must be in (0, 180]");
  if (!(std::isfinite(gaussian_curvature_tolerance_per_mm2) && gaussian_curvature_tolerance_per_mm2 >= 0.0))
    return Fail(error, Field("gaussian_curvature_tolerance_per_mm2", gaussian_curvature_tolerance_per_mm2) + ", must be >= 0");
  if (!(std::isfinite(mean_curvature_tolerance_per_mm) && mean_curvature_tolerance_per_mm >= 0.0))
    return Fail(error, Field("mean_curvature_tolerance_per_mm", mean_curvature_tolerance_per_mm) + ", must be >= 0");
  if (!(std::isfinite(curvature_tolerance_sigmas) && curvature_tolerance_sigmas >= 0.0))
    return Fail(error, Field("curvature_tolerance_sigmas", curvature_tolerance_sigmas) + ", must be >= 0");
  if (!(std::isfinite(ambiguity_margin_mm) && ambiguity_margin_mm >= 0.0 && ambiguity_margin_mm < outlier_distance_mm))
    return Fail(error, Field("ambiguity_margin_mm", ambiguity_margin_mm) + ", must be in [0, outlier_distance_mm)");
  if (!positive(max_tangential_offset_mm))
    return Fail(error, Field("max_tangential_offset_mm", max_tangential_offset_mm) + ", must be > 0");
  if (!positive(max_point_residual_mm))
    return Fail(error, Field("max_point_residual_mm", max_point_residual_mm) + ", must be > 0");
  if (!(std::isfinite(distance_only_sigmas) && distance_only_sigmas >= 0.0))
    return Fail(error, Field("distance_only_sigmas", distance_only_sigmas) + ", must be >= 0 (0: off)");
  if (!(positive(max_median_distance_mm) && max_median_distance_mm < outlier_distance_mm))
    return Fail(error, Field("max_median_distance_mm", max_median_distance_mm) + ", must be in (0, outlier_distance_mm)");
  std::string projection_error;
  if (!projection.Check(&projection_error)) return Fail(error, "SegmentationOptions::projection: " + projection_error);
  if (!positive(coverage_cell_mm)) return Fail(error, Field("coverage_cell_mm", coverage_cell_mm) + ", must be > 0");
  return true;
}

std::string SegmentationSummary::BriefReport() const {
  std::ostringstream m;
  m << ToString(termination) << ": ";
  if (termination != Termination::kSuccess) {
    m << message;
    return m.str();
  }
  auto pct = [&](int k) { return points > 0 ? 100.0 * k / points : 0.0; };
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%d points: %.1f %% labelled, %.1f %% outlier, %.1f %% ambiguous, %.1f %% disagrees; "
                "median distance %.4f mm; %.2f s",
                points, pct(labelled), pct(outliers), pct(ambiguous), pct(disagrees),
                median_distance_mm, total_seconds);
  m << buffer;
  return m.str();
}

std::string SegmentationSummary::FullReport() const {
  std::ostringstream m;
  m << "Segmentation: " << BriefReport() << "\n";
  if (termination != Termination::kSuccess) return m.str();
  char line[256];
  std::snprintf(line, sizeof(line),
                "  points %d (invalid %d): labelled %d (by distance only %d), outlier %d (spikes %d), "
                "ambiguous %d, disagrees %d; unreliable fits %d; %s neighbourhoods\n",
                points, invalid_points, labelled, labelled_by_distance_only, outliers, spikes,
                ambiguous, disagrees,
                unreliable_fits, organised ? "grid-window" : "k-d tree");
  m << line;
  std::snprintf(line, sizeof(line),
                "  time: k-d tree %.3f s, labelling %.3f s, coverage %.3f s, total %.3f s\n",
                index_seconds, labelling_seconds, coverage_seconds, total_seconds);
  m << line;
  m << "  face   points  unlabelled-near   area_mm2  coverage\n";
  for (const FaceSegmentationStats& f : faces) {
    std::snprintf(line, sizeof(line), "  %4d %8d %16d %10.1f %8.1f %%\n", f.face_id, f.points,
                  f.nearest_unlabelled, f.area_mm2, 100.0 * f.coverage);
    m << line;
  }
  return m.str();
}

}  // namespace cadinspect
