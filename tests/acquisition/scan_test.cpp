#include "acquisition/scan.h"

#include <cmath>
#include <limits>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(TransformScan, MapsPointsNormalsAndSensorOrigins) {
  Scan scan;
  scan.points = {Eigen::Vector3d(1, 0, 0)};
  scan.normals = {Eigen::Vector3d(0, 0, 1)};
  scan.sensor_origins = {Eigen::Vector3d(0, 0, 100)};
  const RigidTransform t = RigidTransform::FromTranslationEulerDeg(Eigen::Vector3d(1, 2, 3),
                                                                   Eigen::Vector3d(90, 0, 0));
  const Scan out = TransformScan(scan, t);
  EXPECT_THAT(out.points[0], EigenNear(t * scan.points[0], 1e-12));
  EXPECT_THAT(out.normals[0], EigenNear(t.Rotate(scan.normals[0]), 1e-12));
  EXPECT_THAT(out.sensor_origins[0], EigenNear(t * scan.sensor_origins[0], 1e-12));
}

// An organised scan keeps its grid: NaN cells stay NaN, intensity and extra columns are copied.
TEST(TransformScan, KeepsTheGridAndEveryOtherField) {
  Scan scan;
  scan.rows = 1;
  scan.cols = 2;
  scan.points = {Eigen::Vector3d(kNaN, kNaN, kNaN), Eigen::Vector3d(0, 1, 0)};
  scan.intensity = {0.25f, 0.5f};
  scan.extra["quality"] = {1.0, 2.0};
  // 90 degrees about z: (0, 1, 0) -> (-1, 0, 0), then + (10, 0, 0).
  const RigidTransform t = RigidTransform::FromTranslationEulerDeg(Eigen::Vector3d(10, 0, 0),
                                                                   Eigen::Vector3d(0, 0, 90));
  const Scan out = TransformScan(scan, t);
  EXPECT_EQ(out.rows, 1);
  EXPECT_EQ(out.cols, 2);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_FALSE(out.points[0].allFinite());
  EXPECT_THAT(out.points[1], EigenNear(Eigen::Vector3d(9, 0, 0), 1e-12));
  EXPECT_TRUE(out.normals.empty());
  EXPECT_TRUE(out.sensor_origins.empty());
  EXPECT_EQ(out.intensity, scan.intensity);
  EXPECT_EQ(out.extra, scan.extra);
}

TEST(Scan, BoundingBoxSkipsNonFinitePoints) {
  Scan scan;
  scan.points = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(kNaN, 0, 0), Eigen::Vector3d(-1, 5, 0)};
  const Eigen::AlignedBox3d box = scan.BoundingBox();
  EXPECT_THAT(box.min(), EigenNear(Eigen::Vector3d(-1, 2, 0), 0.0));
  EXPECT_THAT(box.max(), EigenNear(Eigen::Vector3d(1, 5, 3), 0.0));
}

}  // namespace
}  // namespace cadinspect
