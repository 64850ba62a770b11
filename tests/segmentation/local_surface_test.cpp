#include "segmentation/local_surface.h"

#include <cmath>
#include <vector>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Points on a jittered square grid of side 2 * half_mm around the origin, z = height(x, y).
std::vector<Eigen::Vector3d> Patch(double half_mm, int per_side,
                                   const std::function<double(double, double)>& height,
                                   double sigma_mm = 0.0) {
  std::vector<Eigen::Vector3d> q;
  Rng& rng = testing::TestRng();
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      const double x = -half_mm + 2.0 * half_mm * i / (per_side - 1);
      const double y = -half_mm + 2.0 * half_mm * j / (per_side - 1);
      q.emplace_back(x, y, height(x, y) + (sigma_mm > 0.0 ? rng.Normal(0.0, sigma_mm) : 0.0));
    }
  }
  return q;
}

TEST(LocalFitOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(LocalFitOptions().Check(&error)) << error;
}

TEST(LocalFitOptions, CheckNamesTheField) {
  LocalFitOptions o;
  o.min_neighbours = 3;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("LocalFitOptions::min_neighbours = 3"));
  o = LocalFitOptions();
  o.sensor_sigma_mm = -1.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("sensor_sigma_mm"));
}

TEST(LocalFitStatus, NamesRoundTrip) {
  for (LocalFitStatus s : {LocalFitStatus::kOk, LocalFitStatus::kTooFewNeighbours,
                           LocalFitStatus::kDegenerate, LocalFitStatus::kPlaneOnly,
                           LocalFitStatus::kRough}) {
    LocalFitStatus back;
    ASSERT_TRUE(FromString(ToString(s), &back));
    EXPECT_EQ(back, s);
  }
  LocalFitStatus unused;
  EXPECT_FALSE(FromString("bogus", &unused));
}

TEST(FitLocalSurface, TiltedPlaneIsExact) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  // Plane through the origin: z = -(n.x x + n.y y) / n.z.
  const auto q = Patch(1.0, 5, [&](double x, double y) { return -(n.x() * x + n.y() * y) / n.z(); });
  const LocalSurfaceEstimate e = FitLocalSurface(Eigen::Vector3d::Zero(), q, LocalFitOptions());
  ASSERT_EQ(e.status, LocalFitStatus::kOk);
  // Noise-free: only rounding (1e-12 of the 1 mm patch) separates fit and plane.
  EXPECT_NEAR(std::abs(e.normal.dot(n)), 1.0, 1e-12);
  EXPECT_NEAR(e.gaussian_curvature, 0.0, 1e-9);
  EXPECT_NEAR(e.mean_curvature, 0.0, 1e-9);
  EXPECT_NEAR(e.point_residual_mm, 0.0, 1e-12);
  EXPECT_EQ(e.neighbours_used, 25);
}

TEST(FitLocalSurface, SphereCurvatureFollowsTheCadConvention) {
  // Cap of a sphere of radius R centred at (0, 0, -R): the point (0, 0, 0) on top.
  const double r = 10.0;
  const auto q = Patch(1.0, 7, [&](double x, double y) { return std::sqrt(r * r - x * x - y * y) - r; });
  const LocalSurfaceEstimate e = FitLocalSurface(Eigen::Vector3d::Zero(), q, LocalFitOptions());
  ASSERT_EQ(e.status, LocalFitStatus::kOk);
  // Orient the normal away from the centre (outward): then H = -1/R (cad/nurbs_surface.h).
  const double sign = e.normal.z() > 0.0 ? 1.0 : -1.0;
  EXPECT_NEAR(sign * e.normal.z(), 1.0, 1e-9);
  // The quadric misses the quartic term r^4 / 8R^3 of the sphere: a relative curvature bias
  // of order (patch / R)^2 = 1 %; 2 % bounds it.
  EXPECT_NEAR(sign * e.mean_curvature, -1.0 / r, 0.02 / r);
  EXPECT_NEAR(e.gaussian_curvature, 1.0 / (r * r), 0.04 / (r * r));
}

TEST(FitLocalSurface, CylinderHasZeroGaussianCurvature) {
  const double r = 5.0;
  // Axis along y at z = -r: z = sqrt(r^2 - x^2) - r, outward normal +z at the top.
  const auto q = Patch(1.0, 7, [&](double x, double) { return std::sqrt(r * r - x * x) - r; });
  const LocalSurfaceEstimate e = FitLocalSurface(q[24], q, LocalFitOptions());  // centre cell
  ASSERT_EQ(e.status, LocalFitStatus::kOk);
  const double sign = e.normal.z() > 0.0 ? 1.0 : -1.0;
  // Same quartic-term bias as for the sphere: (1 / 5)^2 = 4 %, bounded by 5 %.
  EXPECT_NEAR(sign * e.mean_curvature, -0.5 / r, 0.05 * 0.5 / r);
  EXPECT_NEAR(e.gaussian_curvature, 0.0, 1e-3);
}

TEST(FitLocalSurface, NoiseSpreadMatchesTheReportedStandardErrors) {
  // 25 points over 2 x 2 mm, sigma 0.025 mm on a plane: the spread of H over many trials
  // must agree with the reported standard error (first-order propagation).
  const double sigma = 0.025;
  std::vector<double> h, reported, angle;
  for (int trial = 0; trial < 400; ++trial) {
    const auto q = Patch(1.0, 5, [](double, double) { return 0.0; }, sigma);
    const LocalSurfaceEstimate e = FitLocalSurface(q[12], q, LocalFitOptions());
    ASSERT_TRUE(e.reliable());
    h.push_back(e.mean_curvature);
    reported.push_back(e.mean_curvature_sigma);
    angle.push_back(std::acos(std::min(1.0, std::abs(e.normal.z()))) * 180.0 / kPi);
  }
  double mean = 0.0, var = 0.0, rep = 0.0, worst_angle = 0.0;
  for (size_t i = 0; i < h.size(); ++i) mean += h[i] / h.size();
  for (size_t i = 0; i < h.size(); ++i) {
    var += (h[i] - mean) * (h[i] - mean) / (h.size() - 1);
    rep += reported[i] / h.size();
    worst_angle = std::max(worst_angle, angle[i]);
  }
  const double spread = std::sqrt(var);
  // 400 trials estimate a standard deviation to 3.5 % (1 sigma); the reported error uses
  // max(sensor, residual) variance, so it may exceed the truth a little: 0.8x .. 1.3x.
  EXPECT_GT(rep, 0.8 * spread);
  EXPECT_LT(rep, 1.3 * spread);
  // The labelling defaults (labelling.h) assume ~0.02/mm at this size and < 2 deg of tilt.
  EXPECT_LT(spread, 0.03);
  EXPECT_LT(worst_angle, 2.0);
}

TEST(FitLocalSurface, CurvatureErrorsOffCentreOnASphereMatchTheSpread) {
  // 49 points over 3 x 3 mm of a sphere R = 6 mm, sigma 0.025 mm, evaluated one row and column
  // in from a corner: the neighbourhood's PCA plane is tilted ~13 deg from the tangent plane
  // at p, so the propagation must carry the slope terms of K and H (W = 1 + h_u^2 + h_v^2).
  const double sigma = 0.025, r = 6.0;
  const auto sphere = [&](double x, double y) { return std::sqrt(r * r - x * x - y * y) - r; };
  std::vector<double> k, h, k_reported, h_reported;
  for (int trial = 0; trial < 400; ++trial) {
    const auto q = Patch(1.5, 7, sphere, sigma);
    const LocalSurfaceEstimate e = FitLocalSurface(q[8], q, LocalFitOptions());
    ASSERT_TRUE(e.reliable());
    k.push_back(e.gaussian_curvature);
    h.push_back(e.mean_curvature * (e.normal.z() > 0.0 ? 1.0 : -1.0));  // w.r.t. +z (outward)
    k_reported.push_back(e.gaussian_curvature_sigma);
    h_reported.push_back(e.mean_curvature_sigma);
  }
  const auto mean = [](const std::vector<double>& x) {
    double m = 0.0;
    for (double v : x) m += v / x.size();
    return m;
  };
  const auto spread = [&](const std::vector<double>& x) {
    const double m = mean(x);
    double var = 0.0;
    for (double v : x) var += (v - m) * (v - m) / (x.size() - 1);
    return std::sqrt(var);
  };
  // K = 1/36, H = -1/6 w.r.t. the outward normal, up to the quadric's truncation of the
  // sphere over the patch (its quartic term, ~0.01 mm at the far corner: a few per cent).
  EXPECT_NEAR(mean(k), 1.0 / (r * r), 0.1 / (r * r));
  EXPECT_NEAR(mean(h), -1.0 / r, 0.05 / r);
  // As in the plane test: 400 trials pin a spread to 3.5 % (1 sigma); the reported error
  // uses max(sensor, residual) variance and may exceed the truth a little.
  EXPECT_GT(mean(k_reported), 0.8 * spread(k));
  EXPECT_LT(mean(k_reported), 1.3 * spread(k));
  EXPECT_GT(mean(h_reported), 0.8 * spread(h));
  EXPECT_LT(mean(h_reported), 1.3 * spread(h));
}

TEST(FitLocalSurface, DuplicatedPointsAreDegenerateWithoutNaN) {
  const std::vector<Eigen::Vector3d> q(20, Eigen::Vector3d(1.0, 2.0, 3.0));
  const LocalSurfaceEstimate e = FitLocalSurface(q[0], q, LocalFitOptions());
  EXPECT_EQ(e.status, LocalFitStatus::kDegenerate);
  EXPECT_FALSE(e.reliable());
  EXPECT_TRUE(e.normal.allFinite());
  EXPECT_EQ(e.normal.norm(), 0.0);
  EXPECT_TRUE(std::isfinite(e.mean_curvature));
  EXPECT_TRUE(std::isfinite(e.gaussian_curvature));
}

TEST(FitLocalSurface, CollinearScanLineIsDegenerateWithoutNaN) {
  std::vector<Eigen::Vector3d> q;
  for (int i = 0; i < 20; ++i) q.emplace_back(0.1 * i, 0.05 * i, 0.0);
  const LocalSurfaceEstimate e = FitLocalSurface(q[10], q, LocalFitOptions());
  EXPECT_EQ(e.status, LocalFitStatus::kDegenerate);
  EXPECT_TRUE(e.normal.allFinite());
  // With noise across the line (a real scan line) it is still a line, not a plane.
  for (Eigen::Vector3d& p : q) p.z() += testing::TestRng().Normal(0.0, 0.025);
  const LocalSurfaceEstimate noisy = FitLocalSurface(q[10], q, LocalFitOptions());
  EXPECT_EQ(noisy.status, LocalFitStatus::kDegenerate);
  EXPECT_TRUE(noisy.normal.allFinite());
}

TEST(FitLocalSurface, TwoScanLinesGiveANormalButNoCurvature) {
  std::vector<Eigen::Vector3d> q;
  for (int i = 0; i < 10; ++i) {
    q.emplace_back(0.2 * i, 0.0, 0.0);
    q.emplace_back(0.2 * i, 1.0, 0.0);
  }
  const LocalSurfaceEstimate e = FitLocalSurface(q[8], q, LocalFitOptions());
  EXPECT_EQ(e.status, LocalFitStatus::kPlaneOnly);
  EXPECT_NEAR(std::abs(e.normal.z()), 1.0, 1e-12);
  EXPECT_FALSE(e.reliable());
}

TEST(FitLocalSurface, ScatteredOutliersAreRough) {
  // 30 points scattered in a 4 mm cube: a quadric "fits" them with mm residuals.
  std::vector<Eigen::Vector3d> q;
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 30; ++i) q.emplace_back(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
  const LocalSurfaceEstimate e = FitLocalSurface(q[0], q, LocalFitOptions());
  // A subset fits closely (kTooFewNeighbours by min_inlier_fraction) or all poorly (kRough).
  EXPECT_TRUE(e.status == LocalFitStatus::kRough || e.status == LocalFitStatus::kTooFewNeighbours)
      << ToString(e.status);
  EXPECT_FALSE(e.reliable());
  EXPECT_TRUE(e.normal.allFinite());
}

TEST(FitLocalSurface, TooFewNeighboursIsUnreliable) {
  const auto q = Patch(1.0, 3, [](double, double) { return 0.0; });  // 9 points
  LocalFitOptions o;
  o.min_neighbours = 12;
  const LocalSurfaceEstimate e = FitLocalSurface(q[4], q, o);
  EXPECT_EQ(e.status, LocalFitStatus::kTooFewNeighbours);
  EXPECT_NEAR(std::abs(e.normal.z()), 1.0, 1e-12);
}

TEST(FitLocalSurface, SpikeStandsOffItsNeighbourhood) {
  auto q = Patch(1.0, 5, [](double, double) { return 0.0; }, 0.025);
  q[12] = Eigen::Vector3d(0.0, 0.0, 0.5);  // the point itself, 0.5 mm above the surface
  const LocalSurfaceEstimate e = FitLocalSurface(q[12], q, LocalFitOptions());
  ASSERT_TRUE(e.reliable());
  // The spike is rejected from its own fit: its residual is its height up to the noise of
  // the fitted constant term (sigma / sqrt(24) ~ 0.005 mm; 0.03 mm = 6x that).
  EXPECT_NEAR(std::abs(e.point_residual_mm), 0.5, 0.03);
  EXPECT_GT(std::abs(e.normal.z()), std::cos(2.0 * kPi / 180.0));
}

// Fraction of trials in which a point on face A (z = 0, x <= 0) at distance_mm from a 90 deg
// convex edge (face B: x = 0, z <= 0), with the 7 x 7 neighbourhood of 0.25 mm spacing
// straddling it, gets a reliable fit whose normal is within max_angle_deg of A's.
double OwnFaceFraction(double distance_mm, double max_angle_deg) {
  const double sigma = 0.025;
  Rng& rng = testing::TestRng();
  int good = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Vector3d p(-distance_mm, 0.0, rng.Normal(0.0, sigma));
    std::vector<Eigen::Vector3d> q = {p};
    for (int i = -3; i <= 3; ++i) {
      for (int j = -3; j <= 3; ++j) {
        const double s = 0.25 * i - distance_mm, y = 0.25 * j;
        if (s <= 0.0) {
          q.emplace_back(s, y, rng.Normal(0.0, sigma));    // on A
        } else {
          q.emplace_back(rng.Normal(0.0, sigma), y, -s);   // on B, folded down
        }
      }
    }
    const LocalSurfaceEstimate e = FitLocalSurface(p, q, LocalFitOptions());
    const double angle = std::acos(std::min(1.0, std::abs(e.normal.z()))) * 180.0 / kPi;
    good += e.reliable() && angle < max_angle_deg;
  }
  return static_cast<double>(good) / trials;
}

TEST(FitLocalSurface, PointNearAConvexEdgeGetsTheNormalOfItsOwnFace) {
  // A plain least-squares quadric over these neighbourhoods is tilted by 20-45 deg (it bends
  // round the edge). The robust fit keeps A's side. How well depends on where B's first row
  // falls: at 0.25 mm it lies on the edge line (on A's plane) or 10 sigma off, and A's normal
  // comes out within the noise; at 0.4 mm and 0.15 mm a row of B lies 4 sigma (0.1 mm) off
  // A's plane, some of its points pass for A and tilt the one-sided quadric's slope at p -
  // by less than the labelling's alpha_tol (25 deg), and at 0.4 and 0.6 mm (where B's first
  // row lies at 0.1 mm too) by less than 10 deg.
  EXPECT_GE(OwnFaceFraction(0.25, 5.0), 0.95);
  EXPECT_GE(OwnFaceFraction(0.4, 10.0), 0.95);
  EXPECT_GE(OwnFaceFraction(0.15, 25.0), 0.95);
  EXPECT_GE(OwnFaceFraction(0.6, 10.0), 0.95);
}

}  // namespace
}  // namespace cadinspect
