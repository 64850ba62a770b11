// RunInspection end to end on the simulated demo part (fixtures/demo: IGES part, sensor and
// tolerance spec; defects as in defects_*.yaml), against the simulator's truth.
#include "inspect/inspection.h"

#include <cmath>

#include "acquisition/sensor_options.h"
#include "acquisition/simulator.h"
#include "cad/analytic_faces.h"
#include "cad/cad_reader.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

struct Demo {
  CadModel model;
  std::unique_ptr<CadProjector> projector;
  ToleranceSpec spec;
};

Demo* LoadDemo() {
  static std::unique_ptr<Demo> demo = [] {
    auto d = std::make_unique<Demo>();
    CadReadSummary summary;
    Status st = ReadCadModel(testing::FixturePath("demo/demo_part.igs"), CadReadOptions(), &d->model, &summary);
    if (!st.ok()) return std::unique_ptr<Demo>();
    d->projector = CadProjector::Build(d->model, ProjectionOptions{}, &st);
    if (!d->projector || !LoadToleranceSpec(testing::FixturePath("demo/tolerances.yaml"), &d->spec).ok()) {
      return std::unique_ptr<Demo>();
    }
    return d;
  }();
  return demo.get();
}

struct Simulated {
  Scan scan;
  ScanTruth truth;
};

// The demo sensor (five table views, sigma 0.025 mm) on model with optional defects YAML.
Simulated Simulate(const CadModel& model, uint64_t seed, const std::string& defects_yaml = "",
                   double outlier_fraction = 0.0) {
  SimulationOptions sim;
  EXPECT_TRUE(LoadSensorOptions(testing::FixturePath("demo/sensor.yaml"), &sim.sensor).ok());
  sim.sensor.outlier_fraction = outlier_fraction;
  sim.seed = seed;
  sim.scan_from_cad = RigidTransform::FromTranslationEulerDeg({15, -10, 0}, {3, -2, 30});
  if (!defects_yaml.empty()) EXPECT_TRUE(ParseDefectSpec(defects_yaml, "defects", &sim.defects).ok());
  Simulated s;
  const SimulationSummary summary = RunSimulation(sim, model, &s.scan, &s.truth);
  EXPECT_TRUE(summary.ok()) << summary.message;
  return s;
}

struct Inspected {
  InspectionSummary summary;
  InspectionResult result;
};

// Registration starts 5 deg / 3 mm off the truth (any-pose alignment is registration's own
// test); everything else runs as `cadinspect inspect` does.
Inspected Inspect(const Demo& demo, const Simulated& s, const ToleranceSpec& spec) {
  Rng rng(11);
  const Eigen::Vector3d axis = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  const RigidTransform start =
      RigidTransform::FromRotationVector(axis * 5.0 * M_PI / 180.0, Eigen::Vector3d(3, 0, 0)) * s.truth.cad_from_scan;
  InspectionOptions options;
  options.registration.coarse_alignment = CoarseAlignmentMode::kNever;
  Inspected out;
  out.summary = RunInspection(options, demo.model, *demo.projector, s.scan, spec, &out.result, nullptr, start);
  return out;
}

const char* kBump = "defects:\n  - {face: 1, type: bump, height_mm: 0.3, radius_mm: 8, center_mm: [-10, -15, 20]}\n";
const char* kDent = "defects:\n  - {face: 19, type: dent, depth_mm: 0.3, radius_mm: 6}\n";

TEST(InspectionOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(InspectionOptions{}.Check(&error)) << error;
}

TEST(InspectionSummary, TerminationStringsRoundTrip) {
  using T = InspectionSummary::Termination;
  for (T t : {T::kNotRun, T::kSuccess, T::kRegistrationFailed, T::kSegmentationFailed, T::kInvalidInput, T::kCancelled}) {
    T back;
    ASSERT_TRUE(FromString(ToString(t), &back));
    EXPECT_EQ(back, t);
  }
}

// Nominal scan: PASS, and per face the mean and sigma of the deviations agree with the truth's
// measured deviations of the same points: mean within 0.002 mm (registration error is < 0.001
// mm at the part, the exact projection adds nothing), sigma within 10 %.
TEST(Inspection, NominalDemoScanPassesAndMatchesTruth) {
  const Demo* demo = LoadDemo();
  ASSERT_TRUE(demo);
  const Simulated s = Simulate(demo->model, 1);
  const Inspected r = Inspect(*demo, s, demo->spec);
  ASSERT_EQ(r.summary.termination, InspectionSummary::Termination::kSuccess) << r.summary.message;
  EXPECT_EQ(r.result.verdict, Verdict::kPass) << FaceTable(r.result) << r.summary.message;
  int compared = 0;
  for (const FaceResult& f : r.result.faces) {
    // Faces with >= 200 points: on the tiny pad sides (~60 points) one edge point that
    // segmentation gives the wrong face moves sigma by 10 % alone (segmentation's accuracy is
    // tested in tests/segmentation).
    if (!f.inspected || f.stats.non_outliers < 200) continue;
    double sum = 0.0, sum_sq = 0.0;
    int n = 0;
    for (size_t i = 0; i < r.result.points.size(); ++i) {
      const PointRecord& p = r.result.points[i];
      if (p.face_id != f.id || p.status == PointStatus::kOutlier) continue;
      const double t = s.truth.points[i].measured_deviation_mm;
      if (!std::isfinite(t)) continue;  // a spurious point labelled with the face
      sum += t;
      sum_sq += t * t;
      ++n;
    }
    ASSERT_GT(n, 0);
    const double mean = sum / n, sigma = std::sqrt(std::max(0.0, sum_sq / n - mean * mean) * n / (n - 1));
    SCOPED_TRACE("face " + std::to_string(f.id));
    EXPECT_NEAR(f.stats.mean_mm, mean, 0.002);
    EXPECT_NEAR(f.stats.sigma_mm, sigma, 0.1 * sigma);
    ++compared;
  }
  EXPECT_GE(compared, 10);
  // Form fits ran on the analytic faces and their form errors are noise-sized.
  ASSERT_TRUE(r.result.faces[0].form && r.result.faces[0].form->fitted);
  EXPECT_LT(r.result.faces[0].form->axis_angle_deg, 0.01);
  ASSERT_TRUE(r.result.faces[15].form && r.result.faces[15].form->fitted);  // the hole, R 5
  EXPECT_NEAR(r.result.faces[15].form->radius_deviation_mm, 0.0, 0.01);
  EXPECT_EQ(r.result.faces[15].form->outward_sign, -1.0);  // a bore
}

TEST(Inspection, BumpIsReworkOnItsFace) {
  const Demo* demo = LoadDemo();
  ASSERT_TRUE(demo);
  const Inspected r = Inspect(*demo, Simulate(demo->model, 3, kBump), demo->spec);
  EXPECT_EQ(r.result.verdict, Verdict::kRework) << FaceTable(r.result);
  EXPECT_EQ(r.result.faces[0].verdict, Verdict::kRework);
  for (const FaceResult& f : r.result.faces) {
    if (f.id != 1 && f.inspected && f.tolerance.required) EXPECT_EQ(f.verdict, Verdict::kPass) << "face " << f.id;
  }
  const DeviationStatistics& s = r.result.faces[0].stats;
  // The worst excess is the bump's top: +0.3 mm within noise (4 sigma = 0.1 mm), at its centre
  // within the bump's radius.
  EXPECT_NEAR(s.worst_excess.deviation_mm, 0.3, 0.1);
  EXPECT_LT((s.worst_excess.point_in_cad - Eigen::Vector3d(-10, -15, 20)).norm(), 8.0);
  EXPECT_GT(s.excess_volume_mm3, 0.0);
  ASSERT_FALSE(r.result.reasons.empty());
  EXPECT_EQ(r.result.reasons[0].face_id, 1);
}

TEST(Inspection, NominalScanWithThirtyPercentOutliersPasses) {
  // Clutter, speckle and multipath: what labelling lets through stands isolated and must not
  // gate the part (InspectionOptions::defect_min_support).
  const Demo* demo = LoadDemo();
  ASSERT_TRUE(demo);
  const Inspected r = Inspect(*demo, Simulate(demo->model, 2, "", 0.3), demo->spec);
  EXPECT_EQ(r.result.verdict, Verdict::kPass) << FaceTable(r.result);
}

TEST(Inspection, SmallBumpIsStillRework) {
  // A 0.3 mm bump of radius 2.5 mm: the smallest defect the support rule is documented to keep
  // (> 10 samples at this sensor's spacing).
  const Demo* demo = LoadDemo();
  ASSERT_TRUE(demo);
  const char* small = "defects:\n  - {face: 1, type: bump, height_mm: 0.3, radius_mm: 2.5, center_mm: [-10, -15, 20]}\n";
  const Inspected r = Inspect(*demo, Simulate(demo->model, 5, small), demo->spec);
  EXPECT_EQ(r.result.verdict, Verdict::kRework) << FaceTable(r.result);
  EXPECT_EQ(r.result.faces[0].verdict, Verdict::kRework);
}

TEST(Inspection, DentIsFailOnItsFace) {
  const Demo* demo = LoadDemo();
  ASSERT_TRUE(demo);
  const Inspected r = Inspect(*demo, Simulate(demo->model, 4, kDent), demo->spec);
  EXPECT_EQ(r.result.verdict, Verdict::kFail) << FaceTable(r.result);
  EXPECT_EQ(r.result.faces[18].verdict, Verdict::kFail);
  EXPECT_NEAR(r.result.faces[18].stats.worst_deficit.deviation_mm, -0.3, 0.1);
  for (const FaceResult& f : r.result.faces) {
    if (f.id != 19 && f.inspected && f.tolerance.required) EXPECT_EQ(f.verdict, Verdict::kPass) << "face " << f.id;
  }
}

// The boss top (face 18, required) hidden: its points removed from the nominal scan.
TEST(Inspection, OccludedRequiredFaceIsInconclusive) {
  const Demo* demo = LoadDemo();
  ASSERT_TRUE(demo);
  Simulated s = Simulate(demo->model, 1);
  Simulated kept;
  kept.truth = s.truth;
  kept.truth.points.clear();
  for (size_t i = 0; i < s.scan.points.size(); ++i) {
    if (s.truth.points[i].face_id == 18) continue;
    kept.scan.points.push_back(s.scan.points[i]);
    kept.truth.points.push_back(s.truth.points[i]);
  }
  const Inspected r = Inspect(*demo, kept, demo->spec);
  EXPECT_EQ(r.result.verdict, Verdict::kInconclusive) << FaceTable(r.result);
  EXPECT_EQ(r.result.faces[17].verdict, Verdict::kInconclusive);
  bool named = false;
  for (const VerdictReason& reason : r.result.reasons) named = named || reason.face_id == 18;
  EXPECT_TRUE(named);
}

// A plain 80 x 60 x 20 block (no boss, pad, hole or fillets) scanned and inspected as the demo
// part: whatever the registration makes of it, it must not PASS.
TEST(Inspection, DifferentPartIsNotPass) {
  const Demo* demo = LoadDemo();
  ASSERT_TRUE(demo);
  const Simulated s = Simulate(MakeBoxModel(Eigen::Vector3d(80, 60, 20), 8), 5);
  const Inspected r = Inspect(*demo, s, demo->spec);
  EXPECT_NE(r.result.verdict, Verdict::kPass) << FaceTable(r.result);
}

}  // namespace
}  // namespace cadinspect
