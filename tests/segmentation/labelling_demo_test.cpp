// The issue's accuracy figures against the simulator's truth: the demo part (fixtures/demo,
// five rotary-table views, sigma 0.025 mm, 30 % outliers) and a real multi-face IGES model
// from ../shared/realdata simulated here.
#include <cmath>

#include "acquisition/scan_io.h"
#include "acquisition/simulator.h"
#include "acquisition/truth_io.h"
#include "cad/cad_reader.h"
#include "segmentation/labelling.h"
#include "tests/segmentation/test_parts.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

struct Figures {
  double interior_correct = 0.0, all_correct = 0.0, mislabelled = 0.0, outliers_rejected = 0.0;
  int surface = 0, interior = 0, outliers = 0;
};

// interior_mm: "farther than 3 neighbourhood radii from any face boundary", measured from
// the true foot point to the nearest other face.
Figures Measure(const CadProjector& projector, const ScanTruth& truth, const Labelling& labelling,
                double interior_mm) {
  testing::SampledCloud cloud;
  std::vector<Eigen::Vector3d> feet;
  for (const PointTruth& t : truth.points) {
    cloud.true_face.push_back(t.face_id);
    cloud.boundary_distance.push_back(std::numeric_limits<double>::infinity());
    feet.push_back(t.face_id > 0 ? t.foot_in_cad : Eigen::Vector3d::Zero());
  }
  testing::ComputeBoundaryDistances(projector, feet, interior_mm + 1.0, &cloud);
  Figures f;
  int interior_ok = 0, all_ok = 0, wrong = 0, rejected = 0;
  for (size_t i = 0; i < truth.points.size(); ++i) {
    const int face = labelling.labels[i].face_id;
    const int truth_face = truth.points[i].face_id;
    if (truth_face == 0) {
      ++f.outliers;
      rejected += face == 0;
      continue;
    }
    ++f.surface;
    all_ok += face == truth_face;
    wrong += face != 0 && face != truth_face;
    if (cloud.boundary_distance[i] > interior_mm) {
      ++f.interior;
      interior_ok += face == truth_face;
    }
  }
  f.interior_correct = static_cast<double>(interior_ok) / std::max(1, f.interior);
  f.all_correct = static_cast<double>(all_ok) / std::max(1, f.surface);
  f.mislabelled = static_cast<double>(wrong) / std::max(1, f.surface);
  f.outliers_rejected = f.outliers ? static_cast<double>(rejected) / f.outliers : 1.0;
  return f;
}

void Report(const char* name, const Figures& f) {
  std::printf("%s: interior %.4f (%d), all %.4f (%d), mislabelled %.4f, outliers rejected %.4f (%d)\n",
              name, f.interior_correct, f.interior, f.all_correct, f.surface, f.mislabelled,
              f.outliers_rejected, f.outliers);
}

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
  const Figures f = Measure(*projector, truth, labelling, interior_mm);
  Report("demo", f);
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
