#include "inspect/verdict.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/number_format.h"
#include "inspect/inspection_result.h"

namespace cadinspect {
namespace {

std::string Mm(double v) { return FormatSignedMm(v, 4) + " mm"; }

std::string Percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g %%", 100.0 * fraction);
  return buf;
}

void Add(FaceResult* face, Verdict v, ReasonCode code, const std::string& text) {
  face->reasons.push_back({v, face->id, code, "face " + std::to_string(face->id) + ": " + text});
}

// Form zone actually measured for one tolerance key (NaN when no fit).
double FormZone(const FormFitResult& form, bool flatness) {
  if (flatness && std::isfinite(form.minimum_zone_mm)) return form.minimum_zone_mm;
  return form.form_error_mm;
}

}  // namespace

const char* ToString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass: return "PASS";
    case Verdict::kRework: return "REWORK";
    case Verdict::kFail: return "FAIL";
    case Verdict::kInconclusive: return "INCONCLUSIVE";
  }
  return "INCONCLUSIVE";
}

bool FromString(const std::string& text, Verdict* verdict) {
  for (Verdict v : {Verdict::kPass, Verdict::kRework, Verdict::kFail, Verdict::kInconclusive}) {
    if (text == ToString(v)) {
      *verdict = v;
      return true;
    }
  }
  return false;
}

const char* ToString(ReasonCode code) {
  switch (code) {
    case ReasonCode::kRegistrationUnreliable: return "registration_unreliable";
    case ReasonCode::kSegmentationFailed: return "segmentation_failed";
    case ReasonCode::kNoInspectedFace: return "no_inspected_face";
    case ReasonCode::kDeficit: return "deficit";
    case ReasonCode::kExcess: return "excess";
    case ReasonCode::kForm: return "form";
    case ReasonCode::kSize: return "size";
    case ReasonCode::kFitFailed: return "fit_failed";
    case ReasonCode::kTooFewPoints: return "too_few_points";
    case ReasonCode::kCoverage: return "coverage";
  }
  return "no_inspected_face";
}

bool FromString(const std::string& text, ReasonCode* code) {
  for (ReasonCode c : {ReasonCode::kRegistrationUnreliable, ReasonCode::kSegmentationFailed, ReasonCode::kNoInspectedFace,
                       ReasonCode::kDeficit, ReasonCode::kExcess, ReasonCode::kForm, ReasonCode::kSize,
                       ReasonCode::kFitFailed, ReasonCode::kTooFewPoints, ReasonCode::kCoverage}) {
    if (text == ToString(c)) {
      *code = c;
      return true;
    }
  }
  return false;
}

int ExitCodeFor(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass: return 0;
    case Verdict::kRework: return 10;
    case Verdict::kFail: return 20;
    case Verdict::kInconclusive: return 30;
  }
  return 30;
}

std::string FaceVerdictString(const FaceResult& face) {
  return face.inspected ? ToString(face.verdict) : "NOT_INSPECTED";
}

void DecideFaceVerdict(const ToleranceSpec& spec, FaceResult* face) {
  face->reasons.clear();
  if (!face->inspected) return;
  const FaceTolerance& t = face->tolerance;
  const DeviationStatistics& s = face->stats;
  const bool strict = spec.gating.form_errors == FormErrorPolicy::kStrict;
  const double n = static_cast<double>(s.non_outliers);
  bool fail = false, inconclusive = false, rework = false;

  // Band: deficit (missing material) fails, excess can be removed.
  if (s.non_outliers > 0 && s.below_band / n > t.max_out_of_band_fraction) {
    fail = true;
    std::ostringstream m;
    m << s.below_band << " of " << s.non_outliers << " points (" << Percent(s.below_band / n)
      << ") below the lower band " << Mm(t.lower_mm) << "; worst deficit " << Mm(s.worst_deficit.deviation_mm);
    Add(face, Verdict::kFail, ReasonCode::kDeficit, m.str());
  }
  if (s.non_outliers > 0 && s.above_band / n > t.max_out_of_band_fraction) {
    rework = true;
    std::ostringstream m;
    char vol[32];
    std::snprintf(vol, sizeof(vol), "%.4g", s.excess_volume_mm3);
    m << s.above_band << " of " << s.non_outliers << " points (" << Percent(s.above_band / n)
      << ") above the upper band " << Mm(t.upper_mm) << "; worst excess " << Mm(s.worst_excess.deviation_mm)
      << "; about " << vol << " mm^3 to remove";
    Add(face, Verdict::kRework, ReasonCode::kExcess, m.str());
  }

  // Form tolerances: fixable by removal unless material is missing (then the band already
  // failed) or the policy is strict.
  const FormTolerances& ft = t.form;
  const bool has_form_tolerance = ft.flatness_mm || ft.cylindricity_mm || ft.circularity_mm || ft.sphericity_mm;
  if ((has_form_tolerance || t.size) && (!face->form || !face->form->fitted)) {
    inconclusive = true;
    Add(face, Verdict::kInconclusive, ReasonCode::kFitFailed,
        "form/size tolerance could not be checked: " + (face->form ? face->form->message : std::string("no form fit")));
  } else if (face->form && face->form->fitted) {
    const FormFitResult& f = *face->form;
    struct Check {
      const char* key;
      const std::optional<double>* tolerance_mm;
      bool flatness;
    };
    const Check checks[] = {{"flatness", &ft.flatness_mm, true},
                            {"cylindricity", &ft.cylindricity_mm, false},
                            {"circularity", &ft.circularity_mm, false},
                            {"sphericity", &ft.sphericity_mm, false}};
    for (const auto& [key, tol, flatness] : checks) {
      if (!*tol) continue;
      const double zone = FormZone(f, flatness);
      if (zone > **tol) {
        const Verdict v = strict ? Verdict::kFail : Verdict::kRework;
        (strict ? fail : rework) = true;
        Add(face, v, ReasonCode::kForm, std::string(key) + " " + Mm(zone).substr(1) + " exceeds " + Mm(**tol).substr(1) +
                                 (strict ? "" : " (removable: no material missing beyond the band)"));
      }
    }
    if (t.size) {
      const double nominal = t.size->nominal_mm ? *t.size->nominal_mm : f.nominal_radius_mm;
      const double dev = f.radius_mm - nominal;
      if (!std::isfinite(dev)) {
        inconclusive = true;
        Add(face, Verdict::kInconclusive, ReasonCode::kFitFailed, "size could not be checked: no nominal radius");
      } else if (dev < t.size->lower_mm || dev > t.size->upper_mm) {
        // Radius too large on a shaft / too small on a hole is excess material.
        const bool excess = (dev > t.size->upper_mm) == (f.outward_sign > 0.0);
        const Verdict v = (excess && !strict) ? Verdict::kRework : Verdict::kFail;
        (v == Verdict::kFail ? fail : rework) = true;
        std::ostringstream m;
        m << "radius " << f.radius_mm << " mm is " << Mm(dev) << " from nominal " << nominal << " mm, band ["
          << Mm(t.size->lower_mm) << ", " << Mm(t.size->upper_mm) << "] ("
          << (excess ? "excess material" : "material missing") << ")";
        Add(face, v, ReasonCode::kSize, m.str());
      }
    }
  }
  // Profile of surface: a zone of width `profile` centred on the nominal surface.
  if (ft.profile_mm && s.non_outliers > 0) {
    const double half = 0.5 * *ft.profile_mm;
    if (s.min_mm < -half) {
      fail = true;
      Add(face, Verdict::kFail, ReasonCode::kForm, "profile: deviation " + Mm(s.min_mm) + " outside the zone +-" + Mm(half).substr(1));
    } else if (s.max_mm > half) {
      const Verdict v = strict ? Verdict::kFail : Verdict::kRework;
      (strict ? fail : rework) = true;
      Add(face, v, ReasonCode::kForm, "profile: deviation " + Mm(s.max_mm) + " outside the zone +-" + Mm(half).substr(1));
    }
  }

  // Enough data to tell?
  if (s.non_outliers < t.min_points) {
    inconclusive = true;
    Add(face, Verdict::kInconclusive, ReasonCode::kTooFewPoints,
        std::to_string(s.non_outliers) + " points, fewer than min_points " + std::to_string(t.min_points));
  }
  if (s.coverage < t.min_coverage) {
    inconclusive = true;
    Add(face, Verdict::kInconclusive, ReasonCode::kCoverage,
        "coverage " + Percent(s.coverage) + " below min_coverage " + Percent(t.min_coverage));
  }
  face->verdict = fail ? Verdict::kFail
                       : inconclusive ? Verdict::kInconclusive : rework ? Verdict::kRework : Verdict::kPass;
}

StageOutcomes StageOutcomes::Of(const InspectionResult& result) {
  StageOutcomes stages;
  stages.registration = &result.registration;
  stages.segmentation = &result.segmentation;
  stages.faces = &result.faces;
  return stages;
}

namespace {

// The part-level gates, in the order their reasons are listed. Each appends its reason when
// it fires; every one of them means the part could not be told (INCONCLUSIVE).

void SegmentationGate(const SegmentationSummary* seg, std::vector<VerdictReason>* reasons) {
  if (!seg || seg->termination == SegmentationSummary::Termination::kNotRun || seg->ok()) return;
  reasons->push_back({Verdict::kInconclusive, 0, ReasonCode::kSegmentationFailed,
                      std::string("segmentation refused the registered scan (") + ToString(seg->termination) +
                          "): " + seg->message});
}

void RegistrationGate(const GatingPolicy& gating, const RegistrationSummary* reg,
                      std::vector<VerdictReason>* reasons) {
  if (!gating.require_reliable_registration) return;
  if (!reg) {
    reasons->push_back({Verdict::kInconclusive, 0, ReasonCode::kRegistrationUnreliable,
                        "registration is not reliable (not run)"});
    return;
  }
  if (reg->reliable()) return;
  std::string flags;
  for (RegistrationFlag f : reg->flags) flags += (flags.empty() ? "" : ", ") + std::string(ToString(f));
  std::string text = std::string("registration is not reliable (") + ToString(reg->termination) +
                     (flags.empty() ? "" : "; " + flags) + ")";
  if (!reg->message.empty()) text += ": " + reg->message;
  reasons->push_back({Verdict::kInconclusive, 0, ReasonCode::kRegistrationUnreliable, text});
}

void InspectedFaceGate(int inspected_faces, std::vector<VerdictReason>* reasons) {
  if (inspected_faces > 0) return;
  reasons->push_back({Verdict::kInconclusive, 0, ReasonCode::kNoInspectedFace, "no face was inspected"});
}

}  // namespace

PartVerdict DecidePartVerdict(const ToleranceSpec& spec, const StageOutcomes& stages) {
  static const std::vector<FaceResult> kNoFaces;
  const std::vector<FaceResult>& faces = stages.faces ? *stages.faces : kNoFaces;
  int inspected = 0;
  bool any_fail = false, any_required_inconclusive = false, any_rework = false;
  for (const FaceResult& f : faces) {
    if (!f.inspected) continue;
    ++inspected;
    any_fail = any_fail || f.verdict == Verdict::kFail;
    any_rework = any_rework || f.verdict == Verdict::kRework;
    any_required_inconclusive = any_required_inconclusive || (f.verdict == Verdict::kInconclusive && f.tolerance.required);
  }
  PartVerdict out;
  SegmentationGate(stages.segmentation, &out.reasons);
  RegistrationGate(spec.gating, stages.registration, &out.reasons);
  InspectedFaceGate(inspected, &out.reasons);
  Verdict v = Verdict::kPass;
  if (!out.reasons.empty()) {
    v = Verdict::kInconclusive;
  } else if (any_fail && (spec.gating.fail_overrides_inconclusive || !any_required_inconclusive)) {
    v = Verdict::kFail;
  } else if (any_required_inconclusive) {
    v = Verdict::kInconclusive;
  } else if (any_rework) {
    v = Verdict::kRework;
  }
  for (const FaceResult& f : faces) {
    if (!f.inspected || f.verdict == Verdict::kPass) continue;
    for (VerdictReason r : f.reasons) {
      if (r.verdict == Verdict::kInconclusive && !f.tolerance.required) r.text += " (face not required: not gated)";
      out.reasons.push_back(r);
    }
  }
  out.verdict = v;
  return out;
}

}  // namespace cadinspect
