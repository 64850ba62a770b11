#pragma once
// The whole inspection pipeline: registration -> segmentation -> per-face statistics ->
// robust form fits -> verdict, with one progress display (docs/design.md "Data flow").

#include <string>
#include <vector>

#include "acquisition/scan.h"
#include "cad/cad_model.h"
#include "cad/projection.h"
#include "common/progress.h"
#include "common/rigid_transform.h"
#include "inspect/form_fit.h"
#include "inspect/inspection_options.h"
#include "inspect/inspection_result.h"
#include "inspect/tolerance_spec.h"
#include "registration/registration.h"
#include "segmentation/labelling.h"

namespace cadinspect {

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

// The part after segmentation: records, outlier rules, statistics, form fits and verdicts of
// already registered and labelled points (points_in_cad and labelling.labels, #P each), one
// function per job (docs/design.md "The inspect stage"). registration and segmentation are
// copied into result and gate the part verdict (StageOutcomes): an unreliable registration or
// a segmentation that refused the scan makes it INCONCLUSIVE. Used by RunInspection and by
// tests with known labels. projector (optional, on model): out-of-band points are re-projected
// onto the whole CAD to find wrong labels (FindMislabelledPoints).
Status InspectLabelledPoints(const InspectionOptions& options, const CadModel& model,
                             const ToleranceSpec& spec, const std::vector<Eigen::Vector3d>& points_in_cad,
                             const Labelling& labelling, const RegistrationSummary& registration,
                             const SegmentationSummary& segmentation, InspectionResult* result,
                             Progress* progress = nullptr, const CadProjector* projector = nullptr);

// The per-face table printed by `cadinspect inspect` (fixed-width text, one row per face and
// a part row).
std::string FaceTable(const InspectionResult& result);

}  // namespace cadinspect
