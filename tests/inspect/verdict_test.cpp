#include "inspect/verdict.h"

#include <set>
#include <string>

#include "inspect/inspection_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

// A well-covered face of 1000 points, all in the default band [-0.1, 0.1].
FaceResult GoodFace(int id) {
  FaceResult f;
  f.id = id;
  f.type = SurfaceType::kPlane;
  f.tolerance.id = id;
  f.stats.points = 1000;
  f.stats.non_outliers = 1000;
  f.stats.coverage = 0.9;
  f.stats.area_mm2 = 400.0;
  f.stats.min_mm = -0.05;
  f.stats.max_mm = 0.05;
  return f;
}

RegistrationSummary ReliableRegistration() {
  RegistrationSummary r;
  r.termination = RegistrationSummary::Termination::kConverged;
  return r;
}

// The part verdict of r's own stage outcomes, written back into r.
void DecidePart(const ToleranceSpec& spec, InspectionResult* r) {
  PartVerdict verdict = DecidePartVerdict(spec, StageOutcomes::Of(*r));
  r->verdict = verdict.verdict;
  r->reasons = std::move(verdict.reasons);
}

InspectionResult Part(std::vector<FaceResult> faces, const ToleranceSpec& spec) {
  InspectionResult result;
  result.registration = ReliableRegistration();
  result.faces = std::move(faces);
  for (FaceResult& f : result.faces) DecideFaceVerdict(spec, &f);
  DecidePart(spec, &result);
  return result;
}

TEST(Verdict, StringsAndExitCodes) {
  for (Verdict v : {Verdict::kPass, Verdict::kRework, Verdict::kFail, Verdict::kInconclusive}) {
    Verdict back;
    ASSERT_TRUE(FromString(ToString(v), &back));
    EXPECT_EQ(back, v);
  }
  EXPECT_EQ(ExitCodeFor(Verdict::kPass), 0);
  EXPECT_EQ(ExitCodeFor(Verdict::kRework), 10);
  EXPECT_EQ(ExitCodeFor(Verdict::kFail), 20);
  EXPECT_EQ(ExitCodeFor(Verdict::kInconclusive), 30);
  FaceResult f;
  f.inspected = false;
  EXPECT_EQ(FaceVerdictString(f), "NOT_INSPECTED");
}

TEST(Verdict, ReasonCodeStringsRoundTrip) {
  const ReasonCode all[] = {ReasonCode::kRegistrationUnreliable, ReasonCode::kSegmentationFailed,
                            ReasonCode::kNoInspectedFace, ReasonCode::kDeficit, ReasonCode::kExcess,
                            ReasonCode::kForm, ReasonCode::kSize, ReasonCode::kFitFailed,
                            ReasonCode::kTooFewPoints, ReasonCode::kCoverage};
  std::set<std::string> texts;
  for (ReasonCode c : all) {
    ReasonCode back;
    ASSERT_TRUE(FromString(ToString(c), &back)) << ToString(c);
    EXPECT_EQ(back, c);
    texts.insert(ToString(c));
  }
  EXPECT_EQ(texts.size(), std::size(all));  // every code its own key
  EXPECT_STREQ(ToString(ReasonCode::kRegistrationUnreliable), "registration_unreliable");
  ReasonCode code;
  EXPECT_FALSE(FromString("PASS", &code));
}

// A segmentation that refused the registered scan is an explicit input of the part verdict:
// INCONCLUSIVE whatever the faces say, its reason first; a segmentation that did not run
// (no pose) or succeeded does not gate.
TEST(Verdict, SegmentationRefusalIsInconclusive) {
  ToleranceSpec spec;
  FaceResult dent = GoodFace(1);
  dent.stats.below_band = 50;
  InspectionResult r;
  r.registration = ReliableRegistration();
  r.registration.flags.push_back(RegistrationFlag::kResidualTooHigh);
  r.faces = {dent};
  DecideFaceVerdict(spec, &r.faces[0]);
  r.segmentation.termination = SegmentationSummary::Termination::kPoseMismatch;
  r.segmentation.message = "median distance 3 mm";
  DecidePart(spec, &r);
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  ASSERT_GE(r.reasons.size(), 3u);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kSegmentationFailed);
  EXPECT_THAT(r.reasons[0].text, HasSubstr("pose_mismatch"));
  EXPECT_THAT(r.reasons[0].text, HasSubstr("median distance 3 mm"));
  EXPECT_EQ(r.reasons[1].code, ReasonCode::kRegistrationUnreliable);
  EXPECT_EQ(r.reasons[2].code, ReasonCode::kDeficit);
  for (auto t : {SegmentationSummary::Termination::kNotRun, SegmentationSummary::Termination::kSuccess}) {
    r.segmentation.termination = t;
    spec.gating.require_reliable_registration = false;
    DecidePart(spec, &r);
    EXPECT_EQ(r.verdict, Verdict::kFail) << ToString(t);
    EXPECT_EQ(r.reasons[0].code, ReasonCode::kDeficit);
  }
}

// docs/verdict_rules.md, example 1: everything in band and covered.
TEST(Verdict, PassWhenEverythingHolds) {
  const ToleranceSpec spec;
  const InspectionResult r = Part({GoodFace(1), GoodFace(2)}, spec);
  EXPECT_EQ(r.verdict, Verdict::kPass);
  EXPECT_TRUE(r.reasons.empty());
}

// Example 2: a bump of +0.3 mm on face 2: 40 points above the upper band -> REWORK.
TEST(Verdict, ExcessOnlyIsRework) {
  const ToleranceSpec spec;
  FaceResult bump = GoodFace(2);
  bump.stats.above_band = 40;
  bump.stats.max_mm = 0.3;
  bump.stats.worst_excess = {true, 17, Eigen::Vector3d(1, 2, 3), 0.3};
  bump.stats.excess_volume_mm3 = 1.5;
  const InspectionResult r = Part({GoodFace(1), bump}, spec);
  EXPECT_EQ(r.verdict, Verdict::kRework);
  EXPECT_EQ(r.faces[1].verdict, Verdict::kRework);
  ASSERT_EQ(r.reasons.size(), 1u);
  EXPECT_EQ(r.reasons[0].face_id, 2);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kExcess);
  EXPECT_THAT(r.reasons[0].text, HasSubstr("worst excess +0.3000 mm"));
  EXPECT_THAT(r.reasons[0].text, HasSubstr("1.5 mm^3 to remove"));
}

// Example 3: a dent of -0.3 mm on face 1 -> FAIL, even next to a REWORK face.
TEST(Verdict, DeficitIsFail) {
  const ToleranceSpec spec;
  FaceResult dent = GoodFace(1);
  dent.stats.below_band = 25;
  dent.stats.worst_deficit = {true, 3, Eigen::Vector3d::Zero(), -0.3};
  FaceResult bump = GoodFace(2);
  bump.stats.above_band = 10;
  const InspectionResult r = Part({dent, bump}, spec);
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_EQ(r.faces[0].verdict, Verdict::kFail);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kDeficit);
}

TEST(Verdict, AllowedFractionTolerratesIsolatedPoints) {
  ToleranceSpec spec;
  FaceResult f = GoodFace(1);
  f.stats.below_band = 1;  // 0.1 % of the points
  f.tolerance.max_out_of_band_fraction = 0.002;
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kPass);
  f.tolerance.max_out_of_band_fraction = 0.0;  // the default: any inlier outside counts
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kFail);
}

// Example 4: the required face is occluded -> INCONCLUSIVE, naming the face and why.
TEST(Verdict, UncoveredRequiredFaceIsInconclusive) {
  const ToleranceSpec spec;
  FaceResult hidden = GoodFace(2);
  hidden.stats.points = hidden.stats.non_outliers = 3;
  hidden.stats.coverage = 0.01;
  InspectionResult r = Part({GoodFace(1), hidden}, spec);
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  ASSERT_EQ(r.reasons.size(), 2u);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kTooFewPoints);
  EXPECT_EQ(r.reasons[1].code, ReasonCode::kCoverage);
  EXPECT_THAT(r.reasons[1].text, HasSubstr("face 2: coverage 1 % below min_coverage 30 %"));
  // Not required: reported, not gated.
  hidden.tolerance.required = false;
  r = Part({GoodFace(1), hidden}, spec);
  EXPECT_EQ(r.verdict, Verdict::kPass);
  EXPECT_EQ(r.faces[1].verdict, Verdict::kInconclusive);
  EXPECT_THAT(r.reasons[0].text, HasSubstr("not gated"));
  // Not inspected: ignored entirely.
  hidden.inspected = false;
  r = Part({GoodFace(1), hidden}, spec);
  EXPECT_EQ(r.verdict, Verdict::kPass);
  EXPECT_TRUE(r.reasons.empty());
}

TEST(Verdict, ReworkOnAPoorlyCoveredFaceIsInconclusive) {
  // The unseen part could be missing material: removal cannot be promised.
  const ToleranceSpec spec;
  FaceResult f = GoodFace(1);
  f.stats.above_band = 10;
  f.stats.coverage = 0.1;
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kInconclusive);
}

TEST(Verdict, FailOverridesInconclusiveUnlessThePolicySaysOtherwise) {
  ToleranceSpec spec;
  FaceResult dent = GoodFace(1);
  dent.stats.below_band = 50;
  FaceResult hidden = GoodFace(2);
  hidden.stats.coverage = 0.0;
  EXPECT_EQ(Part({dent, hidden}, spec).verdict, Verdict::kFail);
  spec.gating.fail_overrides_inconclusive = false;
  EXPECT_EQ(Part({dent, hidden}, spec).verdict, Verdict::kInconclusive);
}

// Example 5: the registration flagged itself -> INCONCLUSIVE whatever the faces say.
TEST(Verdict, UnreliableRegistrationIsInconclusive) {
  ToleranceSpec spec;
  FaceResult dent = GoodFace(1);
  dent.stats.below_band = 50;
  InspectionResult r;
  r.registration = ReliableRegistration();
  r.registration.flags.push_back(RegistrationFlag::kResidualTooHigh);
  r.faces = {dent};
  DecideFaceVerdict(spec, &r.faces[0]);
  DecidePart(spec, &r);
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kRegistrationUnreliable);
  EXPECT_THAT(r.reasons[0].text, HasSubstr("residual_too_high"));
  // Deciding twice does not duplicate the part-level reason.
  DecidePart(spec, &r);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kRegistrationUnreliable);
  EXPECT_NE(r.reasons[1].code, ReasonCode::kRegistrationUnreliable);
  spec.gating.require_reliable_registration = false;
  DecidePart(spec, &r);
  EXPECT_EQ(r.verdict, Verdict::kFail);
}

TEST(Verdict, NoInspectedFaceIsInconclusive) {
  FaceResult f = GoodFace(1);
  f.inspected = false;
  const InspectionResult r = Part({f}, ToleranceSpec{});
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kNoInspectedFace);
}

FormFitResult Fitted(double form_error, double radius_dev, double outward_sign) {
  FormFitResult f;
  f.fitted = true;
  f.form_error_mm = form_error;
  f.radius_mm = 10.0 + radius_dev;
  f.nominal_radius_mm = 10.0;
  f.outward_sign = outward_sign;
  return f;
}

// Example 6: flatness 0.05 > 0.03 with nothing below the band: removable -> REWORK;
// the strict policy makes it FAIL.
TEST(Verdict, FormErrorIsReworkUnlessStrict) {
  ToleranceSpec spec;
  FaceResult f = GoodFace(1);
  f.tolerance.form.flatness_mm = 0.03;
  f.form = Fitted(0.05, 0.0, 1.0);
  f.form->minimum_zone_mm = 0.045;
  InspectionResult r = Part({f}, spec);
  EXPECT_EQ(r.verdict, Verdict::kRework);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kForm);
  EXPECT_THAT(r.reasons[0].text, HasSubstr("flatness 0.0450 mm exceeds 0.0300 mm"));  // minimum zone used
  spec.gating.form_errors = FormErrorPolicy::kStrict;
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kFail);
  f.form->minimum_zone_mm = 0.02;  // the minimum zone holds though the fit's PV does not
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kPass);
}

// Example 7: size on a shaft vs a hole.
TEST(Verdict, SizeErrorSideDependsOnMaterial) {
  const ToleranceSpec spec;
  FaceResult f = GoodFace(1);
  f.type = SurfaceType::kCylinder;
  f.tolerance.size = SizeTolerance{std::nullopt, -0.02, 0.02};
  f.form = Fitted(0.01, +0.05, +1.0);  // shaft too big: turn it down
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kRework);
  f.form = Fitted(0.01, -0.05, +1.0);  // shaft too small: scrap
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kFail);
  f.form = Fitted(0.01, +0.05, -1.0);  // hole too big: scrap
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kFail);
  f.form = Fitted(0.01, -0.05, -1.0);  // hole too small: bore it out
  const InspectionResult r = Part({f}, spec);
  EXPECT_EQ(r.verdict, Verdict::kRework);
  EXPECT_THAT(r.reasons[0].text, HasSubstr("excess material"));
  f.tolerance.size = SizeTolerance{10.1, -0.02, 0.02};  // explicit nominal overrides the CAD's
  f.form = Fitted(0.01, 0.1, 1.0);
  EXPECT_EQ(Part({f}, spec).verdict, Verdict::kPass);
}

TEST(Verdict, FormToleranceWithoutFitIsInconclusive) {
  FaceResult f = GoodFace(1);
  f.tolerance.form.flatness_mm = 0.03;
  const InspectionResult r = Part({f}, ToleranceSpec{});
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  EXPECT_EQ(r.reasons[0].code, ReasonCode::kFitFailed);
}

TEST(Verdict, ProfileZoneAboutNominal) {
  FaceResult f = GoodFace(1);
  f.tolerance.form.profile_mm = 0.08;  // +-0.04 about nominal; stats span -0.05 .. +0.05
  EXPECT_EQ(Part({f}, ToleranceSpec{}).verdict, Verdict::kFail);
  f.stats.min_mm = -0.03;
  EXPECT_EQ(Part({f}, ToleranceSpec{}).verdict, Verdict::kRework);
}

}  // namespace
}  // namespace cadinspect
