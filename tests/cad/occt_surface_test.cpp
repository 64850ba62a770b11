#include "cad/occt_surface.h"

#include <Geom_BSplineSurface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <gp_Ax3.hxx>

#include <numbers>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

Handle(Geom_Surface) OffsetPatch() {
  TColgp_Array2OfPnt poles(1, 4, 1, 4);
  for (int i = 1; i <= 4; ++i)
    for (int j = 1; j <= 4; ++j) poles(i, j) = gp_Pnt(10.0 * i, 10.0 * j, (i * j) % 3 == 0 ? 4.0 : 0.0);
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = 0.0, knots(2) = 1.0;
  TColStd_Array1OfInteger mults(1, 2);
  mults(1) = mults(2) = 4;
  return new Geom_OffsetSurface(new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3), 1.5);
}

TEST(OcctSurface, DerivativesAreOpenCascadesOwn) {
  const Handle(Geom_Surface) s = OffsetPatch();
  const OcctSurface surface(s);
  EXPECT_EQ(surface.type_name(), "Geom_OffsetSurface");
  EXPECT_EQ(surface.period_u(), 0.0);
  gp_Pnt p;
  gp_Vec su, sv, suu, svv, suv;
  s->D2(0.3, 0.7, p, su, sv, suu, svv, suv);
  const SurfaceDerivatives d = surface.Derivatives(0.3, 0.7, 2);
  EXPECT_EQ(d.p, Eigen::Vector3d(p.X(), p.Y(), p.Z()));
  EXPECT_EQ(d.su, Eigen::Vector3d(su.X(), su.Y(), su.Z()));
  EXPECT_EQ(d.svv, Eigen::Vector3d(svv.X(), svv.Y(), svv.Z()));
  EXPECT_EQ(d.suv, Eigen::Vector3d(suv.X(), suv.Y(), suv.Z()));
  EXPECT_EQ(surface.Evaluate(0.3, 0.7), d.p);
  s->D1(0.3, 0.7, p, su, sv);  // OpenCASCADE's first-order path rounds otherwise than D2's
  const SurfaceDerivatives first = surface.Derivatives(0.3, 0.7, 1);
  EXPECT_EQ(first.sv, Eigen::Vector3d(sv.X(), sv.Y(), sv.Z()));
  EXPECT_EQ(first.suu, Eigen::Vector3d::Zero());
}

TEST(OcctSurface, PeriodsAndBoundsOfASphere) {
  const OcctSurface sphere(new Geom_SphericalSurface(gp_Ax3(), 5.0));
  EXPECT_NEAR(sphere.period_u(), 2 * std::numbers::pi, 1e-15);
  EXPECT_EQ(sphere.period_v(), 0.0);
  EXPECT_NEAR(sphere.bounds().max().y(), std::numbers::pi / 2, 1e-15);
}

// The serialised record gives back a surface that evaluates to the same bits.
TEST(OcctSurface, SerialisedRecordEvaluatesBitForBitAlike) {
  const OcctSurface surface(OffsetPatch());
  const std::string bytes = surface.Serialize();
  std::string error;
  const std::optional<OcctSurface> back = OcctSurface::Deserialize(bytes, &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->Serialize(), bytes);
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 100; ++i) {
    const double u = rng.Uniform(0.0, 1.0), v = rng.Uniform(0.0, 1.0);
    const SurfaceDerivatives a = surface.Derivatives(u, v), b = back->Derivatives(u, v);
    EXPECT_EQ(a.p, b.p);
    EXPECT_EQ(a.su, b.su);
    EXPECT_EQ(a.svv, b.svv);
  }
  EXPECT_FALSE(OcctSurface::Deserialize(bytes.substr(0, bytes.size() / 2), &error).has_value());
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace cadinspect
