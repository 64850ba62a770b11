#pragma once
// The map from a face's OpenCASCADE surface parameters to those of its converted NURBS.

#include <Eigen/Core>
#include <vector>

class Geom_Surface;         // OpenCASCADE; the headers stay out of ours
class Geom_BSplineSurface;

namespace cadinspect {

// Maps (u, v) of a face's OpenCASCADE surface to (u, v) of its NURBS. The two differ where a
// circle became a rational quadratic B-spline (cylinder, cone, sphere, torus, revolution): the
// conversion keeps the parameter at the knots (angles) but not between them. The conversions
// are tensor products, so the map is separable, u' = f(u), v' = g(v). Per direction it is
// - identity (planes, linear directions, B-spline and Bezier faces);
// - half-angle: on a span [a0, a1] of half-width h the rational arc with middle weight cos h
//   reaches angle a at t = (1 + tan((a - a_mid) / 2) / tan(h / 2)) / 2, u' = a0 + t (a1 - a0)
//   (exact, closed form);
// - sampled: for anything else, f solved by Newton on the NURBS at kSamplesPerSpan + 1 points
//   per knot span and interpolated by cubics inside each span (about 1e-6 relative).
class UvMap {
 public:
  static constexpr int kSamplesPerSpan = 64;
  struct Table {
    enum class Kind { kIdentity, kHalfAngle, kSampled };
    Kind kind = Kind::kIdentity;
    std::vector<double> knots;  // distinct knots of the direction inside the domain
    std::vector<double> to;     // kSampled: kSamplesPerSpan + 1 values per span
    double Map(double x) const;
  };

  bool identity() const {
    return u_.kind == Table::Kind::kIdentity && v_.kind == Table::Kind::kIdentity;
  }
  Eigen::Vector2d operator()(const Eigen::Vector2d& uv) const {
    return {u_.Map(uv.x()), v_.Map(uv.y())};
  }
  Table& u() { return u_; }
  Table& v() { return v_; }

 private:
  Table u_, v_;
};

// The map of a surface converted to b (not a native B-spline, whose map is the identity):
// half-angle in the directions flagged circular when it reproduces s within tolerance_mm on a
// grid over [u1, u2] x [v1, v2], sampled otherwise (the better of the two is returned).
// *error_mm: the largest distance |s(u, v) - b(map(u, v))| on that grid.
UvMap ChooseUvMap(const Geom_Surface& s, const Geom_BSplineSurface& b, bool circular_u,
                  bool circular_v, double u1, double u2, double v1, double v2, double tolerance_mm,
                  double* error_mm);

}  // namespace cadinspect
