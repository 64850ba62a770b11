#pragma once
// The map from a face's OpenCASCADE surface parameters to those of its converted NURBS.

#include <Eigen/Core>
#include <vector>

class Geom_Surface;         // OpenCASCADE; the headers stay out of ours
class Geom_BSplineSurface;

namespace cadinspect {

// Maps (u, v) of a face's OpenCASCADE surface to (u, v) of its NURBS. The two differ where a
// circle or ellipse became a rational quadratic B-spline (cylinder, cone, sphere, torus,
// revolution, extrusion of a conic): the conversion keeps the parameter at the knots (angles)
// but not between them. The conversions are tensor products, so the map is separable,
// u' = f(u), v' = g(v). Per direction it is
// - identity (planes, linear directions, B-spline and Bezier faces, polynomial curves);
// - half-angle: on a span [a0, a1] of half-width h the rational arc with middle weight cos h
//   reaches angle a at t = (1 + tan((a - a_mid) / 2) / tan(h / 2)) / 2, u' = a0 + t (a1 - a0)
//   (exact, closed form).
// A conversion that neither reproduces is not used (the face is evaluated by OpenCASCADE).
class UvMap {
 public:
  struct Table {
    enum class Kind { kIdentity, kHalfAngle };
    Kind kind = Kind::kIdentity;
    std::vector<double> knots;  // kHalfAngle: distinct knots of the direction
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
  const Table& u() const { return u_; }
  const Table& v() const { return v_; }

 private:
  Table u_, v_;
};

// The map of a surface s converted to b: of the four identity / half-angle combinations, the
// one expected for s's kind first (half-angle where circular_u / circular_v), the others only
// when it does not reproduce s within tolerance_mm; the first that does, else the closest.
// *error_mm: the largest distance |s(u, v) - b(map(u, v))| on a 7 x 7 grid over
// [u1, u2] x [v1, v2].
UvMap ChooseUvMap(const Geom_Surface& s, const Geom_BSplineSurface& b, bool circular_u,
                  bool circular_v, double u1, double u2, double v1, double v2, double tolerance_mm,
                  double* error_mm);

// The largest distance between s and b at mapped parameters over that grid, mm.
double MapError(const Geom_Surface& s, const Geom_BSplineSurface& b, const UvMap& map, double u1,
                double u2, double v1, double v2);

}  // namespace cadinspect
