#pragma once
// Test helpers shared by the NURBS and projection tests: random (rational) B-spline surfaces
// with repeated interior knots, and their OpenCASCADE twins for reference evaluations.
// OpenCASCADE headers are fine here: only test .cpp files include this.

#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <algorithm>
#include <vector>

#include "cad/nurbs_surface.h"
#include "common/rng.h"

namespace cadinspect::testing {

// Clamped knot vector for num control points of degree p on [0, span]: interior knots random,
// every other one repeated (multiplicity up to p, i.e. down to C0 continuity) when asked.
inline std::vector<double> RandomClampedKnots(Rng& rng, int degree, int num, double span, bool repeated) {
  const int interior = num - degree - 1;
  std::vector<double> inner;
  while (static_cast<int>(inner.size()) < interior) {
    const double k = rng.Uniform(0.05, 0.95) * span;
    const int room = interior - static_cast<int>(inner.size());
    const int mult = repeated ? std::min(room, 1 + static_cast<int>(rng.UniformIndex(degree))) : 1;
    for (int m = 0; m < mult; ++m) inner.push_back(k);
  }
  std::sort(inner.begin(), inner.end());
  std::vector<double> knots(degree + 1, 0.0);
  knots.insert(knots.end(), inner.begin(), inner.end());
  knots.insert(knots.end(), degree + 1, span);
  return knots;
}

// Random surface: control points a jittered grid over [0, 100] mm^2 with heights within
// +-amplitude_mm, weights in [0.5, 2] when rational.
inline NurbsSurface RandomSurface(Rng& rng, int degree_u, int degree_v, int num_u, int num_v,
                                  bool rational, bool repeated_knots, double amplitude_mm = 20.0) {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < num_u; ++i) {
    for (int j = 0; j < num_v; ++j) {
      points.emplace_back(100.0 * i / (num_u - 1) + rng.Uniform(-2, 2), 100.0 * j / (num_v - 1) + rng.Uniform(-2, 2),
                          rng.Uniform(-amplitude_mm, amplitude_mm));
      weights.push_back(rational ? rng.Uniform(0.5, 2.0) : 1.0);
    }
  }
  return NurbsSurface(degree_u, degree_v, RandomClampedKnots(rng, degree_u, num_u, 1.0, repeated_knots),
                      RandomClampedKnots(rng, degree_v, num_v, 2.0, repeated_knots), num_u, num_v,
                      std::move(points), std::move(weights));
}

// Distinct knots and multiplicities of a flat knot vector (1-based OCCT arrays).
inline void ToOcctKnots(const std::vector<double>& flat, TColStd_Array1OfReal* knots,
                        TColStd_Array1OfInteger* mults) {
  std::vector<double> distinct;
  std::vector<int> count;
  for (double k : flat) {
    if (distinct.empty() || k != distinct.back()) {
      distinct.push_back(k);
      count.push_back(1);
    } else {
      ++count.back();
    }
  }
  knots->Resize(1, static_cast<int>(distinct.size()), false);
  mults->Resize(1, static_cast<int>(distinct.size()), false);
  for (size_t k = 0; k < distinct.size(); ++k) {
    knots->SetValue(static_cast<int>(k) + 1, distinct[k]);
    mults->SetValue(static_cast<int>(k) + 1, count[k]);
  }
}

// The same surface as an OpenCASCADE B-spline (clamped knot vectors only).
inline Handle(Geom_BSplineSurface) ToOcct(const NurbsSurface& s) {
  TColgp_Array2OfPnt poles(1, s.num_u(), 1, s.num_v());
  TColStd_Array2OfReal weights(1, s.num_u(), 1, s.num_v());
  for (int i = 0; i < s.num_u(); ++i) {
    for (int j = 0; j < s.num_v(); ++j) {
      const Eigen::Vector3d& c = s.control_points()[i * s.num_v() + j];
      poles.SetValue(i + 1, j + 1, gp_Pnt(c.x(), c.y(), c.z()));
      weights.SetValue(i + 1, j + 1, s.weights()[i * s.num_v() + j]);
    }
  }
  TColStd_Array1OfReal uk(1, 1), vk(1, 1);
  TColStd_Array1OfInteger um(1, 1), vm(1, 1);
  ToOcctKnots(s.knots_u(), &uk, &um);
  ToOcctKnots(s.knots_v(), &vk, &vm);
  return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, s.degree_u(), s.degree_v());
}

inline Eigen::Vector3d ToEigen(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
inline Eigen::Vector3d ToEigen(const gp_Vec& v) { return {v.X(), v.Y(), v.Z()}; }

}  // namespace cadinspect::testing
