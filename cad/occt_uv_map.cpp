#include "cad/occt_uv_map.h"

#include <Geom_BSplineSurface.hxx>
#include <Geom_Surface.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <cmath>

namespace cadinspect {

double UvMap::Table::Map(double x) const {
  if (kind == Kind::kIdentity || knots.size() < 2) return x;
  const size_t above = std::upper_bound(knots.begin(), knots.end(), x) - knots.begin();
  const size_t span = std::clamp<size_t>(above, 1, knots.size() - 1) - 1;
  const double a0 = knots[span], a1 = knots[std::min(span + 1, knots.size() - 1)];
  if (kind == Kind::kHalfAngle) {
    const double h = 0.5 * (a1 - a0);
    const double t = 0.5 * (1.0 + std::tan(0.5 * (x - a0 - h)) / std::tan(0.5 * h));
    return a0 + t * (a1 - a0);
  }
  constexpr int m = kSamplesPerSpan;
  if (x <= knots.front()) return to.front() + (x - knots.front());
  if (x >= knots.back()) return to.back() + (x - knots.back());
  const double t = (x - a0) / (a1 - a0) * m;
  const int j0 = std::clamp(static_cast<int>(t) - 1, 0, m - 3);
  const double s = t - j0;
  const double* y = &to[span * (m + 1) + j0];
  // Cubic Lagrange interpolation on the uniform nodes j0 .. j0 + 3 of the span.
  return -y[0] * (s - 1) * (s - 2) * (s - 3) / 6 + y[1] * s * (s - 2) * (s - 3) / 2 -
         y[2] * s * (s - 1) * (s - 3) / 2 + y[3] * s * (s - 1) * (s - 2) / 6;
}

namespace {

// Parameter t on the NURBS iso-line (along u when along_u, at the other parameter `fixed`)
// nearest to target, by Newton on |b - target|^2 from hint, clamped to [lo, hi].
double InvertOnIso(const Geom_BSplineSurface& b, bool along_u, double fixed, const gp_Pnt& target,
                   double hint, double lo, double hi) {
  double t = std::clamp(hint, lo, hi);
  for (int it = 0; it < 50; ++it) {
    gp_Pnt p;
    gp_Vec du, dv, duu, dvv, duv;
    if (along_u) b.D2(t, fixed, p, du, dv, duu, dvv, duv);
    else b.D2(fixed, t, p, du, dv, duu, dvv, duv);
    const gp_Vec d1 = along_u ? du : dv, d2 = along_u ? duu : dvv;
    const gp_Vec r(target, p);
    const double g = r.Dot(d1);
    double h = d1.SquareMagnitude() + r.Dot(d2);
    if (h <= 0.0) h = d1.SquareMagnitude();
    if (h <= 0.0) break;
    const double next = std::clamp(t - g / h, lo, hi);
    const bool done = std::abs(next - t) <= 1e-15 * (hi - lo);
    t = next;
    if (done) break;
  }
  return t;
}

// Distinct knots of b in one direction (clamped: all inside the domain).
std::vector<double> DistinctKnots(const Geom_BSplineSurface& b, bool along_u) {
  const TColStd_Array1OfReal& k = along_u ? b.UKnots() : b.VKnots();
  return std::vector<double>(k.begin(), k.end());
}

UvMap::Table HalfAngleTable(const Geom_BSplineSurface& b, bool along_u) {
  UvMap::Table table;
  table.kind = UvMap::Table::Kind::kHalfAngle;
  table.knots = DistinctKnots(b, along_u);
  return table;
}

// The sampled form of one direction of the map (see UvMap).
UvMap::Table SampledTable(const Geom_Surface& s, const Geom_BSplineSurface& b, bool along_u) {
  UvMap::Table table;
  table.kind = UvMap::Table::Kind::kSampled;
  table.knots = DistinctKnots(b, along_u);
  const std::vector<double>& knots = table.knots;
  const std::vector<double> others = DistinctKnots(b, !along_u);
  // The iso-line to solve on: the knot of the other direction (where both parameters agree)
  // with the longest iso-curve, so that poles and collapsed edges are avoided.
  double fixed = others.front(), best = -1.0;
  for (double o : others) {
    double length = 0.0;
    gp_Pnt prev;
    for (int i = 0; i <= 8; ++i) {
      const double t = knots.front() + (knots.back() - knots.front()) * i / 8.0;
      const gp_Pnt p = along_u ? s.Value(t, o) : s.Value(o, t);
      if (i > 0) length += prev.Distance(p);
      prev = p;
    }
    if (length > best) best = length, fixed = o;
  }
  constexpr int m = UvMap::kSamplesPerSpan;
  table.to.reserve((knots.size() - 1) * (m + 1));
  for (size_t k = 0; k + 1 < knots.size(); ++k) {
    for (int i = 0; i <= m; ++i) {
      const double x = knots[k] + (knots[k + 1] - knots[k]) * i / m;
      const gp_Pnt target = along_u ? s.Value(x, fixed) : s.Value(fixed, x);
      table.to.push_back(InvertOnIso(b, along_u, fixed, target, x, knots.front(), knots.back()));
    }
  }
  return table;
}

// Largest distance between the OpenCASCADE surface and the NURBS at mapped parameters, over a
// grid inside the face's parameter box, mm.
double MapError(const Geom_Surface& s, const Geom_BSplineSurface& b, const UvMap& map, double u1,
                double u2, double v1, double v2) {
  double worst = 0.0;
  for (int i = 0; i <= 6; ++i) {
    for (int j = 0; j <= 6; ++j) {
      const Eigen::Vector2d uv(u1 + (u2 - u1) * (0.02 + 0.16 * i), v1 + (v2 - v1) * (0.02 + 0.16 * j));
      const Eigen::Vector2d m = map(uv);
      worst = std::max(worst, s.Value(uv.x(), uv.y()).Distance(b.Value(m.x(), m.y())));
    }
  }
  return worst;
}

}  // namespace

UvMap ChooseUvMap(const Geom_Surface& s, const Geom_BSplineSurface& b, bool circular_u,
                  bool circular_v, double u1, double u2, double v1, double v2, double tolerance_mm,
                  double* error) {
  UvMap map;
  if (circular_u) map.u() = HalfAngleTable(b, true);
  if (circular_v) map.v() = HalfAngleTable(b, false);
  *error = MapError(s, b, map, u1, u2, v1, v2);
  if (*error <= tolerance_mm) return map;
  UvMap sampled;
  sampled.u() = SampledTable(s, b, true);
  sampled.v() = SampledTable(s, b, false);
  const double sampled_error = MapError(s, b, sampled, u1, u2, v1, v2);
  if (sampled_error >= *error) return map;
  *error = sampled_error;
  return sampled;
}

}  // namespace cadinspect
