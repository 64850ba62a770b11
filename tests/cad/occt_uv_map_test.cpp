#include "cad/occt_uv_map.h"

#include <GeomConvert.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <gp_Ax3.hxx>

#include <numbers>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kPi = std::numbers::pi;

Handle(Geom_BSplineSurface) Convert(const Handle(Geom_Surface)& s, double u1, double u2,
                                    double v1, double v2) {
  return GeomConvert::SurfaceToBSplineSurface(new Geom_RectangularTrimmedSurface(s, u1, u2, v1, v2));
}

// Largest |s(u, v) - b(map(u, v))| at random parameters, mm.
double WorstError(const Geom_Surface& s, const Geom_BSplineSurface& b, const UvMap& map,
                  double u1, double u2, double v1, double v2) {
  Rng& rng = testing::TestRng();
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d uv(rng.Uniform(u1, u2), rng.Uniform(v1, v2));
    const Eigen::Vector2d m = map(uv);
    worst = std::max(worst, s.Value(uv.x(), uv.y()).Distance(b.Value(m.x(), m.y())));
  }
  return worst;
}

TEST(UvMap, HalfAngleIsExactOnConvertedSphere) {
  const double r = 40.0;
  const Handle(Geom_Surface) sphere = new Geom_SphericalSurface(gp_Ax3(), r);
  const double u1 = 0.3, u2 = 5.9, v1 = -1.2, v2 = 1.4;
  const Handle(Geom_BSplineSurface) b = Convert(sphere, u1, u2, v1, v2);
  double error = 0.0;
  const UvMap map = ChooseUvMap(*sphere, *b, true, true, u1, u2, v1, v2, 1e-9, &error);
  EXPECT_FALSE(map.identity());
  // Closed form of OpenCASCADE's rational arcs: rounding only.
  EXPECT_LE(error, 1e-12 * r);
  EXPECT_LE(WorstError(*sphere, *b, map, u1, u2, v1, v2), 1e-12 * r);
  // At the knots both parametrisations agree.
  for (double k : b->UKnots()) EXPECT_NEAR(map(Eigen::Vector2d(k, 0.0)).x(), k, 1e-14);
}

// A claim that no direction is circular does not stand: of the other combinations, the
// half-angle map along u reproduces the converted cylinder (rounding only).
TEST(UvMap, WrongClaimFindsTheCombinationThatReproduces) {
  const double r = 10.0;
  const Handle(Geom_Surface) cylinder = new Geom_CylindricalSurface(gp_Ax3(), r);
  const Handle(Geom_BSplineSurface) b = Convert(cylinder, 0.0, 2 * kPi, 0.0, 5.0);
  double error = 0.0;
  const UvMap map = ChooseUvMap(*cylinder, *b, false, false, 0.0, 2 * kPi, 0.0, 5.0, 1e-9, &error);
  EXPECT_EQ(map.u().kind, UvMap::Table::Kind::kHalfAngle);
  EXPECT_EQ(map.v().kind, UvMap::Table::Kind::kIdentity);
  EXPECT_LE(error, 1e-12 * r);
  EXPECT_LE(WorstError(*cylinder, *b, map, 0.0, 2 * kPi, 0.0, 5.0), 1e-12 * r);
}

}  // namespace
}  // namespace cadinspect
