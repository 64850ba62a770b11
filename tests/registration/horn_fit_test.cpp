#include "registration/horn_fit.h"

#include <Eigen/Geometry>

#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

std::vector<Eigen::Vector3d> RandomCloud(size_t n, Rng* rng) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < n; ++i) out.emplace_back(rng->Uniform(-50, 50), rng->Uniform(-30, 30), rng->Uniform(-10, 10));
  return out;
}

// Noise-free pairs determine the transform exactly; round-off on 100 mm coordinates far from
// the origin leaves ~1e-12 relative error.
TEST(HornFit, RecoversAnExactTransform) {
  Rng& rng = testing::TestRng();
  for (int run = 0; run < 10; ++run) {
    const RigidTransform truth = testing::RandomPose(500.0, &rng);
    const std::vector<Eigen::Vector3d> source = RandomCloud(50, &rng);
    std::vector<Eigen::Vector3d> target;
    for (const auto& p : source) target.push_back(truth * p);
    RigidTransform fit;
    ASSERT_TRUE(FitRigidHorn(source, target, {}, &fit));
    EXPECT_THAT(fit.rotation(), EigenNear(truth.rotation(), 1e-12));
    EXPECT_THAT(fit.translation(), EigenNear(truth.translation(), 1e-9));
  }
}

// With noise the least-squares optimum is unique: Horn's quaternion and the SVD solution
// (Umeyama) must agree to round-off.
TEST(HornFit, AgreesWithSvdOnNoisyPairs) {
  Rng& rng = testing::TestRng();
  const RigidTransform truth = testing::RandomPose(100.0, &rng);
  const std::vector<Eigen::Vector3d> source = RandomCloud(200, &rng);
  Eigen::Matrix3Xd s(3, 200), t(3, 200);
  std::vector<Eigen::Vector3d> target;
  for (size_t i = 0; i < source.size(); ++i) {
    target.push_back(truth * source[i] + Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 0.1);
    s.col(static_cast<Eigen::Index>(i)) = source[i];
    t.col(static_cast<Eigen::Index>(i)) = target[i];
  }
  RigidTransform fit;
  ASSERT_TRUE(FitRigidHorn(source, target, {}, &fit));
  const Eigen::Matrix4d svd = Eigen::umeyama(s, t, false);
  EXPECT_THAT(fit.rotation(), EigenNear(Eigen::Matrix3d(svd.topLeftCorner<3, 3>()), 1e-10));
  EXPECT_THAT(fit.translation(), EigenNear(Eigen::Vector3d(svd.topRightCorner<3, 1>()), 1e-8));
}

// Zero weights remove pairs: grossly wrong pairs with weight 0 do not move the fit.
TEST(HornFit, WeightsSelectPairs) {
  Rng& rng = testing::TestRng();
  const RigidTransform truth = testing::RandomPose(10.0, &rng);
  std::vector<Eigen::Vector3d> source = RandomCloud(30, &rng), target;
  std::vector<double> w;
  for (const auto& p : source) {
    target.push_back(truth * p);
    w.push_back(1.0);
  }
  for (int k = 0; k < 10; ++k) {
    source.emplace_back(rng.Uniform(-50, 50), 0, 0);
    target.emplace_back(1000, -1000, 1000);
    w.push_back(0.0);
  }
  RigidTransform fit;
  ASSERT_TRUE(FitRigidHorn(source, target, w, &fit));
  EXPECT_THAT(fit.rotation(), EigenNear(truth.rotation(), 1e-12));
}

TEST(HornFit, RejectsDegenerateInput) {
  RigidTransform fit = RigidTransform::FromTranslationEulerDeg({1, 2, 3}, {0, 0, 0});
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_FALSE(FitRigidHorn(line, line, {}, &fit));
  EXPECT_FALSE(FitRigidHorn({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}, {}, &fit));
  EXPECT_FALSE(FitRigidHorn(line, {{0, 0, 0}}, {}, &fit));
  EXPECT_THAT(fit.translation(), EigenNear(Eigen::Vector3d(1, 2, 3), 0.0));  // untouched
}

}  // namespace
}  // namespace cadinspect
