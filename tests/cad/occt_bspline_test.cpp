#include "cad/occt_bspline.h"

#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <cmath>
#include <numbers>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// Rational bicubic (u) by biquadratic (v) patch over ~[0, 40] x [0, 30] mm with interior knots.
Handle(Geom_BSplineSurface) Patch() {
  TColgp_Array2OfPnt poles(1, 6, 1, 4);
  TColStd_Array2OfReal weights(1, 6, 1, 4);
  for (int i = 1; i <= 6; ++i) {
    for (int j = 1; j <= 4; ++j) {
      poles(i, j) = gp_Pnt(8.0 * (i - 1), 10.0 * (j - 1), 3.0 * std::sin(i + 2.0 * j));
      weights(i, j) = 1.0 + 0.3 * ((i + j) % 3);
    }
  }
  TColStd_Array1OfReal uk(1, 4), vk(1, 3);
  TColStd_Array1OfInteger um(1, 4), vm(1, 3);
  uk(1) = 0.0, uk(2) = 0.3, uk(3) = 0.7, uk(4) = 1.0;
  um(1) = 4, um(2) = 1, um(3) = 1, um(4) = 4;
  vk(1) = 2.0, vk(2) = 2.5, vk(3) = 3.0;
  vm(1) = 3, vm(2) = 1, vm(3) = 3;
  return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, 3, 2);
}

// The continued surface is OpenCASCADE's own evaluation of the original past its knots (the
// end spans' rational polynomials): rounding only, 1e-12 of the patch size.
TEST(OcctBSpline, ContinuationPastTheKnotsIsOpenCascadesExtrapolation) {
  const Handle(Geom_BSplineSurface) original = Patch();
  const Handle(Geom_BSplineSurface) b = Handle(Geom_BSplineSurface)::DownCast(original->Copy());
  ExtendU(b, -0.08, 1.1);
  ExtendV(b, 1.9, 3.05);
  double u1, u2, v1, v2;
  b->Bounds(u1, u2, v1, v2);
  EXPECT_EQ(u1, -0.08);
  EXPECT_EQ(u2, 1.1);
  EXPECT_EQ(v1, 1.9);
  EXPECT_EQ(v2, 3.05);
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 500; ++i) {
    const double u = rng.Uniform(u1, u2), v = rng.Uniform(v1, v2);
    EXPECT_LE(original->Value(u, v).Distance(b->Value(u, v)), 1e-12 * 50.0) << u << " " << v;
  }
}

// A periodic surface used across its seam comes back non-periodic, clamped, over the face's
// own range, evaluating like the original.
TEST(OcctBSpline, PeriodicRangeAcrossTheSeamIsCutOutInTheFacesParameters) {
  TColgp_Array2OfPnt poles(1, 5, 1, 3);
  for (int i = 1; i <= 5; ++i)
    for (int j = 1; j <= 3; ++j)
      poles(i, j) = gp_Pnt(10.0 * std::cos(1.3 * i), 10.0 * std::sin(1.3 * i), 4.0 * j + i);
  TColStd_Array1OfReal uk(1, 6), vk(1, 2);
  TColStd_Array1OfInteger um(1, 6), vm(1, 2);
  for (int i = 1; i <= 6; ++i) uk(i) = (i - 1) / 5.0, um(i) = 1;
  vk(1) = 0.0, vk(2) = 1.0, vm(1) = vm(2) = 3;
  const Geom_BSplineSurface periodic(poles, uk, vk, um, vm, 3, 2, true, false);
  const Handle(Geom_BSplineSurface) b = BSplineCoveringRange(periodic, -0.35, 0.45, 0.0, 1.0);
  EXPECT_FALSE(b->IsUPeriodic());
  double u1, u2, v1, v2;
  b->Bounds(u1, u2, v1, v2);
  EXPECT_NEAR(u1, -0.35, 1e-15);
  EXPECT_NEAR(u2, 0.45, 1e-15);
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 200; ++i) {
    const double u = rng.Uniform(-0.35, 0.45), v = rng.Uniform(0.0, 1.0);
    EXPECT_LE(periodic.Value(u, v).Distance(b->Value(u, v)), 1e-12 * 30.0);
  }
}

}  // namespace
}  // namespace cadinspect
