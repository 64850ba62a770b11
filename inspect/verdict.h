#pragma once
// Verdict rules (docs/verdict_rules.md): PASS / REWORK / FAIL / INCONCLUSIVE per face and for
// the part, with the typed reasons that led there. The part verdict takes the outcomes of the
// stages before it as explicit input (StageOutcomes); docs/design.md says how a new stage or
// gate is added.

#include <string>
#include <vector>

namespace cadinspect {

struct FaceResult;
struct InspectionResult;
struct RegistrationSummary;
struct SegmentationSummary;
struct ToleranceSpec;

// The part's (and an inspected face's) gate. Exit codes of `cadinspect inspect`: 0/10/20/30.
enum class Verdict {
  kPass,          // in band, form and size hold, enough coverage, registration reliable
  kRework,        // out of tolerance only on the excess-material side: removal can fix it
  kFail,          // material missing beyond the lower band, or an unfixable form/size error
  kInconclusive,  // registration unreliable or a required face not covered enough
};
const char* ToString(Verdict verdict);  // "PASS", "REWORK", "FAIL", "INCONCLUSIVE"
bool FromString(const std::string& text, Verdict* verdict);
// 0, 10, 20, 30 (docs/design.md).
int ExitCodeFor(Verdict verdict);
// The face column of tables and files: the verdict, or "NOT_INSPECTED".
std::string FaceVerdictString(const FaceResult& face);

// Which rule fired. The text of each code is a stable key of result.json and faces.csv
// (docs/result_schema.md); a new gate adds a code here and its rule in docs/verdict_rules.md.
enum class ReasonCode {
  // Part level.
  kRegistrationUnreliable,  // "registration_unreliable": no pose, or the pose is flagged
  kSegmentationFailed,      // "segmentation_failed": segmentation refused the registered scan
  kNoInspectedFace,         // "no_inspected_face"
  // Face level.
  kDeficit,       // "deficit": material missing below the lower band
  kExcess,        // "excess": material beyond the upper band
  kForm,          // "form": a form or profile tolerance broken
  kSize,          // "size": the fitted radius outside its size band
  kFitFailed,     // "fit_failed": a form/size tolerance could not be checked
  kTooFewPoints,  // "too_few_points": fewer non-outliers than min_points
  kCoverage,      // "coverage": coverage below min_coverage
};
const char* ToString(ReasonCode code);
bool FromString(const std::string& text, ReasonCode* code);

// Why a verdict was reached: one rule that fired, on a face (face_id > 0) or on the part.
struct VerdictReason {
  Verdict verdict = Verdict::kPass;  // what this reason implies on its own
  int face_id = 0;                   // 0: a part-level reason (registration, ...)
  ReasonCode code = ReasonCode::kNoInspectedFace;
  std::string text;                  // one human sentence with the figures
};

// Face verdict from its statistics, form fit and tolerance (face->tolerance): sets
// face->verdict and face->reasons. Rules (docs/verdict_rules.md), in order:
//   deficit beyond the lower band on more than the allowed fraction, or a size error on the
//   deficit side, or (policy strict) any form/size violation                 -> FAIL
//   fewer than min_points points or coverage below min_coverage             -> INCONCLUSIVE
//   excess beyond the upper band on more than the allowed fraction, or a form error with no
//   missing material, or a size error on the excess side                     -> REWORK
//   otherwise                                                                -> PASS
// A FAIL seen on a poorly covered face is still a FAIL: the missing material was measured.
void DecideFaceVerdict(const ToleranceSpec& spec, FaceResult* face);

// What the stages before the part verdict found: the verdict's explicit inputs. A pointer is
// nullptr when its stage did not run. A later stage that can keep a part from PASS adds its
// outcome here (a Summary or a result list it owns), a ReasonCode and a rule in
// DecidePartVerdict; nothing reaches the verdict any other way.
struct StageOutcomes {
  // Required: the pose the points were measured in (RegistrationSummary::reliable()).
  const RegistrationSummary* registration = nullptr;
  // Gates when segmentation ran and refused the registered scan (a termination other than
  // kNotRun / kSuccess; cancelled runs never reach the verdict).
  const SegmentationSummary* segmentation = nullptr;
  // The faces after DecideFaceVerdict, faces[i].id == i + 1.
  const std::vector<FaceResult>* faces = nullptr;

  // The outcomes an InspectionResult holds (its registration, segmentation and faces).
  static StageOutcomes Of(const InspectionResult& result);
};

// The part's gate and why.
struct PartVerdict {
  Verdict verdict = Verdict::kInconclusive;
  std::vector<VerdictReason> reasons;  // part-level first, then every non-PASS face's
};

// Part verdict from the stages' outcomes. Part-level rules first, in order:
//   segmentation refused the registered scan                                 -> INCONCLUSIVE
//   registration unreliable (and gating.require_reliable_registration)      -> INCONCLUSIVE
//   no face inspected                                                        -> INCONCLUSIVE
// then the faces:
//   any inspected face FAIL                                                  -> FAIL
//   any required face INCONCLUSIVE (non-required ones are listed, not gated) -> INCONCLUSIVE
//   any face REWORK                                                          -> REWORK
//   otherwise                                                                -> PASS
// With gating.fail_overrides_inconclusive = false an INCONCLUSIVE required face wins over FAIL.
PartVerdict DecidePartVerdict(const ToleranceSpec& spec, const StageOutcomes& stages);

}  // namespace cadinspect
