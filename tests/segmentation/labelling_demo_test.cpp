// The issue's accuracy figures against the simulator's truth on the demo part (fixtures/demo,
// five rotary-table views, sigma 0.025 mm, 30 % outliers); real models from ../shared/realdata
// in labelling_real_test.cpp.
#include <cmath>

#include "acquisition/scan.h"
#include "acquisition/scan_io.h"
#include "acquisition/simulator.h"
#include "acquisition/truth_io.h"
#include "cad/cad_reader.h"
#include "segmentation/labelling.h"
#include "tests/segmentation/labelling_figures.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(LabellingDemo, NoisyDemoScanMeetsTheIssueAccuracy) {
  CadModel model;
  CadReadSummary read;
  ASSERT_TRUE(ReadCadModel(testing::FixturePath("demo/demo_part.igs"), CadReadOptions(), &model, &read).ok())
      << read.message;
  Scan scan;
  ScanReadInfo info;
  ASSERT_TRUE(ReadScan(testing::FixturePath("demo/scan_noisy.ply"), ScanReadOptions(), &scan, &info).ok());
  ScanTruth truth;
  ASSERT_TRUE(ReadScanTruth(testing::FixturePath("demo/truth_noisy.json"), &truth).ok());
  ASSERT_EQ(truth.points.size(), scan.points.size());
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  ASSERT_TRUE(projector) << status.ToString();

  const SegmentationOptions options;
  Labelling labelling;
  const SegmentationSummary summary =
      RunSegmentation(options, *projector, TransformScan(scan, truth.cad_from_scan), &labelling);
  ASSERT_TRUE(summary.ok()) << summary.message;
  std::printf("%s", summary.FullReport().c_str());
  // Neighbourhood radius of k = 30 at the scan's sampling: profiles 1.5 mm apart, 0.3 mm
  // along a profile, five overlapping views: ~1.5 mm; it scales as sqrt(k). 3 radii.
  const double interior_mm = 3.0 * 1.5 * std::sqrt(options.neighbours / 30.0);
  const testing::LabellingFigures f = testing::MeasureLabelling(model, truth, labelling, interior_mm);
  testing::ReportLabelling("demo", f);
  EXPECT_GE(f.interior_correct, 0.995);
  EXPECT_GE(f.all_correct, 0.97);
  EXPECT_LE(f.mislabelled, 0.003);
  EXPECT_GE(f.outliers_rejected, 0.99);

  // Points labelled by distance alone (their fit straddled an edge or a narrow wall): within
  // the 4-sigma band of their face, on a reliable fit, and as rarely wrong as the rest (the
  // issue's 0.3 % mislabel budget applied to them alone).
  int by_distance = 0, by_distance_wrong = 0;
  for (size_t i = 0; i < truth.points.size(); ++i) {
    const PointLabel& l = labelling.labels[i];
    if (!l.by_distance_only) continue;
    ++by_distance;
    EXPECT_EQ(l.reason, LabelReason::kLabelled);
    EXPECT_TRUE(l.fit_reliable());
    EXPECT_LE(std::abs(l.signed_distance_mm),
              options.distance_only_sigmas * options.local_fit.sensor_sigma_mm + 1e-12);
    by_distance_wrong += truth.points[i].face_id != 0 && truth.points[i].face_id != l.face_id;
  }
  EXPECT_EQ(by_distance, summary.labelled_by_distance_only);
  EXPECT_GT(by_distance, 0);
  EXPECT_LE(by_distance_wrong, 0.003 * std::max(1, by_distance));
}

}  // namespace
}  // namespace cadinspect
