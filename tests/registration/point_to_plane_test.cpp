#include "registration/point_to_plane.h"

#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// Points on the faces of a block moved by a small motion D: one linearised step recovers D^-1
// to second order (error ~ angle^2 * size: (1e-3 rad)^2 * 60 mm ~ 6e-5 mm), a second step to
// round-off.
TEST(PointToPlane, TwoStepsUndoASmallMotion) {
  const testing::AnalyticSurface block = testing::MakeBlock();
  Rng& rng = testing::TestRng();
  const std::vector<Eigen::Vector3d> truth_points = block.SamplePoints(3000, 5);
  const RigidTransform motion = testing::RandomPerturbation(0.0573, 0.05, &rng);  // 1e-3 rad
  RigidTransform pose;  // estimate of motion^-1
  for (int step = 0; step < 2; ++step) {
    std::vector<Eigen::Vector3d> moved;
    for (const auto& p : truth_points) moved.push_back(pose * (motion * p));
    std::vector<SurfacePoint> hits;
    block.Closest(moved, 1e9, &hits);
    PointToPlaneSystem system(Eigen::Vector3d(1, 2, 3));
    for (size_t i = 0; i < moved.size(); ++i) system.Add(moved[i], hits[i].point, hits[i].normal);
    RigidTransform delta;
    ASSERT_TRUE(SolvePointToPlane(system, &delta));
    pose = delta * pose;
    const PoseError e = ComparePoses(pose * motion, RigidTransform(), Eigen::Vector3d::Zero());
    if (step == 0) EXPECT_LT(e.translation_mm, 2e-4);
    if (step == 1) EXPECT_LT(e.translation_mm, 1e-9);
  }
}

// A plane alone constrains only the shift along its normal and the two tilts; the free
// directions are left unmoved (pseudo-inverse), not filled with round-off.
TEST(PointToPlane, LeavesUnconstrainedDirectionsAlone) {
  PointToPlaneSystem system;
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d q(rng.Uniform(-10, 10), rng.Uniform(-10, 10), 0.0);
    system.Add(q + Eigen::Vector3d(0, 0, 0.5), q, Eigen::Vector3d::UnitZ());
  }
  RigidTransform delta;
  ASSERT_TRUE(SolvePointToPlane(system, &delta));
  EXPECT_THAT(delta.translation(), EigenNear(Eigen::Vector3d(0, 0, -0.5), 1e-9));
  EXPECT_LT(delta.RotationAngleDeg(), 1e-9);
}

TEST(PointToPlane, MotionAboutACentreKeepsTheCentreForPureRotation) {
  const Eigen::Vector3d c(10, -5, 3);
  Vector6d x;
  x << 0.1, -0.2, 0.3, 0, 0, 0;
  EXPECT_THAT(MotionAbout(c, x) * c, EigenNear(c, 1e-12));
  x << 0, 0, 0, 1, 2, 3;
  EXPECT_THAT(MotionAbout(c, x) * c, EigenNear(Eigen::Vector3d(11, -3, 6), 1e-12));
}

}  // namespace
}  // namespace cadinspect
