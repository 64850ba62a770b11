// RunSceneRegistration against the simulator's truth: a clean isolated scan is registered as
// before; the demo part on a table between two clamps, seen by a camera-like sensor, is found
// once the scene stage has set the table aside; a CAD-frame crop; bad input.
#include "registration/scene_registration.h"

#include <cmath>

#include "acquisition/simulator.h"
#include "cad/projection.h"
#include "tests/registration/cad_part.h"
#include "tests/registration/scene_fixture.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::LoadPart;

const testing::Part& DemoPart() {
  static const std::unique_ptr<testing::Part> part = LoadPart(testing::FixturePath("demo/demo_part.igs"));
  return *part;
}

Scan DemoScan(ScanTruth* truth) {
  SimulationOptions sim;
  EXPECT_TRUE(LoadSensorOptions(testing::FixturePath("demo/sensor.yaml"), &sim.sensor).ok());
  sim.sensor.outlier_fraction = 0.1;
  sim.seed = 5;
  Scan scan;
  EXPECT_TRUE(RunSimulation(sim, DemoPart().model, &scan, truth).ok());
  return scan;
}

// A clean isolated scan (the demo sensor, auto mode): the scene stage steps aside and the
// pose is today's, bit for bit.
TEST(SceneRegistration, IsolatedScanIsRegisteredAsBefore) {
  const testing::Part& part = DemoPart();
  ScanTruth truth;
  const Scan scan = DemoScan(&truth);
  SceneData data;
  const SceneRegistrationOptions options;
  const SceneRegistrationSummary s =
      RunSceneRegistration(options, part.model, part.projector->index(), part.projector.get(), scan, &data);
  const RegistrationSummary today =
      RunRegistration(options.registration, part.model, part.projector->index(), part.projector.get(), scan);
  EXPECT_EQ(s.scene.termination, ScenePreprocessingSummary::Termination::kSkipped);
  EXPECT_TRUE(data.reasons.empty());
  EXPECT_TRUE(s.registration.cad_from_scan.Matrix() == today.cad_from_scan.Matrix());
  EXPECT_EQ(s.registration.num_inliers, today.num_inliers);
  EXPECT_TRUE(s.registration.reliable()) << s.BriefReport();
}

// The part in a random upright pose on a table between two clamps, seen obliquely by a camera
// (the part a few percent of the points): the table goes, the part stays, and whatever pose the registration finds among the clutter is not called
// reliable: no other pose the clutter allows has been ruled out.
TEST(SceneRegistration, PartOnTableBetweenClampsIsFound) {
  const testing::Part& part = DemoPart();
  const std::vector<std::shared_ptr<const Mesh>> no_objects;
  for (uint64_t seed : {11, 12, 13}) {
    SimulationOptions sim = testing::MakeSceneOptions(part.model, no_objects, 0.1, seed);
    sim.random_max_tilt_deg = 20.0;
    Scan scan;
    ScanTruth truth;
    ASSERT_TRUE(RunSimulation(sim, part.model, &scan, &truth).ok());
    SceneData data;
    const SceneRegistrationSummary s = RunSceneRegistration(SceneRegistrationOptions(), part.model,
                                                            part.projector->index(), part.projector.get(), scan, &data);
    ASSERT_TRUE(s.scene.scene) << s.scene.FullReport();
    ASSERT_EQ(data.reasons.size(), scan.size());
    // Most of the part stays; what clutter stays (the clamps, table points beside the part)
    // is a minority the robust registration can outvote.
    size_t part_kept = 0, part_points = 0, clutter_kept = 0;
    for (size_t i = 0; i < scan.size(); ++i) {
      const bool surface = truth.points[i].kind == PointKind::kSurface;
      part_points += surface;
      part_kept += surface && data.kept(i);
      clutter_kept += !surface && data.kept(i);
    }
    EXPECT_GE(part_kept, 0.9 * static_cast<double>(part_points)) << s.scene.FullReport();
    EXPECT_LT(clutter_kept, part_kept) << s.scene.FullReport();
    EXPECT_GT(s.scene.sigma_mm, 0.0) << s.scene.FullReport();
    const RegistrationSummary& r = s.registration;
    EXPECT_FALSE(r.reliable()) << "seed " << seed << ": " << s.BriefReport();
    EXPECT_TRUE(r.termination == RegistrationSummary::Termination::kNoPoseFound || r.HasFlag(RegistrationFlag::kAmbiguousPose))
        << s.BriefReport();
  }
}

// The same scene with the part's points taken out: no pose found (the best pose explains
// too little of the CAD's sensor-facing surface), never a reliable one.
TEST(SceneRegistration, SceneWithoutThePartFindsNoPose) {
  const testing::Part& part = DemoPart();
  const std::vector<std::shared_ptr<const Mesh>> no_objects;
  SimulationOptions sim = testing::MakeSceneOptions(part.model, no_objects, 0.1, 11);
  sim.random_max_tilt_deg = 20.0;
  Scan scan;
  ScanTruth truth;
  ASSERT_TRUE(RunSimulation(sim, part.model, &scan, &truth).ok());
  Scan without;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (truth.points[i].kind != PointKind::kSurface) without.points.push_back(scan.points[i]);
  }
  SceneData data;
  const SceneRegistrationSummary s = RunSceneRegistration(SceneRegistrationOptions(), part.model, part.projector->index(),
                                                          part.projector.get(), without, &data);
  EXPECT_FALSE(s.registration.reliable()) << s.BriefReport();
  EXPECT_TRUE(s.registration.termination == RegistrationSummary::Termination::kNoPoseFound ||
              s.registration.termination == RegistrationSummary::Termination::kBadInput)
      << s.BriefReport();
}

// A CAD-frame box around the part: the outliers beyond it are set aside at the found pose and
// the pose stays within its uncertainty of the truth.
TEST(SceneRegistration, CadFrameCropAppliesAtTheFoundPose) {
  const testing::Part& part = DemoPart();
  ScanTruth truth;
  const Scan scan = DemoScan(&truth);
  SceneRegistrationOptions o;
  o.scene.crop.shape = CropShape::kBox;
  o.scene.crop.frame = CropFrame::kCad;
  const Eigen::AlignedBox3d box = part.model.BoundingBox();
  o.scene.crop.min_mm = box.min().array() - 1.0;
  o.scene.crop.max_mm = box.max().array() + 1.0;
  SceneData data;
  const SceneRegistrationSummary s =
      RunSceneRegistration(o, part.model, part.projector->index(), part.projector.get(), scan, &data);
  ASSERT_TRUE(s.registration.reliable()) << s.BriefReport();
  ASSERT_EQ(data.reasons.size(), scan.size());
  size_t cropped = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    const bool out = !InsideCrop(o.scene.crop, truth.cad_from_scan * scan.points[i]);
    cropped += data.reasons[i] == SceneReason::kCadCrop;
    if (truth.points[i].kind == PointKind::kSurface) EXPECT_FALSE(out);
  }
  EXPECT_GT(cropped, 0u);
  const RegistrationSummary& r = s.registration;
  const PoseError e = ComparePoses(r.cad_from_scan, truth.cad_from_scan, truth.cad_from_scan.Inverse() * r.covariance_centre_in_cad);
  EXPECT_LE(e.rotation_deg, 3.0 * r.rotation_sigma_deg) << s.BriefReport();
  EXPECT_LE(e.translation_mm, 3.0 * r.translation_sigma_mm) << s.BriefReport();
}

// A crop that leaves nothing: bad input naming the crop, no pose.
TEST(SceneRegistration, EmptyCropIsBadInputNamingTheCrop) {
  const testing::Part& part = DemoPart();
  ScanTruth truth;
  const Scan scan = DemoScan(&truth);
  SceneRegistrationOptions o;
  o.scene.crop.shape = CropShape::kSphere;
  o.scene.crop.center_mm = Eigen::Vector3d(1e4, 0, 0);
  o.scene.crop.radius_mm = 1.0;
  SceneData data;
  const SceneRegistrationSummary s =
      RunSceneRegistration(o, part.model, part.projector->index(), part.projector.get(), scan, &data);
  EXPECT_EQ(s.registration.termination, RegistrationSummary::Termination::kBadInput);
  EXPECT_NE(s.registration.message.find("crop"), std::string::npos) << s.registration.message;
  EXPECT_FALSE(s.registration.ok());
}

}  // namespace
}  // namespace cadinspect
