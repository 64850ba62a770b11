#include "cad/primitive_fit.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <functional>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using Termination = FitQuality::Termination;

using testing::TestRng;

// Noise-free data lie exactly on the model, so LM converges quadratically to rounding; 1e-6 mm
// is the bound and leaves orders of magnitude of margin over double precision at
// part scales of 10–100 mm.
constexpr double kExactMm = 1e-6;

// Uniform direction on the unit sphere.
Eigen::Vector3d RandomDirection(Rng& rng) {
  const double z = rng.Uniform(-1.0, 1.0), phi = rng.Uniform(0.0, 2.0 * M_PI);
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// Two unit vectors completing axis to a right-handed orthonormal frame.
void Complete(const Eigen::Vector3d& axis, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  *e1 = axis.unitOrthogonal();
  *e2 = axis.cross(*e1);
}

// Covariance sigma^2 (J^T J)^-1 of a least-squares estimate with the residual function f
// (central differences; the residuals are smooth at the truth).
Eigen::MatrixXd Covariance(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                           const Eigen::VectorXd& x, double sigma) {
  const Eigen::VectorXd r0 = f(x);
  Eigen::MatrixXd j(r0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    const double h = 1e-6;
    Eigen::VectorXd a = x, b = x;
    a(k) += h;
    b(k) -= h;
    j.col(k) = (f(a) - f(b)) / (2.0 * h);
  }
  return sigma * sigma * (j.transpose() * j).inverse();
}

TEST(PrimitiveFitOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(PrimitiveFitOptions{}.Check(&error)) << error;
}

TEST(PrimitiveFitOptions, CheckNamesTheField) {
  PrimitiveFitOptions options;
  options.max_iterations = 0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("PrimitiveFitOptions::max_iterations = 0"));
}

TEST(FitTermination, StringsRoundTrip) {
  for (Termination t : {Termination::kNotRun, Termination::kConverged, Termination::kMaxIterations,
                        Termination::kTooFewPoints, Termination::kDegenerate}) {
    Termination back;
    ASSERT_TRUE(FromString(ToString(t), &back));
    EXPECT_EQ(back, t);
  }
  Termination t;
  EXPECT_FALSE(FromString("bogus", &t));
}

TEST(FitPlane, NoiseFreeTiltedPlaneIsExact) {
  const Eigen::Vector3d normal = Eigen::Vector3d(0.707, 0.0, 0.707).normalized();  // thesis Table 2.1
  Eigen::Vector3d e1, e2;
  Complete(normal, &e1, &e2);
  const Eigen::Vector3d origin(1.0, 0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 50; ++i) points.push_back(origin + TestRng().Uniform(-20, 20) * e1 + TestRng().Uniform(-5, 30) * e2);
  const PlaneFit fit = FitPlane(points, nullptr, &normal);
  ASSERT_TRUE(fit.converged()) << fit.message;
  EXPECT_THAT(fit.normal, EigenNear(normal, 1e-9));
  EXPECT_NEAR((fit.point - origin).dot(normal), 0.0, kExactMm);
  EXPECT_LT(fit.rms_mm, kExactMm);
  ASSERT_EQ(fit.residuals_mm.size(), points.size());
}

TEST(FitPlane, HintOrientsTheNormal) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 2}, {1, 0, 2}, {0, 1, 2}, {1, 1, 2}};
  const Eigen::Vector3d down(0, 0, -1);
  const PlaneFit fit = FitPlane(points, nullptr, &down);
  ASSERT_TRUE(fit.converged());
  EXPECT_THAT(fit.normal, EigenNear(down, 1e-12));
  // Sign convention: residual = (p - point) . normal, so a point above the plane is negative.
  const PlaneFit fit2 = FitPlane({{0, 0, 2}, {1, 0, 2}, {0, 1, 2}, {1, 1, 2}, {0.5, 0.5, 3}}, nullptr, &down);
  EXPECT_LT(fit2.residuals_mm.back(), 0.0);
}

TEST(FitPlane, ZeroWeightsIgnoreGrossPoints) {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < 40; ++i) {
    points.emplace_back(TestRng().Uniform(0, 10), TestRng().Uniform(0, 10), 3.0);
    weights.push_back(1.0 + i % 3);  // unequal positive weights do not move an exact fit
  }
  for (int i = 0; i < 20; ++i) {
    points.emplace_back(TestRng().Uniform(0, 10), TestRng().Uniform(0, 10), 50.0);
    weights.push_back(0.0);
  }
  const PlaneFit fit = FitPlane(points, &weights);
  ASSERT_TRUE(fit.converged());
  EXPECT_NEAR(std::abs(fit.normal.z()), 1.0, 1e-12);
  EXPECT_NEAR(fit.point.z(), 3.0, kExactMm);
  EXPECT_NEAR(std::abs(fit.residuals_mm.back()), 47.0, kExactMm);
}

TEST(FitPlane, DegenerateInputsAreReported) {
  EXPECT_EQ(FitPlane({{0, 0, 0}, {1, 1, 1}}).termination, Termination::kTooFewPoints);
  EXPECT_EQ(FitPlane({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).termination, Termination::kDegenerate);
  const std::vector<double> short_weights = {1.0};
  EXPECT_EQ(FitPlane({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, &short_weights).termination, Termination::kDegenerate);
  EXPECT_EQ(FitPlane({{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}}).termination, Termination::kDegenerate);
}

// Thesis §2.3, Table 2.3: centre (0.5, 0.5, 1.0), radius 10, twenty points with Gaussian noise
// of variance 0.1, 0.2 and 0.5 mm^2 (the thesis' estimator still worked at 0.5, not at 0.7).
TEST(FitSphere, ThesisTable23TwentyNoisyPoints) {
  const Eigen::Vector3d centre(0.5, 0.5, 1.0);
  const double radius = 10.0;
  for (double variance : {0.0, 0.1, 0.2, 0.5}) {
    const double sigma = std::sqrt(variance);
    std::vector<Eigen::Vector3d> directions, points;
    for (int i = 0; i < 20; ++i) {
      directions.push_back(RandomDirection(TestRng()));
      points.push_back(centre + (radius + TestRng().Normal(0.0, sigma)) * directions.back());
    }
    const SphereFit fit = FitSphere(points);
    ASSERT_TRUE(fit.converged()) << "variance " << variance << ": " << fit.message;
    if (sigma == 0.0) {
      EXPECT_THAT(fit.centre, EigenNear(centre, kExactMm));
      EXPECT_NEAR(fit.radius_mm, radius, kExactMm);
      continue;
    }
    // Bound: 4 standard deviations of the ML estimate, from the Jacobian at the truth
    // (two-sided 4-sigma exceedance ~6e-5 per parameter at this fixed seed).
    auto residuals = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd r(points.size());
      for (size_t i = 0; i < points.size(); ++i) r(i) = (points[i] - x.head<3>()).norm() - x(3);
      return r;
    };
    Eigen::VectorXd truth(4);
    truth << centre, radius;
    const Eigen::MatrixXd cov = Covariance(residuals, truth, sigma);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit.centre(k), centre(k), 4.0 * std::sqrt(cov(k, k))) << "variance " << variance;
    EXPECT_NEAR(fit.radius_mm, radius, 4.0 * std::sqrt(cov(3, 3))) << "variance " << variance;
    // The RMS residual estimates sigma with n - 4 = 16 degrees of freedom: within +-50 %
    // is a chi-square(16) two-sided 0.1 % interval.
    EXPECT_GT(fit.rms_mm, 0.5 * sigma);
    EXPECT_LT(fit.rms_mm, 1.5 * sigma);
  }
}

TEST(FitSphere, StartReplacesAlgebraicFit) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 30; ++i) {
    Eigen::Vector3d d = RandomDirection(TestRng());
    d.z() = std::abs(d.z());  // a cap: the upper hemisphere only
    points.push_back(Eigen::Vector3d(3, -2, 7) + 25.0 * d);
  }
  SphereFit start;
  start.centre = Eigen::Vector3d(2, -1, 5);
  start.radius_mm = 24.0;
  const SphereFit fit = FitSphere(points, nullptr, {}, &start);
  ASSERT_TRUE(fit.converged());
  EXPECT_THAT(fit.centre, EigenNear(Eigen::Vector3d(3, -2, 7), kExactMm));
  EXPECT_NEAR(fit.radius_mm, 25.0, kExactMm);
}

// Points on a cylinder patch: angular range [0, arc], axial range [0, length].
std::vector<Eigen::Vector3d> CylinderPoints(const Eigen::Vector3d& point, const Eigen::Vector3d& axis, double r,
                                            double arc, double length, int n, double sigma) {
  Eigen::Vector3d e1, e2;
  Complete(axis, &e1, &e2);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double phi = TestRng().Uniform(0.0, arc), h = TestRng().Uniform(0.0, length);
    const double rr = r + (sigma > 0 ? TestRng().Normal(0.0, sigma) : 0.0);
    points.push_back(point + h * axis + rr * (std::cos(phi) * e1 + std::sin(phi) * e2));
  }
  return points;
}

void ExpectSameCylinder(const CylinderFit& fit, const Eigen::Vector3d& point, const Eigen::Vector3d& axis, double r,
                        double tol) {
  EXPECT_NEAR(std::abs(fit.axis.dot(axis)), 1.0, tol * tol);
  const Eigen::Vector3d d = fit.point - point;
  EXPECT_NEAR((d - d.dot(axis) * axis).norm(), 0.0, tol);
  EXPECT_NEAR(fit.radius_mm, r, tol);
}

TEST(FitCylinder, ThesisHalfCylinderNoiseFree) {
  // Thesis §2.2: R = 20, axis through (20, 5) in the XY plane at 0.245 rad; a half cylinder.
  const Eigen::Vector3d axis(std::cos(0.245), std::sin(0.245), 0.0), point(20, 5, 0);
  const auto points = CylinderPoints(point, axis, 20.0, M_PI, 60.0, 30, 0.0);
  const CylinderFit fit = FitCylinder(points);
  ASSERT_TRUE(fit.converged()) << fit.message;
  ExpectSameCylinder(fit, point, axis, 20.0, kExactMm);
  EXPECT_LT(fit.rms_mm, kExactMm);
}

TEST(FitCylinder, NoHintFindsLongShortAndPartialCylinders) {
  struct Case {
    double r, arc, length;
  };
  for (const Case& c : {Case{5, 2 * M_PI, 80}, Case{40, 2 * M_PI, 5}, Case{30, 0.5 * M_PI, 40}, Case{12, M_PI, 12}}) {
    const Eigen::Vector3d axis = RandomDirection(TestRng()), point(TestRng().Uniform(-50, 50), 3.0, -7.0);
    const auto points = CylinderPoints(point, axis, c.r, c.arc, c.length, 200, 0.0);
    const CylinderFit fit = FitCylinder(points);
    ASSERT_TRUE(fit.converged()) << fit.message;
    SCOPED_TRACE("r " + std::to_string(c.r) + " arc " + std::to_string(c.arc));
    ExpectSameCylinder(fit, point, axis, c.r, kExactMm);
  }
}

TEST(FitCylinder, NoisyFitWithinCovarianceBound) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, -0.3, 1.0).normalized(), point(1, 2, 3);
  const double sigma = 0.025, r = 15.0;
  const auto points = CylinderPoints(point, axis, r, 1.5 * M_PI, 30.0, 2000, sigma);
  const CylinderFit fit = FitCylinder(points, nullptr, &axis);
  ASSERT_TRUE(fit.converged());
  EXPECT_GT(fit.axis.dot(axis), 0.0);  // the hint orients the axis
  Eigen::Vector3d e1, e2;
  Complete(axis, &e1, &e2);
  // Parameters: offset of the axis in the plane through `point` normal to the truth axis,
  // tilt components, radius.
  auto params_of = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& a, double rad) {
    const Eigen::Vector3d at = p + ((point - p).dot(axis) / a.dot(axis)) * a;
    Eigen::VectorXd x(5);
    x << (at - point).dot(e1), (at - point).dot(e2), a.dot(e1) / a.dot(axis), a.dot(e2) / a.dot(axis), rad;
    return x;
  };
  auto residuals = [&](const Eigen::VectorXd& x) {
    const Eigen::Vector3d p = point + x(0) * e1 + x(1) * e2;
    const Eigen::Vector3d a = (axis + x(2) * e1 + x(3) * e2).normalized();
    Eigen::VectorXd res(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d d = points[i] - p;
      res(i) = (d - d.dot(a) * a).norm() - x(4);
    }
    return res;
  };
  const Eigen::VectorXd truth = params_of(point, axis, r), got = params_of(fit.point, fit.axis, fit.radius_mm);
  const Eigen::MatrixXd cov = Covariance(residuals, truth, sigma);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(got(k), truth(k), 4.0 * std::sqrt(cov(k, k))) << "parameter " << k;
  EXPECT_NEAR(fit.rms_mm, sigma, 0.1 * sigma);  // chi-square with ~2000 dof: +-10 % is > 6 sigma
}

std::vector<Eigen::Vector3d> ConePoints(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double half_angle,
                                        double h0, double h1, double arc, int n) {
  Eigen::Vector3d e1, e2;
  Complete(axis, &e1, &e2);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double phi = TestRng().Uniform(0.0, arc), h = TestRng().Uniform(h0, h1);
    points.push_back(apex + h * axis + h * std::tan(half_angle) * (std::cos(phi) * e1 + std::sin(phi) * e2));
  }
  return points;
}

TEST(FitCone, NoiseFreeConesAreExact) {
  for (double half_angle_deg : {5.0, 20.0, 45.0, 70.0}) {
    const Eigen::Vector3d axis = RandomDirection(TestRng()), apex(4, -3, 10);
    const double half_angle = half_angle_deg * M_PI / 180.0;
    const auto points = ConePoints(apex, axis, half_angle, 10.0, 30.0, 1.5 * M_PI, 300);
    const ConeFit fit = FitCone(points);
    SCOPED_TRACE("half angle " + std::to_string(half_angle_deg));
    ASSERT_TRUE(fit.converged()) << fit.message;
    EXPECT_THAT(fit.axis, EigenNear(axis, kExactMm));
    EXPECT_NEAR(fit.half_angle_rad, half_angle, kExactMm);
    EXPECT_THAT(fit.Apex(), EigenNear(apex, kExactMm));
    EXPECT_LT(fit.rms_mm, kExactMm);
    const Primitive p = ToPrimitive(fit);
    EXPECT_THAT(p.origin, EigenNear(apex, kExactMm));
    EXPECT_DOUBLE_EQ(p.half_angle_rad, fit.half_angle_rad);
  }
}

TEST(FitCone, ResidualIsSignedOrthogonalDistance) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), apex = Eigen::Vector3d::Zero();
  const double half_angle = 30.0 * M_PI / 180.0;
  auto points = ConePoints(apex, axis, half_angle, 5.0, 20.0, 2.0 * M_PI, 100);
  // A point pushed 0.5 mm outward along the surface normal at (10 tan, 0, 10).
  const Eigen::Vector3d on(10.0 * std::tan(half_angle), 0.0, 10.0);
  const Eigen::Vector3d outward(std::cos(half_angle), 0.0, -std::sin(half_angle));
  points.push_back(on + 0.5 * outward);
  std::vector<double> weights(points.size(), 1.0);
  weights.back() = 0.0;
  const ConeFit fit = FitCone(points, &weights, &axis);
  ASSERT_TRUE(fit.converged());
  EXPECT_NEAR(fit.residuals_mm.back(), 0.5, kExactMm);
}

TEST(AxisFromNormals, CylinderNormalsGiveTheAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  Eigen::Vector3d e1, e2;
  Complete(axis, &e1, &e2);
  std::vector<Eigen::Vector3d> normals;
  for (int i = 0; i < 20; ++i) {
    const double phi = 0.1 * i;
    normals.push_back(std::cos(phi) * e1 + std::sin(phi) * e2);
  }
  EXPECT_NEAR(std::abs(AxisFromNormals(normals).dot(axis)), 1.0, 1e-12);
}

TEST(ToPrimitive, CylinderAndSphereCarryTheirParameters) {
  CylinderFit c;
  c.point = {1, 2, 3};
  c.axis = {0, 1, 0};
  c.radius_mm = 4;
  const Primitive p = ToPrimitive(c);
  EXPECT_THAT(p.origin, EigenNear(c.point, 0.0));
  EXPECT_THAT(p.axis, EigenNear(c.axis, 0.0));
  EXPECT_EQ(p.radius_mm, 4);
  SphereFit s;
  s.centre = {5, 6, 7};
  s.radius_mm = 8;
  EXPECT_EQ(ToPrimitive(s).radius_mm, 8);
}

}  // namespace
}  // namespace cadinspect
