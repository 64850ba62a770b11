// EstimateScanNoise against synthetic surfaces with known noise and spacing.
#include "scene/noise_estimate.h"

#include <cmath>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// A regular grid of pitch_mm on z = f(x, y), noise sigma_mm along z (the surfaces below are
// nearly flat where it matters, so z is the normal to 1e-3).
template <class F>
std::vector<Eigen::Vector3d> Grid(int n, double pitch_mm, double sigma_mm, F f) {
  std::vector<Eigen::Vector3d> pts;
  Rng& rng = testing::TestRng();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = i * pitch_mm, y = j * pitch_mm;
      pts.emplace_back(x, y, f(x, y) + rng.Normal(0.0, sigma_mm));
    }
  }
  return pts;
}

TEST(NoiseEstimate, DefaultOptionsAreValid) { EXPECT_TRUE(NoiseEstimateOptions().Check(nullptr)); }

// 2000 fits of 11 residual degrees of freedom: the median's relative error is about 2 %;
// noise from far below the pitch (a metrology scanner) up to it (a time-of-flight camera).
TEST(NoiseEstimate, PlaneGivesItsNoiseAndPitch) {
  for (const auto& [sigma, pitch] : {std::pair{0.025, 1.0}, {1.0, 2.0}, {3.0, 4.0}, {3.0, 3.0}}) {
    const auto pts = Grid(200, pitch, sigma, [](double, double) { return 0.0; });
    const NoiseEstimate e = EstimateScanNoise(NoiseEstimateOptions(), pts);
    ASSERT_TRUE(e.ok) << e.message;
    EXPECT_NEAR(e.sigma_mm, sigma, 0.06 * sigma) << e.message << " pitch " << pitch;
    // Noise near the pitch widens the neighbourhoods the spacing is read from (3D neighbours
    // of a slab): within 25 % there, 6 % for noise below half the pitch.
    EXPECT_NEAR(e.spacing_mm, pitch, (sigma <= 0.5 * pitch ? 0.06 : 0.25) * pitch) << e.message;
  }
}

// A cylinder of radius 20 mm sampled every 0.5 mm, noise 0.01 mm along its normal: the
// quadric follows the curvature (a plane fit over the ~2 mm neighbourhoods would read its
// sagitta, 0.1 mm, as noise).
TEST(NoiseEstimate, CurvatureIsNotNoise) {
  const double radius = 20.0, pitch = 0.5, sigma = 0.01;
  std::vector<Eigen::Vector3d> pts;
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 125; ++i) {
    const double t = i * pitch / radius;
    for (int j = 0; j < 200; ++j) {
      const Eigen::Vector3d n(std::cos(t), 0.0, std::sin(t));
      pts.push_back((radius + rng.Normal(0.0, sigma)) * n + Eigen::Vector3d(0.0, j * pitch, 0.0));
    }
  }
  const NoiseEstimate e = EstimateScanNoise(NoiseEstimateOptions(), pts);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.sigma_mm, sigma, 0.1 * sigma) << e.message;
  EXPECT_NEAR(e.spacing_mm, pitch, 0.05 * pitch) << e.message;
}

// Fitted on a random fifth of the points, the spacing is corrected back to the full density.
TEST(NoiseEstimate, SubsetKeepsTheSpacing) {
  const auto pts = Grid(300, 1.0, 0.01, [](double, double) { return 0.0; });
  NoiseEstimateOptions o;
  o.max_index_points = 18000;
  const NoiseEstimate e = EstimateScanNoise(o, pts);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.spacing_mm, 1.0, 0.1) << e.message;
  EXPECT_NEAR(e.sigma_mm, 0.01, 0.001) << e.message;
}

TEST(NoiseEstimate, TooFewPointsIsNotOk) {
  const auto pts = Grid(5, 1.0, 0.01, [](double, double) { return 0.0; });
  const NoiseEstimate e = EstimateScanNoise(NoiseEstimateOptions(), pts);
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.message.find("finite points"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace cadinspect
