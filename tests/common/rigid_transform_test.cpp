#include "common/rigid_transform.h"

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

RigidTransform RandomTransform(Rng& rng) {
  const Eigen::Vector3d omega(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
  const Eigen::Vector3d t(rng.Uniform(-100, 100), rng.Uniform(-100, 100), rng.Uniform(-100, 100));
  return RigidTransform::FromRotationVector(omega, t);
}

TEST(RigidTransform, InverseComposesToIdentity) {
  const RigidTransform a = RandomTransform(testing::TestRng());
  const RigidTransform id = a * a.Inverse();
  EXPECT_THAT(id.Matrix(), EigenNear(Eigen::Matrix4d::Identity(), 1e-12));
}

TEST(RigidTransform, CompositionAppliesRightFirst) {
  auto& rng = testing::TestRng();
  const RigidTransform c_from_b = RandomTransform(rng);
  const RigidTransform b_from_a = RandomTransform(rng);
  const Eigen::Vector3d p_in_a(1, 2, 3);
  EXPECT_THAT((c_from_b * b_from_a) * p_in_a, EigenNear(c_from_b * (b_from_a * p_in_a), 1e-12));
}

TEST(RigidTransform, QuaternionRoundTrip) {
  const RigidTransform a = RandomTransform(testing::TestRng());
  const RigidTransform b(a.quaternion(), a.translation());
  EXPECT_THAT(b.rotation(), EigenNear(a.rotation(), 1e-14));
}

TEST(RigidTransform, MatrixRoundTrip) {
  const RigidTransform a = RandomTransform(testing::TestRng());
  EXPECT_THAT(RigidTransform::FromMatrix(a.Matrix()).Matrix(), EigenNear(a.Matrix(), 1e-12));
}

TEST(RigidTransform, EulerMatchesAxisRotations) {
  const RigidTransform t = RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {0, 0, 90});
  EXPECT_THAT(t * Eigen::Vector3d(1, 0, 0), EigenNear(Eigen::Vector3d(0, 1, 0), 1e-15));
}

TEST(RigidTransform, SmallRotationAngleIsAccurate) {
  // 1e-7 degrees: acos-based formulas lose this entirely in double precision.
  const double angle_deg = 1e-7;
  const RigidTransform t = RigidTransform::FromRotationVector(
      Eigen::Vector3d(0, 0, angle_deg * M_PI / 180.0), Eigen::Vector3d::Zero());
  EXPECT_NEAR(t.RotationAngleDeg(), angle_deg, 1e-15);
}

TEST(RigidTransform, ComparePosesMeasuresAtPoint) {
  const RigidTransform a = RigidTransform::Identity();
  const RigidTransform b = RigidTransform::FromTranslationEulerDeg({0.5, 0, 0}, {0, 0, 0});
  const PoseError e = ComparePoses(a, b, Eigen::Vector3d(10, 10, 10));
  EXPECT_NEAR(e.translation_mm, 0.5, 1e-15);
  EXPECT_NEAR(e.rotation_deg, 0.0, 1e-15);
}

}  // namespace
}  // namespace cadinspect
