// RunScenePreprocessing on synthetic scenes with known content: a table with a box standing
// on it and a small blob beside it; isolated scans; bad input.
#include "scene/scene_preprocessing.h"

#include <cmath>

#include "acquisition/scan.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kPitch = 2.0;  // mm

// A 100 x 60 x 30 mm box (its top and sides) on a 800 x 600 mm table at z = 0, noise sigma
// along z / the side normals; truth: 0 table, 1 box, 2 blob.
Scan TableScene(double sigma, bool blob, std::vector<int>* truth) {
  Scan scan;
  Rng& rng = testing::TestRng();
  auto add = [&](const Eigen::Vector3d& p, int what) {
    scan.points.push_back(p);
    truth->push_back(what);
  };
  for (double x = -400; x <= 400; x += kPitch) {
    for (double y = -300; y <= 300; y += kPitch) {
      if (std::abs(x) <= 50 && std::abs(y) <= 30) continue;  // under the box
      add({x, y, rng.Normal(0.0, sigma)}, 0);
    }
  }
  for (double x = -50; x <= 50; x += kPitch) {
    for (double y = -30; y <= 30; y += kPitch) add({x, y, 30.0 + rng.Normal(0.0, sigma)}, 1);
    for (double z = kPitch; z < 30; z += kPitch) add({x, -30.0 + rng.Normal(0.0, sigma), z}, 1);
  }
  for (double y = -30; y <= 30; y += kPitch) {
    for (double z = kPitch; z < 30; z += kPitch) add({50.0 + rng.Normal(0.0, sigma), y, z}, 1);
  }
  if (blob) {
    for (int k = 0; k < 30; ++k) add({200.0 + rng.Normal(0.0, 2.0), 150.0 + rng.Normal(0.0, 2.0), 40.0 + rng.Normal(0.0, 2.0)}, 2);
  }
  return scan;
}

TEST(ScenePreprocessing, DefaultOptionsAreValid) { EXPECT_TRUE(SceneOptions().Check(nullptr)); }

TEST(ScenePreprocessing, ReasonsHaveNames) {
  for (int k = 0; k < kNumSceneReasons; ++k) {
    SceneReason r;
    ASSERT_TRUE(FromString(ToString(static_cast<SceneReason>(k)), &r));
    EXPECT_EQ(static_cast<int>(r), k);
  }
}

// The table is found with its normal towards the box, its points removed; the box stays
// (but its bottom 3 sigma); the blob, far smaller than the part, goes as a cluster.
TEST(ScenePreprocessing, TableAndSmallClusterAreRemoved) {
  std::vector<int> truth;
  const double sigma = 0.5;
  const Scan scan = TableScene(sigma, true, &truth);
  SceneData data;
  const double cad_extent = std::sqrt(100.0 * 100 + 60 * 60 + 30 * 30);
  const ScenePreprocessingSummary s = RunScenePreprocessing(SceneOptions(), scan, cad_extent, &data);
  ASSERT_EQ(s.termination, ScenePreprocessingSummary::Termination::kSuccess) << s.FullReport();
  EXPECT_TRUE(s.scene);
  ASSERT_EQ(s.planes.size(), 1u) << s.FullReport();
  EXPECT_GT(s.planes[0].normal.z(), 0.999);
  EXPECT_NEAR(s.sigma_mm, sigma, 0.1 * sigma) << s.FullReport();
  ASSERT_EQ(data.reasons.size(), scan.size());
  size_t table_left = 0, box_kept = 0, box = 0, blob_left = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    const bool kept = data.reasons[i] == SceneReason::kKept;
    if (truth[i] == 0) table_left += kept;
    if (truth[i] == 1) {
      ++box;
      // A side point farther than the plane's band (3 sigma) above the table is kept.
      if (scan.points[i].z() > 4.0 * sigma) box_kept += kept;
    }
    if (truth[i] == 2) blob_left += kept;
  }
  // Table points beyond the plane's 3-sigma band on the box's side (0.13 % of them) that
  // touch the box join its cluster; all others go.
  size_t table_points = static_cast<size_t>(std::count(truth.begin(), truth.end(), 0));
  EXPECT_LE(table_left, static_cast<size_t>(0.00135 * table_points));
  EXPECT_EQ(blob_left, 0u);
  size_t box_high = 0;
  for (size_t i = 0; i < scan.size(); ++i) box_high += truth[i] == 1 && scan.points[i].z() > 4.0 * sigma;
  EXPECT_EQ(box_kept, box_high);
  EXPECT_GT(s.search_points, 0u);
  EXPECT_EQ(s.num_kept, static_cast<size_t>(std::count(data.reasons.begin(), data.reasons.end(), SceneReason::kKept)));
}

// A scan not much larger than the CAD is no scene: nothing changes, no reason is recorded.
TEST(ScenePreprocessing, IsolatedScanIsSkipped) {
  std::vector<int> truth;
  const Scan scan = TableScene(0.025, false, &truth);
  SceneData data;
  const ScenePreprocessingSummary s = RunScenePreprocessing(SceneOptions(), scan, 600.0, &data);
  EXPECT_EQ(s.termination, ScenePreprocessingSummary::Termination::kSkipped);
  EXPECT_FALSE(s.scene);
  EXPECT_TRUE(data.reasons.empty());
  EXPECT_EQ(s.num_kept, scan.size());
}

TEST(ScenePreprocessing, EmptyCropNamesTheCrop) {
  std::vector<int> truth;
  const Scan scan = TableScene(0.025, false, &truth);
  SceneOptions o;
  o.crop.shape = CropShape::kSphere;
  o.crop.center_mm = Eigen::Vector3d(5000, 0, 0);
  o.crop.radius_mm = 10.0;
  SceneData data;
  const ScenePreprocessingSummary s = RunScenePreprocessing(o, scan, 120.0, &data);
  EXPECT_EQ(s.termination, ScenePreprocessingSummary::Termination::kNothingLeft);
  EXPECT_NE(s.message.find("crop"), std::string::npos) << s.message;
  EXPECT_FALSE(s.ok());
}

TEST(ScenePreprocessing, PlaneOnlyScanNamesTheSupportPlane) {
  Scan scan;
  Rng& rng = testing::TestRng();
  for (double x = -300; x <= 300; x += kPitch) {
    for (double y = -200; y <= 200; y += kPitch) scan.points.emplace_back(x, y, rng.Normal(0.0, 0.1));
  }
  SceneData data;
  const ScenePreprocessingSummary s = RunScenePreprocessing(SceneOptions(), scan, 120.0, &data);
  EXPECT_EQ(s.termination, ScenePreprocessingSummary::Termination::kNothingLeft) << s.FullReport();
  EXPECT_NE(s.message.find("support_plane"), std::string::npos) << s.message;
}

TEST(ScenePreprocessing, CropBoxKeepsItsInside) {
  std::vector<int> truth;
  const Scan scan = TableScene(0.025, false, &truth);
  SceneOptions o;
  o.mode = SceneMode::kOff;
  o.crop.shape = CropShape::kBox;
  o.crop.min_mm = Eigen::Vector3d(-60, -40, -5);
  o.crop.max_mm = Eigen::Vector3d(60, 40, 40);
  SceneData data;
  const ScenePreprocessingSummary s = RunScenePreprocessing(o, scan, 120.0, &data);
  ASSERT_EQ(s.termination, ScenePreprocessingSummary::Termination::kSuccess);
  for (size_t i = 0; i < scan.size(); ++i) {
    EXPECT_EQ(data.reasons[i] == SceneReason::kKept, InsideCrop(o.crop, scan.points[i]));
  }
}

TEST(SceneOptionsYaml, ParsesTheSceneSection) {
  SceneOptions o;
  const Status st = ParseSceneOptions(
      "scene:\n  mode: on\n  sigma_mm: 2.5\n  crop: {shape: cylinder, center_mm: [0, 0, 0], axis: [0, 0, 1], radius_mm: 300}\n"
      "  support_plane: {max_planes: 1}\n  statistical_outliers: {enabled: true, sigmas: 2.5}\n",
      "setup.yaml", &o);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(o.mode, SceneMode::kOn);
  EXPECT_EQ(o.sigma_mm, 2.5);
  EXPECT_EQ(o.crop.shape, CropShape::kCylinder);
  EXPECT_EQ(o.crop.radius_mm, 300.0);
  EXPECT_EQ(o.support_plane.max_planes, 1);
  EXPECT_TRUE(o.statistical_outliers.enabled);
  EXPECT_EQ(o.statistical_outliers.sigmas, 2.5);
}

TEST(SceneOptionsYaml, UnknownKeyNamesFileLineAndKey) {
  SceneOptions o;
  const Status st = ParseSceneOptions("scene:\n  support_plane:\n    distance: 3\n", "setup.yaml", &o);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("setup.yaml"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("line 3"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("distance"), std::string::npos) << st.message();
  const Status bad = ParseSceneOptions("scene:\n  sigma_mm: -1\n", "setup.yaml", &o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("sigma_mm"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace cadinspect
