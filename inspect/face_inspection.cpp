#include "inspect/face_inspection.h"

#include <cmath>
#include <string>

#include "common/stopwatch.h"
#include "inspect/point_records.h"

namespace cadinspect {
namespace {

// Every k-th element so that at most max_count remain (deterministic); max_count 0: all.
template <class T>
std::vector<T> Stride(const std::vector<T>& v, int max_count) {
  if (max_count <= 0 || v.size() <= static_cast<size_t>(max_count)) return v;
  const size_t k = (v.size() + max_count - 1) / max_count;
  std::vector<T> out;
  out.reserve(v.size() / k + 1);
  for (size_t i = 0; i < v.size(); i += k) out.push_back(v[i]);
  return out;
}

// The nominal primitive of a face: the CAD's, or one fitted to the foot points (which lie on
// the exact CAD surface) when the reader gave none. nullopt when neither exists.
std::optional<Primitive> NominalPrimitive(const Face& face, const std::vector<Eigen::Vector3d>& feet,
                                          const PrimitiveFitOptions& lm) {
  if (face.primitive) return face.primitive;
  if (feet.size() < 6) return std::nullopt;
  switch (face.type) {
    case SurfaceType::kPlane: {
      const PlaneFit f = FitPlane(feet);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    case SurfaceType::kSphere: {
      const SphereFit f = FitSphere(feet, nullptr, lm);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    case SurfaceType::kCylinder: {
      const CylinderFit f = FitCylinder(feet, nullptr, nullptr, lm);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    case SurfaceType::kCone: {
      const ConeFit f = FitCone(feet, nullptr, nullptr, lm);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    default: break;
  }
  return std::nullopt;
}

// +1 when the outward CAD normals agree with the primitive's natural direction (plane: axis;
// others: away from the axis / centre), from the surface normals at the foot points.
double OutwardSign(const Face& face, const Primitive& p, const std::vector<Eigen::Vector3d>& feet,
                   const std::vector<Eigen::Vector3d>& normals) {
  double sum = 0.0;
  for (size_t i = 0; i < feet.size(); ++i) {
    Eigen::Vector3d natural = p.axis;
    const Eigen::Vector3d d = feet[i] - p.origin;
    if (face.type == SurfaceType::kSphere) natural = d;
    else if (face.type != SurfaceType::kPlane) natural = d - d.dot(p.axis) * p.axis;
    if (face.type == SurfaceType::kCone) {
      // The cone's outward normal also tilts against the axis; its radial part decides.
      natural = natural.normalized();
    }
    sum += normals[i].dot(natural);
  }
  return sum < 0.0 ? -1.0 : 1.0;
}

}  // namespace

DeviationStatistics FaceStatistics(const FacePoints& points, const FaceTolerance& tolerance, bool inspected,
                                   double outlier_distance_mm, double area_mm2, double coverage,
                                   std::vector<PointRecord>* records) {
  const DeviationStatistics stats =
      ComputeDeviationStatistics(points.deviation_mm, points.p_in_cad, points.index,
                                 tolerance.lower_mm, tolerance.upper_mm, outlier_distance_mm, area_mm2, coverage);
  for (size_t k = 0; k < points.index.size(); ++k) {
    (*records)[points.index[k]].status = !inspected            ? PointStatus::kNotInspected
                                         : points.excluded[k] ? PointStatus::kOutlier
                                                              : BandStatus(points.deviation_mm[k], tolerance,
                                                                           outlier_distance_mm);
  }
  return stats;
}

std::optional<FormFitResult> FitFaceForm(const InspectionOptions& options, double outlier_distance_mm,
                                         const Face& face, const DeviationStatistics& stats,
                                         const FacePoints& points, const Labelling& labelling) {
  if (!options.fit_forms || !IsFormFittable(face.type)) return std::nullopt;
  if (stats.non_outliers < options.min_form_fit_points) {
    FormFitResult none;
    none.type = face.type;
    none.points = static_cast<int>(stats.non_outliers);
    none.message = std::to_string(stats.non_outliers) + " points, fewer than the " +
                   std::to_string(options.min_form_fit_points) + " a form fit needs";
    return none;
  }
  std::vector<size_t> kept;  // into points
  for (size_t k = 0; k < points.index.size(); ++k) {
    if (std::abs(points.deviation_mm[k]) <= outlier_distance_mm) kept.push_back(k);  // NaN (excluded) fails
  }
  kept = Stride(kept, options.max_form_fit_points);
  std::vector<Eigen::Vector3d> fit_points, feet, normals;
  for (size_t k : kept) {
    const PointLabel& l = labelling.labels[points.index[k]];
    fit_points.push_back(points.p_in_cad[k]);
    feet.push_back(l.foot);
    normals.push_back(l.surface_normal);
  }
  const std::optional<Primitive> nominal = NominalPrimitive(face, feet, options.form.lm);
  const double sign = nominal ? OutwardSign(face, *nominal, feet, normals) : 1.0;
  std::optional<FormFitResult> fit = FitForm(face.type, fit_points, nominal ? &*nominal : nullptr, sign, options.form);
  fit->residuals_mm.clear();
  fit->inlier.clear();
  return fit;
}

FaceInspectionFigures InspectFace(const InspectionOptions& options, double outlier_distance_mm, const Face& face,
                                  const FaceTolerance& tolerance, const FaceSegmentationStats* coverage,
                                  const std::vector<size_t>& index, const Labelling& labelling,
                                  const std::vector<uint8_t>& mislabelled, std::vector<PointRecord>* records,
                                  FaceResult* result) {
  FaceInspectionFigures figures;
  result->id = face.id;
  result->name = face.name;
  result->type = face.type;
  result->tolerance = tolerance;
  result->inspected = tolerance.inspect;
  if (!result->inspected) result->not_inspected_reason = "inspect: false in the tolerance specification";
  FacePoints points = GatherFacePoints(index, *records);
  ExcludeMislabelled(mislabelled, &points);
  ExcludeBeyondEdge(labelling, options.max_edge_offset_mm, &points);
  figures.isolated_points = ExcludeIsolatedOutOfBand(tolerance, outlier_distance_mm, options.defect_support_radius_mm,
                                                     options.defect_min_support, &points);
  double area_mm2 = face.area_mm2, covered = 0.0;
  if (coverage) {
    area_mm2 = coverage->area_mm2 > 0.0 ? coverage->area_mm2 : area_mm2;
    covered = coverage->coverage;
  }
  result->stats = FaceStatistics(points, tolerance, result->inspected, outlier_distance_mm, area_mm2, covered, records);
  if (!result->inspected) return figures;
  const SteadyTime start = SteadyNow();
  result->form = FitFaceForm(options, outlier_distance_mm, face, result->stats, points, labelling);
  figures.form_fit_seconds = SecondsSince(start);
  return figures;
}

}  // namespace cadinspect
