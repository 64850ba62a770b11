#include "inspect/form_fit.h"

#include <cmath>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::TestRng;

// Noise-free data with an exactly known form error: every figure is recovered to rounding;
// 1e-6 mm is the bound.
constexpr double kExactMm = 1e-6;

void Complete(const Eigen::Vector3d& axis, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  *e1 = axis.unitOrthogonal();
  *e2 = axis.cross(*e1);
}

TEST(FormFitOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(FormFitOptions{}.Check(&error)) << error;
  FormFitOptions bad;
  bad.tukey_c = -1.0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("FormFitOptions::tukey_c"));
}

TEST(RobustWeight, HuberAndTukeyShapes) {
  EXPECT_EQ(RobustWeight(RobustLoss::kLeastSquares, 100.0, 1.0, 1.0), 1.0);
  EXPECT_EQ(RobustWeight(RobustLoss::kHuber, 1.0, 1.0, 1.345), 1.0);
  EXPECT_NEAR(RobustWeight(RobustLoss::kHuber, -2.69, 1.0, 1.345), 0.5, 1e-12);
  EXPECT_NEAR(RobustWeight(RobustLoss::kTukey, 0.0, 1.0, 4.685), 1.0, 1e-15);
  EXPECT_NEAR(RobustWeight(RobustLoss::kTukey, 4.685 / std::sqrt(2.0), 1.0, 4.685), 0.25, 1e-12);
  EXPECT_EQ(RobustWeight(RobustLoss::kTukey, 5.0, 1.0, 4.685), 0.0);
  for (RobustLoss l : {RobustLoss::kLeastSquares, RobustLoss::kHuber, RobustLoss::kTukey}) {
    RobustLoss back;
    ASSERT_TRUE(FromString(ToString(l), &back));
    EXPECT_EQ(back, l);
  }
}

TEST(FitForm, PlaneCheckerboardHasKnownFlatness) {
  // A 20 x 20 grid with heights +-e in a checkerboard: zero mean and uncorrelated with x and
  // y, so the least-squares and every symmetric robust plane is the nominal one, and the form
  // error (and the minimum zone: tilting only spreads the two layers) is exactly 2e.
  const double e = 0.013;
  const Eigen::Vector3d normal = Eigen::Vector3d(0.1, -0.2, 1.0).normalized(), origin(5, 6, 7);
  Eigen::Vector3d e1, e2;
  Complete(normal, &e1, &e2);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) points.push_back(origin + i * e1 + j * e2 + ((i + j) % 2 ? e : -e) * normal);
  }
  Primitive nominal;
  nominal.origin = origin;
  nominal.axis = normal;
  const FormFitResult fit = FitForm(SurfaceType::kPlane, points, &nominal, 1.0, {});
  ASSERT_TRUE(fit.fitted) << fit.message;
  EXPECT_EQ(fit.inliers, 400);
  EXPECT_NEAR(fit.form_error_mm, 2 * e, kExactMm);
  EXPECT_NEAR(fit.minimum_zone_mm, 2 * e, kExactMm);
  EXPECT_NEAR(fit.axis_angle_deg, 0.0, 1e-6);
  EXPECT_NEAR(fit.position_mm, 0.0, kExactMm);
  EXPECT_GT(fit.axis.dot(normal), 0.0);  // reported outward, as the CAD's normal
}

TEST(MinimumZoneFlatness, BeatsLeastSquaresOnALoneHighPoint) {
  // A 3 x 3 grid on z = 0 plus one point at height h above (0.9, 0.9): any tilt widens the
  // zone (the grid spreads while the high point gains less), so the minimum zone is exactly
  // h, while the least-squares plane is tilted by the high point and its residuals span more.
  const double h = 0.05;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) points.emplace_back(0.5 * i, 0.5 * j, 0.0);
  }
  points.emplace_back(0.9, 0.9, h);
  const PlaneFit ls = FitPlane(points);
  double lo = 1e9, hi = -1e9;
  for (double r : ls.residuals_mm) {
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  EXPECT_GT(hi - lo, h * 1.01);
  EXPECT_NEAR(MinimumZoneFlatness(points, ls.normal), h, 1e-9);
}

TEST(FitForm, LobedCylinderHasKnownCylindricity) {
  // r(phi) = R + e cos(2 phi) on a full circle sampled at multiples of 2 pi / 64: the ovality
  // averages out, so every symmetric fit keeps the nominal axis and radius, and the residuals
  // are exactly e cos(2 phi): cylindricity 2e.
  const double R = 12.0, e = 0.02;
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0.5).normalized(), origin(-3, 2, 1);
  Eigen::Vector3d e1, e2;
  Complete(axis, &e1, &e2);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 64; ++j) {
      const double phi = 2 * M_PI * j / 64;
      points.push_back(origin + 3.0 * k * axis + (R + e * std::cos(2 * phi)) * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
  }
  Primitive nominal;
  nominal.origin = origin;
  nominal.axis = axis;
  nominal.radius_mm = R;
  const FormFitResult fit = FitForm(SurfaceType::kCylinder, points, &nominal, 1.0, {});
  ASSERT_TRUE(fit.fitted) << fit.message;
  EXPECT_NEAR(fit.form_error_mm, 2 * e, kExactMm);
  EXPECT_NEAR(fit.radius_mm, R, kExactMm);
  EXPECT_NEAR(fit.radius_deviation_mm, 0.0, kExactMm);
  EXPECT_NEAR(fit.position_mm, 0.0, kExactMm);
  EXPECT_NEAR(fit.axis_angle_deg, 0.0, 1e-6);
}

TEST(FitForm, HoleSizeErrorIsMaterialSigned) {
  // A bore of nominal radius 5 measured at 5.03: material missing, size_excess = -0.03.
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 5; ++k) {
    for (int j = 0; j < 40; ++j) {
      const double phi = 2 * M_PI * j / 40;
      points.emplace_back(5.03 * std::cos(phi), 5.03 * std::sin(phi), 2.0 * k);
    }
  }
  Primitive nominal;
  nominal.origin = origin;
  nominal.axis = axis;
  nominal.radius_mm = 5.0;
  const FormFitResult fit = FitForm(SurfaceType::kCylinder, points, &nominal, -1.0, {});
  ASSERT_TRUE(fit.fitted);
  EXPECT_NEAR(fit.radius_deviation_mm, 0.03, kExactMm);
  EXPECT_NEAR(fit.size_excess_mm, -0.03, kExactMm);
  EXPECT_EQ(fit.outward_sign, -1.0);
}

TEST(FitForm, SphereWithKnownSphericity) {
  // Directions d, -d and their x <-> y swaps with radius R + e (dx^2 - dy^2): the set is
  // symmetric under p -> -p and x <-> y (which flips the perturbation), so the fitted centre
  // and radius are nominal and the residuals are exactly e (dx^2 - dy^2).
  const double R = 10.0, e = 0.01;
  const Eigen::Vector3d centre(0.5, 0.5, 1.0);
  std::vector<Eigen::Vector3d> points;
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 50; ++i) {
    const double z = TestRng().Uniform(-0.9, 0.9), a = TestRng().Uniform(0, 2 * M_PI);
    const Eigen::Vector3d d(std::sqrt(1 - z * z) * std::cos(a), std::sqrt(1 - z * z) * std::sin(a), z);
    for (const Eigen::Vector3d& v : {d, Eigen::Vector3d(-d), Eigen::Vector3d(d.y(), d.x(), d.z()),
                                     Eigen::Vector3d(-d.y(), -d.x(), -d.z())}) {
      const double r = e * (v.x() * v.x() - v.y() * v.y());
      lo = std::min(lo, r);
      hi = std::max(hi, r);
      points.push_back(centre + (R + r) * v);
    }
  }
  Primitive nominal;
  nominal.origin = centre;
  nominal.radius_mm = R;
  const FormFitResult fit = FitForm(SurfaceType::kSphere, points, &nominal, 1.0, {});
  ASSERT_TRUE(fit.fitted);
  EXPECT_THAT(fit.point, EigenNear(centre, kExactMm));
  EXPECT_NEAR(fit.radius_mm, R, kExactMm);
  EXPECT_NEAR(fit.form_error_mm, hi - lo, kExactMm);
}

TEST(FitForm, LobedConeHasKnownFormError) {
  // Points moved along the cone's normal by e cos(2 phi) on rings sampled at multiples of
  // 2 pi / 64: orthogonal residuals are exactly e cos(2 phi) and the fit stays nominal.
  const double alpha = 25.0 * M_PI / 180.0, e = 0.015;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 0.1, 1.0).normalized(), apex(1, 2, 3);
  Eigen::Vector3d e1, e2;
  Complete(axis, &e1, &e2);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 8; ++k) {
    const double h = 10.0 + 2.0 * k;
    for (int j = 0; j < 64; ++j) {
      const double phi = 2 * M_PI * j / 64;
      const Eigen::Vector3d radial = std::cos(phi) * e1 + std::sin(phi) * e2;
      const Eigen::Vector3d n = std::cos(alpha) * radial - std::sin(alpha) * axis;
      points.push_back(apex + h * axis + h * std::tan(alpha) * radial + e * std::cos(2 * phi) * n);
    }
  }
  Primitive nominal;
  nominal.origin = apex;
  nominal.axis = axis;
  nominal.half_angle_rad = alpha;
  const FormFitResult fit = FitForm(SurfaceType::kCone, points, &nominal, 1.0, {});
  ASSERT_TRUE(fit.fitted) << fit.message;
  EXPECT_NEAR(fit.form_error_mm, 2 * e, kExactMm);
  EXPECT_NEAR(fit.half_angle_deviation_deg, 0.0, 1e-6);
  EXPECT_NEAR(fit.radius_deviation_mm, 0.0, kExactMm);
  EXPECT_NEAR(fit.position_mm, 0.0, kExactMm);
}

// 30 % gross outliers 1–5 mm on the outside (the worst, one-sided case): the robust fit on
// the contaminated set must stay within 3 sigma / sqrt(n) of the least-squares fit of the
// clean points alone, i.e. the outliers move it by less than three standard errors.
struct Contaminated {
  std::vector<Eigen::Vector3d> clean, all;
};

TEST(FitForm, ThirtyPercentOutliersDoNotMovePlane) {
  const double sigma = 0.025;
  Contaminated data;
  for (int i = 0; i < 1400; ++i) {
    data.clean.emplace_back(TestRng().Uniform(0, 50), TestRng().Uniform(0, 30), TestRng().Normal(0.0, sigma));
  }
  data.all = data.clean;
  for (int i = 0; i < 600; ++i) {
    data.all.emplace_back(TestRng().Uniform(0, 50), TestRng().Uniform(0, 30), TestRng().Uniform(1.0, 5.0));
  }
  Primitive nominal;  // as a registration would leave it: 0.05 mm off and tilted 0.05 deg
  nominal.origin = Eigen::Vector3d(0, 0, 0.05);
  nominal.axis = Eigen::Vector3d(0.001, 0, 1).normalized();
  const FormFitResult fit = FitForm(SurfaceType::kPlane, data.all, &nominal, 1.0, {});
  ASSERT_TRUE(fit.fitted);
  const PlaneFit clean = FitPlane(data.clean);
  const double bound = 3.0 * sigma / std::sqrt(static_cast<double>(data.clean.size()));
  const Eigen::Vector3d at(25, 15, 0);  // the clean points' centre
  const double z_fit = fit.point.z() - (at - fit.point).head<2>().dot(fit.axis.head<2>()) / fit.axis.z();
  const double z_clean = clean.point.z() - (at - clean.point).head<2>().dot(clean.normal.head<2>()) / clean.normal.z();
  EXPECT_NEAR(z_fit, z_clean, bound);
  EXPECT_LE(fit.inliers, 1400 + 5);  // the outliers are not inliers (a few clean ones may drop)
  EXPECT_GE(fit.inliers, 1390);
  // The form error of the robust fit is the clean noise band, not the outliers' 5 mm.
  EXPECT_LT(fit.form_error_mm, 12.0 * sigma);
}

TEST(FitForm, ThirtyPercentOutliersDoNotMoveCylinderOrSphere) {
  const double sigma = 0.025, R = 20.0;
  for (SurfaceType type : {SurfaceType::kCylinder, SurfaceType::kSphere}) {
    Contaminated data;
    Eigen::Vector3d e1, e2;
    const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    Complete(axis, &e1, &e2);
    auto surface_point = [&](double offset) {
      if (type == SurfaceType::kSphere) {
        const double z = TestRng().Uniform(0.0, 0.95), a = TestRng().Uniform(0, 2 * M_PI);
        return Eigen::Vector3d((R + offset) * Eigen::Vector3d(std::sqrt(1 - z * z) * std::cos(a),
                                                              std::sqrt(1 - z * z) * std::sin(a), z));
      }
      const double a = TestRng().Uniform(0, 2 * M_PI);
      return Eigen::Vector3d((R + offset) * (std::cos(a) * e1 + std::sin(a) * e2) + TestRng().Uniform(0, 40) * axis);
    };
    for (int i = 0; i < 1400; ++i) data.clean.push_back(surface_point(TestRng().Normal(0.0, sigma)));
    data.all = data.clean;
    for (int i = 0; i < 600; ++i) data.all.push_back(surface_point(TestRng().Uniform(1.0, 5.0)));
    Primitive nominal;
    nominal.origin = Eigen::Vector3d(0.03, -0.02, 0.0);
    nominal.axis = axis;
    nominal.radius_mm = R + 0.04;
    const FormFitResult fit = FitForm(type, data.all, &nominal, 1.0, {});
    ASSERT_TRUE(fit.fitted) << fit.message;
    const double bound = 3.0 * sigma / std::sqrt(static_cast<double>(data.clean.size()));
    SCOPED_TRACE(ToString(type));
    if (type == SurfaceType::kSphere) {
      const SphereFit clean = FitSphere(data.clean);
      EXPECT_NEAR(fit.radius_mm, clean.radius_mm, bound);
      EXPECT_THAT(fit.point, EigenNear(clean.centre, bound));
    } else {
      const CylinderFit clean = FitCylinder(data.clean, nullptr, &axis);
      EXPECT_NEAR(fit.radius_mm, clean.radius_mm, bound);
      const Eigen::Vector3d d = fit.point - clean.point;
      EXPECT_LT((d - d.dot(clean.axis) * clean.axis).norm(), bound);
    }
    EXPECT_LT(fit.form_error_mm, 12.0 * sigma);
  }
}

TEST(FitForm, UnsupportedTypeAndTooFewPoints) {
  const FormFitResult torus = FitForm(SurfaceType::kTorus, {{0, 0, 0}}, nullptr, 1.0, {});
  EXPECT_FALSE(torus.fitted);
  EXPECT_THAT(torus.message, ::testing::HasSubstr("torus"));
  const FormFitResult few = FitForm(SurfaceType::kSphere, {{0, 0, 0}, {1, 0, 0}}, nullptr, 1.0, {});
  EXPECT_FALSE(few.fitted);
  EXPECT_THAT(few.message, ::testing::HasSubstr("least-squares fit failed"));
}

}  // namespace
}  // namespace cadinspect
