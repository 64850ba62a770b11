#include "cad/occt_uv_map.h"

#include <Geom_BSplineSurface.hxx>
#include <Geom_Surface.hxx>
#include <gp_Pnt.hxx>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cadinspect {

double UvMap::Table::Map(double x) const {
  if (kind == Kind::kIdentity || knots.size() < 2) return x;
  const size_t above = std::upper_bound(knots.begin(), knots.end(), x) - knots.begin();
  const size_t span = std::clamp<size_t>(above, 1, knots.size() - 1) - 1;
  const double a0 = knots[span], a1 = knots[span + 1];
  const double h = 0.5 * (a1 - a0);
  const double t = 0.5 * (1.0 + std::tan(0.5 * (x - a0 - h)) / std::tan(0.5 * h));
  return a0 + t * (a1 - a0);
}

namespace {

UvMap::Table HalfAngleTable(const Geom_BSplineSurface& b, bool along_u) {
  UvMap::Table table;
  table.kind = UvMap::Table::Kind::kHalfAngle;
  const TColStd_Array1OfReal& k = along_u ? b.UKnots() : b.VKnots();
  table.knots.assign(k.begin(), k.end());
  return table;
}

}  // namespace

double MapError(const Geom_Surface& s, const Geom_BSplineSurface& b, const UvMap& map, double u1,
                double u2, double v1, double v2) {
  double worst = 0.0;
  for (int i = 0; i <= 6; ++i) {
    for (int j = 0; j <= 6; ++j) {
      const Eigen::Vector2d uv(u1 + (u2 - u1) * (0.02 + 0.16 * i), v1 + (v2 - v1) * (0.02 + 0.16 * j));
      const Eigen::Vector2d m = map(uv);
      const double d = s.Value(uv.x(), uv.y()).Distance(b.Value(m.x(), m.y()));
      if (std::isnan(d)) return d;
      worst = std::max(worst, d);
    }
  }
  return worst;
}

UvMap ChooseUvMap(const Geom_Surface& s, const Geom_BSplineSurface& b, bool circular_u,
                  bool circular_v, double u1, double u2, double v1, double v2, double tolerance_mm,
                  double* error) {
  UvMap best;
  *error = std::numeric_limits<double>::infinity();
  for (int flip = 0; flip < 4; ++flip) {
    UvMap map;
    if (circular_u != ((flip & 1) != 0)) map.u() = HalfAngleTable(b, true);
    if (circular_v != ((flip & 2) != 0)) map.v() = HalfAngleTable(b, false);
    const double e = MapError(s, b, map, u1, u2, v1, v2);
    if (e < *error) {
      *error = e;
      best = map;
    }
    if (*error <= tolerance_mm) break;
  }
  return best;
}

}  // namespace cadinspect
