#include "registration/pose_covariance.h"

#include <cmath>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// N points on the plane z = 0 with residual sigma: the shift along z has variance
// sigma^2 / N exactly (closed form of least squares with a constant regressor), and 3 DOF are
// unobservable.
TEST(PoseCovariance, PlaneHasTheClosedFormNormalVarianceAndThreeFreeDof) {
  Rng& rng = testing::TestRng();
  PointToPlaneSystem system;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q(rng.Uniform(-10, 10), rng.Uniform(-10, 10), 0.0);
    system.Add(q + Eigen::Vector3d(0, 0, rng.Normal(0.0, 0.02)), q, Eigen::Vector3d::UnitZ());
  }
  const PoseCovariance c = ComputePoseCovariance(system, 8.16, 1e-3);
  EXPECT_EQ(c.unobservable_dof, 3);
  EXPECT_TRUE(std::isinf(c.translation_sigma_mm));
  EXPECT_TRUE(std::isinf(c.covariance(3, 3)));  // x shift free
  // sigma_r estimated from 10 000 residuals: relative error ~ 1 / sqrt(2 N) = 0.7 %; 3 % margin.
  EXPECT_NEAR(c.residual_sigma_mm, 0.02, 0.02 * 0.03);
  EXPECT_NEAR(c.covariance(5, 5), c.residual_sigma_mm * c.residual_sigma_mm / n, 1e-3 * c.covariance(5, 5));
}

// A box's three face pairs constrain everything: no free DOF, finite sigmas that scale as
// 1 / sqrt(N).
TEST(PoseCovariance, BoxIsFullyObservableAndSigmaScalesWithCount) {
  Rng& rng = testing::TestRng();
  auto system_of = [&](int n) {
    PointToPlaneSystem s;
    for (int i = 0; i < n; ++i) {
      const int axis = i % 3;
      const double side = (i / 3) % 2 ? 1.0 : -1.0;
      Eigen::Vector3d q(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-10, 10));
      q(axis) = 10.0 * side;
      Eigen::Vector3d nrm = Eigen::Vector3d::Zero();
      nrm(axis) = side;
      s.Add(q + nrm * rng.Normal(0.0, 0.01), q, nrm);
    }
    return s;
  };
  const PoseCovariance small = ComputePoseCovariance(system_of(2000), 10.0, 1e-3);
  const PoseCovariance large = ComputePoseCovariance(system_of(8000), 10.0, 1e-3);
  EXPECT_EQ(small.unobservable_dof, 0);
  EXPECT_GT(small.relative_eigenvalues(0), 0.1);
  // 4x the points: half the sigma, within the ~3 % sampling spread of the residual sigma.
  EXPECT_NEAR(large.translation_sigma_mm / small.translation_sigma_mm, 0.5, 0.03);
  EXPECT_NEAR(large.rotation_sigma_deg / small.rotation_sigma_deg, 0.5, 0.03);
}

TEST(PoseCovariance, TooFewPairsAreUnobservable) {
  PointToPlaneSystem system;
  system.Add({0, 0, 1}, {0, 0, 0}, {0, 0, 1});
  const PoseCovariance c = ComputePoseCovariance(system, 1.0, 1e-3);
  EXPECT_EQ(c.unobservable_dof, 6);
  EXPECT_TRUE(std::isinf(c.rotation_sigma_deg));
}

}  // namespace
}  // namespace cadinspect
