#pragma once
// The whole inspection pipeline (issue 7): registration -> segmentation -> per-face
// statistics -> robust form fits -> verdict, with one progress display.

#include <string>
#include <vector>

#include "acquisition/scan.h"
#include "cad/cad_model.h"
#include "cad/projection.h"
#include "common/progress.h"
#include "common/rigid_transform.h"
#include "inspect/form_fit.h"
#include "inspect/inspection_result.h"
#include "inspect/tolerance_spec.h"
#include "registration/registration.h"
#include "segmentation/labelling.h"

namespace cadinspect {

struct InspectionOptions {
  RegistrationOptions registration;
  SegmentationOptions segmentation;
  FormFitOptions form;
  // true: trust initial_cad_from_scan and skip registration (the scan is already aligned,
  // e.g. measured on a fixture); the registration summary then says so and is not reliable
  // unless trust_initial_pose_as_reliable.
  bool skip_registration = false;
  bool trust_initial_pose_as_reliable = false;
  // Fit forms on plane / cylinder / sphere / cone faces.
  bool fit_forms = true;
  // Fewest non-outlier points for a form fit.
  int min_form_fit_points = 20;
  // A labelled point whose offset from its foot point has a tangential component (across the
  // surface normal) above this lies beyond the face's trimmed edge: its foot is clamped to the
  // boundary and its signed distance is not a deviation of that face, so it is counted as an
  // outlier of the face, mm. Interior feet are orthogonal projections (tangential part ~1e-9
  // mm); 0.01 mm is 40 % of the sensor sigma: a point that far past the edge is not the face.
  double max_edge_offset_mm = 0.01;
  // Isolated out-of-band points are outliers: a point beyond its face's band counts only when
  // at least defect_min_support other points of the face within defect_support_radius_mm are
  // beyond the band on the same side. A defect the scan resolves at all covers many samples
  // (the demo sensor samples every 0.5 mm along a profile, profiles up to 1.5 mm apart: a
  // 0.3 mm bump of radius 2 mm holds > 10 points), while speckle, multipath and clutter points
  // that survive labelling stand alone or in twos and threes along one profile (multipath near
  // a concave edge). With sigma = 0.025 mm a +-0.1 mm band is 4 sigma: four noise points out of
  // band on one side within 2 mm are negligible. 0: every out-of-band point counts.
  double defect_support_radius_mm = 2.0;
  int defect_min_support = 3;
  // At most this many points per face go into a form fit (deterministic stride subsample);
  // 0: all. 20 000 points pin the fitted parameters to sigma / 140 (0.2 um at the 0.025 mm
  // sensor), while the form error (peak-to-valley) of a subsample can only be smaller than the
  // full set's by the few most extreme inliers.
  int max_form_fit_points = 20000;
  bool Check(std::string* error) const;
};

struct InspectionSummary {
  enum class Termination {
    kNotRun,
    kSuccess,             // every stage ran; result->verdict is the part's gate
    kRegistrationFailed,  // no pose: verdict INCONCLUSIVE
    kSegmentationFailed,  // segmentation refused (pose mismatch): verdict INCONCLUSIVE
    kInvalidInput,        // bad options, spec not matching the model, empty scan
    kCancelled,
  };
  Termination termination = Termination::kNotRun;
  std::string message;
  Verdict verdict = Verdict::kInconclusive;
  int faces_inspected = 0;
  int faces_pass = 0, faces_rework = 0, faces_fail = 0, faces_inconclusive = 0;
  StageTimes times;

  // The verdict is meaningful (every termination but kInvalidInput / kCancelled / kNotRun).
  bool has_verdict() const {
    return termination == Termination::kSuccess || termination == Termination::kRegistrationFailed ||
           termination == Termination::kSegmentationFailed;
  }
  std::string BriefReport() const;
  std::string FullReport() const;
};
const char* ToString(InspectionSummary::Termination termination);
bool FromString(const std::string& text, InspectionSummary::Termination* termination);

// Runs the pipeline on a scan in its own frame. projector is built on model. result receives
// everything (inputs.* paths are left for the caller to fill). Never throws.
InspectionSummary RunInspection(const InspectionOptions& options, const CadModel& model,
                                const CadProjector& projector, const Scan& scan,
                                const ToleranceSpec& spec, InspectionResult* result,
                                Progress* progress = nullptr,
                                const RigidTransform& initial_cad_from_scan = RigidTransform::Identity());

// The part after segmentation: statistics, form fits and verdicts of already registered and
// labelled points (points_in_cad and labelling.labels, #P each). registration is copied into
// result and gates the verdict. Used by RunInspection and by tests with known labels.
// projector (optional, on model): every labelled point outside its face's band is re-projected
// onto the whole CAD; when another face is nearer by more than the segmentation's
// ambiguity_margin_mm the label is wrong (typically a point of a side face just below an edge)
// and the point is counted as an outlier of the face instead of a deviation.
Status InspectLabelledPoints(const InspectionOptions& options, const CadModel& model,
                             const ToleranceSpec& spec, const std::vector<Eigen::Vector3d>& points_in_cad,
                             const Labelling& labelling, const RegistrationSummary& registration,
                             const SegmentationSummary& segmentation, InspectionResult* result,
                             Progress* progress = nullptr, const CadProjector* projector = nullptr);

// The per-face table printed by `cadinspect inspect` (fixed-width text, one row per face and
// a part row).
std::string FaceTable(const InspectionResult& result);

}  // namespace cadinspect
