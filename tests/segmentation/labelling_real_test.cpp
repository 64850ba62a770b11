// The segmentation's accuracy figures on real multi-face models from
// ../shared/realdata: each part is scanned by the project's simulator (range noise 0.025 mm at
// stand-off, 30 % spurious points: speckle spikes, multipath and fixture clutter from the
// table and two clamps), labelled at the true pose with the default SegmentationOptions, and
// compared with the simulator's per-point truth. The figures and the largest groups of
// wrongly labelled points (true face -> outcome) are printed, so that a shortfall says where.
#include <cstdio>

#include "acquisition/scan.h"
#include "acquisition/simulator.h"
#include "cad/cad_reader.h"
#include "common/stopwatch.h"
#include "segmentation/labelling.h"
#include "tests/segmentation/labelling_figures.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// Reads ../shared/<relative_path>, simulates its scan with sensor, labels it and checks the
// issue's four figures.
void CheckRealModel(const char* name, const char* relative_path, const SensorOptions& sensor) {
  const std::string path = testing::SharedPath(relative_path);
  if (path.empty()) GTEST_SKIP() << "../shared/realdata not present";
  SteadyTime t = SteadyNow();
  CadModel model;
  CadReadSummary read;
  const Status st = ReadCadModel(path, CadReadOptions(), &model, &read);
  ASSERT_TRUE(st.ok()) << st.ToString();
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  ASSERT_TRUE(projector) << status.ToString();
  const double read_seconds = SecondsSince(t);

  t = SteadyNow();
  SimulationOptions sim;
  sim.sensor = sensor;
  sim.seed = 1;
  Scan scan;
  ScanTruth truth;
  const SimulationSummary simulated = RunSimulation(sim, model, &scan, &truth);
  ASSERT_TRUE(simulated.ok()) << simulated.message;
  ASSERT_EQ(truth.points.size(), scan.points.size());
  std::printf("%s\n", simulated.BriefReport().c_str());
  // The conditions: 30 % outliers, about 200 k points (test time).
  EXPECT_NEAR(truth.OutlierFraction(), 0.3, 0.01) << simulated.FullReport();
  EXPECT_GT(scan.size(), 150000u) << simulated.FullReport();
  const double simulate_seconds = SecondsSince(t);

  t = SteadyNow();
  const SegmentationOptions options;
  const Scan in_cad = TransformScan(scan, truth.cad_from_scan);
  Labelling labelling;
  const SegmentationSummary summary = RunSegmentation(options, *projector, in_cad, &labelling);
  ASSERT_TRUE(summary.ok()) << summary.message;
  std::printf("%s\n", summary.BriefReport().c_str());
  const double segment_seconds = SecondsSince(t);

  // "Interior": farther than 3 neighbourhood radii from the face's boundary. The radius is
  // measured on this scan, not assumed from the scan plan: the median, over the true surface
  // points, of the distance to their options.neighbours-th nearest scan point (outliers
  // included) - the neighbourhood the local fit actually uses.
  const double radius_mm = testing::MedianNeighbourhoodRadiusMm(in_cad.points, truth, options.neighbours);
  const double interior_mm = 3.0 * radius_mm;
  std::vector<double> boundary_mm;
  const testing::LabellingFigures f =
      testing::MeasureLabelling(model, truth, labelling, interior_mm, &boundary_mm);
  testing::ReportLabelling(name, f);
  std::printf("neighbourhood radius %.3f mm (k = %d): interior beyond %.3f mm\n", radius_mm,
              options.neighbours, interior_mm);
  testing::ReportLabellingErrors(model, truth, labelling, boundary_mm, interior_mm, 20);
  std::printf("times: read %.2f s, simulate %.2f s, segment %.2f s\n", read_seconds,
              simulate_seconds, segment_seconds);

  EXPECT_GE(f.interior_correct, 0.995);
  EXPECT_GE(f.all_correct, 0.97);
  EXPECT_LE(f.mislabelled, 0.003);
  EXPECT_GE(f.outliers_rejected, 0.99);
}

// NIST PMI test case CTC-02 (STEP, 664 faces: planes, cylinders, cones, spheres, B-splines;
// 680 x 860 x 400 mm): one gantry view from above, 126 faces seen, 204 k points (rays 1.6-1.8 mm
// apart along the profile, profiles 1.4 mm apart: neighbourhood radius ~4.2 mm). The stand-off of 1500 mm
// keeps the 400 mm of relief within ranges 1300-1760 mm, so that the range noise along the
// surface normal, 0.025 mm * (range / stand-off)^2, stays within 0.019-0.034 mm (the issue's
// sigma; along steep rays it is larger by 1 / cos(incidence)).
TEST(LabellingReal, NistCtc02) {
  SensorOptions sensor;
  sensor.points_per_profile = 456;
  sensor.field_of_view_deg = 30;
  sensor.standoff_mm = 1500;
  sensor.depth_of_field_mm = 900;
  sensor.profile_step_mm = 1.4;
  sensor.max_incidence_deg = 80;
  sensor.outlier_fraction = 0.3;
  // Clamps against the part's x sides (it spans x = +-340 mm about its footprint centre).
  sensor.clamps = {ClampBox{Eigen::Vector2d(352, 0), Eigen::Vector3d(16, 60, 40)},
                   ClampBox{Eigen::Vector2d(-352, 0), Eigen::Vector3d(16, 60, 40)}};
  CheckRealModel("NIST CTC-02", "realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp", sensor);
}

// The OCCT deflector (IGES, 18 trimmed B-spline faces, a 4 mm sheet bent in space, 177 x 97 x
// 120 mm): five rotary-table views (straight down, tilted 35 deg towards each side), 172 k
// points (rays and profiles ~0.6 mm apart: neighbourhood radius ~0.9 mm). Stand-off 600 mm for the same
// reason as above: the normal noise stays within 0.018-0.032 mm over the part's relief.
TEST(LabellingReal, Deflector) {
  SensorOptions sensor;
  sensor.points_per_profile = 500;
  sensor.standoff_mm = 600;
  sensor.depth_of_field_mm = 400;
  sensor.profile_step_mm = 0.6;
  sensor.outlier_fraction = 0.3;
  sensor.views = {RotaryView{0, 0}, RotaryView{0, 35}, RotaryView{90, 35}, RotaryView{180, 35},
                  RotaryView{270, 35}};
  // Clamps beyond the part's x sides (it spans x = +-88 mm about its footprint centre).
  sensor.clamps = {ClampBox{Eigen::Vector2d(96, 0), Eigen::Vector3d(8, 20, 12)},
                   ClampBox{Eigen::Vector2d(-96, 0), Eigen::Vector3d(8, 20, 12)}};
  CheckRealModel("deflector", "realdata/occt-deflector-iges/occ22470_DEFLETTORE.igs", sensor);
}

}  // namespace
}  // namespace cadinspect
