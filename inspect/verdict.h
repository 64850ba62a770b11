#pragma once
// Verdict rules (issue 7, docs/verdict_rules.md): PASS / REWORK / FAIL / INCONCLUSIVE per face
// and for the part, with the reasons that led there.

#include <string>
#include <vector>

namespace cadinspect {

struct FaceResult;
struct InspectionResult;
struct RegistrationSummary;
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
// 0, 10, 20, 30 (DESIGN.md).
int ExitCodeFor(Verdict verdict);
// The face column of tables and files: the verdict, or "NOT_INSPECTED".
std::string FaceVerdictString(const FaceResult& face);

// Why a verdict was reached: one rule that fired, on a face (face_id > 0) or on the part.
struct VerdictReason {
  Verdict verdict = Verdict::kPass;  // what this reason implies on its own
  int face_id = 0;                   // 0: a part-level reason (registration, ...)
  std::string code;                  // stable key: "registration_unreliable", "coverage",
                                     // "too_few_points", "excess", "deficit", "form", "size",
                                     // "no_inspected_face", "fit_failed"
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

// Part verdict from the faces and the registration: sets result->verdict and result->reasons
// (part-level reasons first, then every non-PASS face's reasons). In order:
//   registration unreliable (and gating.require_reliable_registration)      -> INCONCLUSIVE
//   no face inspected                                                        -> INCONCLUSIVE
//   any inspected face FAIL                                                  -> FAIL
//   any required face INCONCLUSIVE (non-required ones are listed, not gated) -> INCONCLUSIVE
//   any face REWORK                                                          -> REWORK
//   otherwise                                                                -> PASS
// With gating.fail_overrides_inconclusive = false an INCONCLUSIVE required face wins over FAIL.
void DecidePartVerdict(const ToleranceSpec& spec, InspectionResult* result);

}  // namespace cadinspect
