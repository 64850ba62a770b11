#include "cad/nurbs_surface.h"

#include <array>
#include <cmath>

#include "cad/analytic_faces.h"
#include "tests/cad/nurbs_test_surfaces.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::TestRng;
using testing::ToEigen;
constexpr double kPi = 3.14159265358979323846;

// Compares our point and derivatives with Geom_BSplineSurface::D2 at random parameters and at
// the domain corners. Tolerance: 1e-9 of the largest magnitude of that derivative over the
// samples. Both evaluators are backward stable (error ~1e-15 of the magnitude); 1e-9 is the
// issue's bar and leaves room for the rational quotient's condition (weights 0.5..2).
void ExpectMatchesOcct(const NurbsSurface& s) {
  const Handle(Geom_BSplineSurface) occt = testing::ToOcct(s);
  std::vector<Eigen::Vector2d> params = {{s.u_min(), s.v_min()}, {s.u_max(), s.v_max()},
                                         {s.u_min(), s.v_max()}, {s.u_max(), s.v_min()}};
  for (int k = 0; k < 200; ++k)
    params.emplace_back(TestRng().Uniform(s.u_min(), s.u_max()), TestRng().Uniform(s.v_min(), s.v_max()));
  std::vector<std::array<Eigen::Vector3d, 6>> ours, theirs;
  std::array<double, 6> magnitude{};
  for (const Eigen::Vector2d& uv : params) {
    gp_Pnt p;
    gp_Vec du, dv, duu, dvv, duv;
    occt->D2(uv.x(), uv.y(), p, du, dv, duu, dvv, duv);
    const SurfaceDerivatives d = s.Derivatives(uv.x(), uv.y(), 2);
    ours.push_back({d.p, d.su, d.sv, d.suu, d.suv, d.svv});
    theirs.push_back({ToEigen(p), ToEigen(du), ToEigen(dv), ToEigen(duu), ToEigen(duv), ToEigen(dvv)});
    for (int c = 0; c < 6; ++c) magnitude[c] = std::max(magnitude[c], theirs.back()[c].norm());
  }
  const char* names[6] = {"p", "su", "sv", "suu", "suv", "svv"};
  for (size_t k = 0; k < params.size(); ++k) {
    for (int c = 0; c < 6; ++c) {
      const double err = (ours[k][c] - theirs[k][c]).norm();
      ASSERT_LE(err, 1e-9 * magnitude[c]) << names[c] << " at (" << params[k].transpose() << "), degree "
                                          << s.degree_u() << "x" << s.degree_v();
    }
  }
}

TEST(NurbsSurfaceTest, MatchesOpenCascadeOnRandomNonRationalSurfaces) {
  for (int pu = 1; pu <= 5; ++pu) {
    for (int pv : {1, 2, 3, 5}) {
      const NurbsSurface s = testing::RandomSurface(TestRng(), pu, pv, pu + 5, pv + 4, false, true);
      ASSERT_TRUE(s.Check(nullptr));
      EXPECT_FALSE(s.rational());
      ExpectMatchesOcct(s);
    }
  }
}

TEST(NurbsSurfaceTest, MatchesOpenCascadeOnRandomRationalSurfaces) {
  for (int pu = 1; pu <= 5; ++pu) {
    for (int pv : {2, 3, 4}) {
      const NurbsSurface s = testing::RandomSurface(TestRng(), pu, pv, pu + 4, pv + 6, true, true);
      EXPECT_TRUE(s.rational());
      ExpectMatchesOcct(s);
    }
  }
}

TEST(NurbsSurfaceTest, MatchesOpenCascadeAtHighDegreesAndBezierPatches) {
  // Degree 9 is the largest stack-buffer degree, 11 takes the heap path; a Bezier patch has
  // no interior knots at all.
  ExpectMatchesOcct(testing::RandomSurface(TestRng(), 9, 3, 12, 5, true, true));
  ExpectMatchesOcct(testing::RandomSurface(TestRng(), 11, 2, 14, 4, true, false));
  ExpectMatchesOcct(testing::RandomSurface(TestRng(), 3, 3, 4, 4, true, false));
}

TEST(NurbsSurfaceTest, UnclampedKnotsMatchUniformCubicBlendingFunctions) {
  // An unclamped (uniform) knot vector evaluates on [knots[p], knots[num]]; OpenCASCADE only
  // takes clamped vectors, so the reference is the closed-form uniform cubic B-spline.
  const std::vector<double> ku = {0, 1, 2, 3, 4, 5, 6, 7};  // degree 3, 4 points: domain [3, 4]
  const std::vector<double> kv = {0, 0, 1, 1};             // degree 1
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) pts.emplace_back(i, j, i * i - j);
  const NurbsSurface s(3, 1, ku, kv, 4, 2, pts, {});
  ASSERT_TRUE(s.Check(nullptr));
  EXPECT_DOUBLE_EQ(s.u_min(), 3.0);
  EXPECT_DOUBLE_EQ(s.u_max(), 4.0);
  // Uniform cubic B-spline on span [3, 4] with t = u - 3: blending (1-t)^3/6,
  // (3t^3-6t^2+4)/6, (-3t^3+3t^2+3t+1)/6, t^3/6.
  for (double t : {0.0, 0.3, 0.77, 1.0}) {
    const double b[4] = {std::pow(1 - t, 3) / 6, (3 * t * t * t - 6 * t * t + 4) / 6,
                         (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6, t * t * t / 6};
    const double db[4] = {-0.5 * (1 - t) * (1 - t), (9 * t * t - 12 * t) / 6, (-9 * t * t + 6 * t + 3) / 6, 0.5 * t * t};
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), pu = p;
    for (int i = 0; i < 4; ++i) {
      p += b[i] * (0.6 * pts[i * 2] + 0.4 * pts[i * 2 + 1]);
      pu += db[i] * (0.6 * pts[i * 2] + 0.4 * pts[i * 2 + 1]);
    }
    const SurfaceDerivatives d = s.Derivatives(3.0 + t, 0.4, 1);
    // Polynomials of small integers: exact to a few ulps.
    EXPECT_THAT(d.p, EigenNear(p, 1e-13)) << "t = " << t;
    EXPECT_THAT(d.su, EigenNear(pu, 1e-13)) << "t = " << t;
  }
}

TEST(NurbsSurfaceTest, ParametersOutsideTheDomainAreClamped) {
  const NurbsSurface s = testing::RandomSurface(TestRng(), 3, 2, 6, 5, true, false);
  EXPECT_THAT(s.Evaluate(-1.0, 5.0), EigenNear(s.Evaluate(s.u_min(), s.v_max()), 0.0));
  EXPECT_THAT(s.Evaluate(9.0, -3.0), EigenNear(s.Evaluate(s.u_max(), s.v_min()), 0.0));
}

TEST(NurbsSurfaceTest, CheckNamesTheBrokenField) {
  std::string error;
  const std::vector<Eigen::Vector3d> pts(4, Eigen::Vector3d::Zero());
  EXPECT_FALSE(NurbsSurface(1, 1, {0, 0, 1}, {0, 0, 1, 1}, 2, 2, pts, {}).Check(&error));
  EXPECT_NE(error.find("knots_u"), std::string::npos) << error;
  EXPECT_FALSE(NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 1, 0.5, 1}, 2, 2, pts, {}).Check(&error));
  EXPECT_NE(error.find("knots_v[2]"), std::string::npos) << error;
  EXPECT_FALSE(NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2, pts, {1, 1, 0, 1}).Check(&error));
  EXPECT_NE(error.find("weights[2]"), std::string::npos) << error;
  EXPECT_FALSE(NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2, {pts[0]}, {}).Check(&error));
  EXPECT_NE(error.find("control_points"), std::string::npos) << error;
  EXPECT_FALSE(NurbsSurface(0, 1, {0, 1}, {0, 0, 1, 1}, 1, 2, {pts[0], pts[1]}, {}).Check(&error));
  EXPECT_NE(error.find("degree"), std::string::npos) << error;
  // An invalid surface evaluates to zeros instead of reading out of bounds.
  EXPECT_THAT(NurbsSurface(1, 1, {0, 0, 1}, {0, 0, 1, 1}, 2, 2, pts, {}).Evaluate(0.5, 0.5),
              EigenNear(Eigen::Vector3d::Zero(), 0.0));
}

// Closed forms on exact analytic faces. Curvatures are parameterisation-invariant, so the
// rational parameterisation does not enter; rounding makes them exact to ~1e-14 relative,
// 1e-10 relative is a safe bar that still catches any formula error.
TEST(NurbsSurfaceTest, PlaneHasItsNormalAndNoCurvature) {
  const Face f = MakePlaneFace({1, 2, 3}, Eigen::Vector3d(1, 1, 0).normalized(), Eigen::Vector3d::UnitZ(),
                               {-5, 5}, {0, 10});
  const SurfaceDifferential d = ComputeDifferential(f.surface->Derivatives(1.5, 4.0));
  EXPECT_THAT(d.normal, EigenNear(Eigen::Vector3d(1, -1, 0).normalized(), 1e-15));
  EXPECT_EQ(d.gaussian_curvature, 0.0);
  EXPECT_EQ(d.mean_curvature, 0.0);
}

TEST(NurbsSurfaceTest, CylinderSphereAndTorusMatchClosedForms) {
  const double R = 40.0, r = 7.5;
  AnalyticFrame frame;
  frame.origin = {3, -2, 5};
  frame.axis = Eigen::Vector3d(1, 2, 2).normalized();
  frame.x_dir = frame.axis.unitOrthogonal();
  const Face cyl = MakeCylinderFace(frame, R, {0, 2 * kPi}, {-10, 30});
  const Face sph = MakeSphereFace(frame, R, {0, 2 * kPi}, {-kPi / 2, kPi / 2});
  const Face tor = MakeTorusFace(frame, R, r, {0, 2 * kPi}, {0, 2 * kPi});
  for (int k = 0; k < 300; ++k) {
    for (const Face* f : {&cyl, &sph, &tor}) {
      const NurbsSurface& s = *f->surface;
      const double u = TestRng().Uniform(s.u_min(), s.u_max());
      // Latitudes within 80 degrees: away from the sphere's poles, where su vanishes.
      const double v = f == &sph ? TestRng().Uniform(-1.4, 1.4) : TestRng().Uniform(s.v_min(), s.v_max());
      const SurfaceDerivatives der = s.Derivatives(u, v);
      const SurfaceDifferential d = ComputeDifferential(der);
      ASSERT_TRUE(d.regular);
      const Eigen::Vector3d rel = der.p - frame.origin;
      const double h = rel.dot(frame.axis);
      const Eigen::Vector3d radial = rel - h * frame.axis;
      if (f == &cyl) {
        EXPECT_NEAR(radial.norm(), R, 1e-12 * R);
        EXPECT_THAT(d.normal, EigenNear(radial.normalized(), 1e-10));
        EXPECT_NEAR(d.gaussian_curvature, 0.0, 1e-10 / (R * R));
        EXPECT_NEAR(d.mean_curvature, -0.5 / R, 1e-10 / R);
      } else if (f == &sph) {
        EXPECT_NEAR(rel.norm(), R, 1e-12 * R);
        EXPECT_THAT(d.normal, EigenNear(rel.normalized(), 1e-10));
        EXPECT_NEAR(d.gaussian_curvature, 1.0 / (R * R), 1e-10 / (R * R));
        EXPECT_NEAR(d.mean_curvature, -1.0 / R, 1e-10 / R);
      } else {
        const Eigen::Vector3d tube = rel - R * radial.normalized();  // from the tube's centre circle
        EXPECT_NEAR(tube.norm(), r, 1e-12 * R);
        EXPECT_THAT(d.normal, EigenNear(tube.normalized(), 1e-10));
        const double cos_v = (radial.norm() - R) / r;
        const double rho = R + r * cos_v;
        EXPECT_NEAR(d.gaussian_curvature, cos_v / (r * rho), 1e-10 / (r * r));
        EXPECT_NEAR(d.mean_curvature, -(R + 2 * r * cos_v) / (2 * r * rho), 1e-10 / r);
      }
    }
  }
}

TEST(NurbsSurfaceTest, PoleIsIrregular) {
  const Face sph = MakeSphereFace(AnalyticFrame{}, 10.0, {0, 2 * kPi}, {-kPi / 2, kPi / 2});
  const SurfaceDifferential d = ComputeDifferential(sph.surface->Derivatives(1.0, kPi / 2));
  EXPECT_FALSE(d.regular);
}

}  // namespace
}  // namespace cadinspect
