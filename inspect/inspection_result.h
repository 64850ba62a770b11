#pragma once
// InspectionResult: everything the reports (reports/) and the viewer (gui/) show about one
// inspection: per-point records, per-face statistics / form fit / verdict, the whole-part row,
// the registration and segmentation summaries and the inputs. Written to result.json,
// faces.csv and points.csv by reports/result_files.h (schema: docs/result_schema.md).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "inspect/face_statistics.h"
#include "inspect/form_fit.h"
#include "inspect/tolerance_spec.h"
#include "inspect/verdict.h"
#include "registration/registration.h"
#include "segmentation/labelling.h"

namespace cadinspect {

// Where a point stands against its face's band (for colour maps and filters).
enum class PointStatus {
  kInBand,       // lower <= deviation <= upper
  kAbove,        // deviation > upper (excess material)
  kBelow,        // deviation < lower (missing material)
  kOutlier,      // labelled but |deviation| > outlier distance
  kUnlabelled,   // no face (segmentation reason != LABELLED)
  kNotInspected, // labelled with a face whose tolerance says inspect: false
};
const char* ToString(PointStatus status);  // "in_band", "above", "below", "outlier", "unlabelled", "not_inspected"
bool FromString(const std::string& text, PointStatus* status);

// One scan point (the "Rap Geom Locale" record of "Visual system for fast and automated inspection
// of 3D parts", docs/references.md), in the CAD frame.
struct PointRecord {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d p_in_cad = Eigen::Vector3d::Zero();  // mm
  int face_id = 0;                 // label (0: none)
  int nearest_face_id = 0;         // face the fields below refer to (0: none near)
  LabelReason reason = LabelReason::kOutlier;
  PointStatus status = PointStatus::kUnlabelled;
  double deviation_mm = kNaN;      // signed distance to nearest_face_id, + outside material
  Eigen::Vector3d foot_in_cad = Eigen::Vector3d::Constant(kNaN);  // closest point on the face
  double normal_angle_deg = kNaN;  // estimated vs surface normal
  double point_gaussian_curvature = kNaN;    // 1/mm^2, local fit
  double point_mean_curvature = kNaN;        // 1/mm
  double surface_gaussian_curvature = kNaN;  // 1/mm^2, CAD at the foot point
  double surface_mean_curvature = kNaN;      // 1/mm
  bool registration_inlier = false;
};

// One CAD face's result.
struct FaceResult {
  int id = 0;
  std::string name;
  SurfaceType type = SurfaceType::kOther;
  FaceTolerance tolerance;         // effective (defaults + the spec's entry)
  bool inspected = true;           // tolerance.inspect and the face could be inspected
  std::string not_inspected_reason;  // "inspect: false in the spec", "unsupported: ..."
  DeviationStatistics stats;
  std::optional<FormFitResult> form;  // plane / cylinder / sphere / cone faces with points
  Verdict verdict = Verdict::kInconclusive;  // meaningful when inspected
  std::vector<VerdictReason> reasons;         // empty for PASS
};

// The inputs and provenance of an inspection.
struct InspectionInputs {
  std::string cad_path;
  std::string scan_path;
  std::string tolerance_path;
  std::string spec_name;
  int64_t scan_points = 0;
  int cad_faces = 0;
  std::string date_utc;         // ISO 8601, "2026-12-12T09:00:00Z"
  std::string program_version;  // cadinspect version
  uint64_t seed = 0;            // registration seed
  std::string serial;           // the part's serial number ("" when not given)
};

// Wall time of each stage, seconds.
struct StageTimes {
  double read_seconds = 0.0;
  double registration_seconds = 0.0;
  double segmentation_seconds = 0.0;
  double statistics_seconds = 0.0;
  double form_fit_seconds = 0.0;
  double total_seconds = 0.0;
};

struct InspectionResult {
  InspectionInputs inputs;
  RegistrationSummary registration;   // inlier_mask may be empty when read back from files
  SegmentationSummary segmentation;
  std::vector<PointRecord> points;    // #P, scan order
  std::vector<FaceResult> faces;      // one per CAD face, faces[i].id == i + 1
  DeviationStatistics part;           // all non-outlier points of inspected faces, each
                                      // against its own face's band (counts, moments)
  Verdict verdict = Verdict::kInconclusive;
  std::vector<VerdictReason> reasons;  // part-level first, then per face
  StageTimes times;

  const FaceResult* face(int id) const {
    return id >= 1 && static_cast<size_t>(id) <= faces.size() ? &faces[static_cast<size_t>(id - 1)] : nullptr;
  }
};

}  // namespace cadinspect
