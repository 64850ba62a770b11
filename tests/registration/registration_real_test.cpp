// RunRegistration through MeshIndex + CadProjector on the simulator's scan of the demo part
// and on a real model from ../shared/realdata (the accuracy goal: start within 10 deg / 5 mm,
// 30 % outliers, <= 0.0005 deg and <= 0.0005 mm at the part's centre).
#include <algorithm>
#include <cmath>

#include "acquisition/sensor_options.h"
#include "acquisition/simulator.h"
#include "cad/cad_reader.h"
#include "registration/registration.h"
#include "tests/registration/analytic_part.h"
#include "tests/registration/cad_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::LoadPart;
using testing::Part;
using testing::RegisterNear;

// The simulator's scan of the demo part (five table views, fixture table and clamps, range
// noise 0.025 mm at stand-off growing with range and incidence, 30 % spurious points):
// registered from 10 deg / 5 mm off its truth to the same half-micron bound.
TEST(RegistrationReal, SimulatedDemoScan) {
  const auto part = LoadPart(testing::FixturePath("demo/demo_part.igs"));
  ASSERT_TRUE(part);
  SimulationOptions sim;
  ASSERT_TRUE(LoadSensorOptions(testing::FixturePath("demo/sensor.yaml"), &sim.sensor).ok());
  sim.sensor.outlier_fraction = 0.3;
  sim.sensor.profile_step_mm = 0.5;  // 3x the demo's profiles: ~200 k points
  sim.seed = 3;
  Scan scan;
  ScanTruth truth;
  const SimulationSummary ss = RunSimulation(sim, part->model, &scan, &truth);
  ASSERT_TRUE(ss.ok()) << ss.message;
  Rng& rng = testing::TestRng();
  const RigidTransform start = testing::RandomPerturbation(10.0, 5.0, &rng) * truth.cad_from_scan;
  RegistrationOptions options;
  options.coarse_alignment = CoarseAlignmentMode::kNever;
  const RegistrationSummary s =
      RunRegistration(options, part->model, part->projector->index(), part->projector.get(), scan, nullptr, start);
  const PoseError e = ComparePoses(s.cad_from_scan, truth.cad_from_scan,
                                   truth.cad_from_scan.Inverse() * part->model.BoundingBox().center());
  EXPECT_TRUE(s.reliable()) << s.FullReport();
  EXPECT_GT(scan.size(), 150000u) << ss.BriefReport();
  // Rotation bound as in DemoNearStart (the plate's turn about its normal is weakly held).
  EXPECT_LE(e.rotation_deg, std::max(0.0005, 3.0 * s.rotation_sigma_deg)) << s.FullReport() << ss.BriefReport();
  EXPECT_LE(s.rotation_sigma_deg, 0.0005);
  EXPECT_LE(e.translation_mm, 0.0005) << s.FullReport();
}

// A real CATIA model (turbine blade, trimmed NURBS), 200 k points, 30 % outliers.
TEST(RegistrationReal, RealModelNearStart) {
  const std::string path = testing::SharedPath("realdata/asi-turbine-blade-iges/blade.igs");
  if (path.empty()) GTEST_SKIP() << "../shared/realdata not present";
  const auto part = LoadPart(path);
  ASSERT_TRUE(part);
  const Scan scan = testing::SampleExactScan(*part->projector, 140000, 0.025, 0.3, &testing::TestRng());
  RegistrationOptions options;
  options.coarse_alignment = CoarseAlignmentMode::kNever;
  RegistrationSummary s;
  const PoseError e = RegisterNear(*part, scan, options, &s);
  EXPECT_TRUE(s.reliable()) << s.FullReport();
  EXPECT_LE(e.rotation_deg, 0.0005) << s.FullReport();
  EXPECT_LE(e.translation_mm, 0.0005) << s.FullReport();
}

}  // namespace
}  // namespace cadinspect
