#include "cad/occt_exact_nurbs.h"

#include <GeomAdaptor_Surface.hxx>
#include <GeomConvert.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_Conic.hxx>
#include <Geom_ElementarySurface.hxx>
#include <Geom_Line.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <Geom_SurfaceOfRevolution.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "cad/occt_bspline.h"

namespace cadinspect {
namespace {

std::string NameOf(const Handle(Standard_Transient)& object) { return object->DynamicType()->Name(); }

// The curve a trimmed curve evaluates (its trim is no bound of the face's parameters: a
// trimmed circle is periodic no more, and a face may use it a period away).
Handle(Geom_Curve) Untrimmed(Handle(Geom_Curve) curve) {
  while (auto trimmed = Handle(Geom_TrimmedCurve)::DownCast(curve)) curve = trimmed->BasisCurve();
  return curve;
}

// Why curve has no exact B-spline form ("" when GeomConvert converts it exactly).
std::string NoExactForm(Handle(Geom_Curve) curve) {
  curve = Untrimmed(curve);
  if (curve->IsKind(STANDARD_TYPE(Geom_Line)) || curve->IsKind(STANDARD_TYPE(Geom_Conic)) ||
      curve->IsKind(STANDARD_TYPE(Geom_BSplineCurve)) || curve->IsKind(STANDARD_TYPE(Geom_BezierCurve)))
    return "";
  return "a " + NameOf(curve) + " curve";
}

// Why the canonical surface s has no exact NURBS form ("" when it has one).
std::string NoExactForm(const Handle(Geom_Surface)& s) {
  if (s->IsKind(STANDARD_TYPE(Geom_ElementarySurface)) || s->IsKind(STANDARD_TYPE(Geom_BSplineSurface)) ||
      s->IsKind(STANDARD_TYPE(Geom_BezierSurface)))
    return "";
  if (auto revolution = Handle(Geom_SurfaceOfRevolution)::DownCast(s)) {
    const std::string curve = NoExactForm(revolution->BasisCurve());
    return curve.empty() ? "" : "a revolution of " + curve;
  }
  if (auto extrusion = Handle(Geom_SurfaceOfLinearExtrusion)::DownCast(s)) {
    const std::string curve = NoExactForm(extrusion->BasisCurve());
    return curve.empty() ? "" : "an extrusion of " + curve;
  }
  if (auto offset = Handle(Geom_OffsetSurface)::DownCast(s)) return "an offset of a " + NameOf(offset->BasisSurface());
  return "a " + NameOf(s);
}

NurbsSurface ToNurbs(const Geom_BSplineSurface& b) {
  const int nu = b.NbUPoles(), nv = b.NbVPoles();
  const TColStd_Array1OfReal& ku = b.UKnotSequence();
  const TColStd_Array1OfReal& kv = b.VKnotSequence();
  std::vector<double> knots_u(ku.begin(), ku.end()), knots_v(kv.begin(), kv.end());
  const TColgp_Array2OfPnt& poles = b.Poles();
  const TColStd_Array2OfReal* weights = b.Weights();
  std::vector<Eigen::Vector3d> cps(static_cast<size_t>(nu) * nv);
  std::vector<double> w(cps.size(), 1.0);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const size_t k = static_cast<size_t>(i) * nv + j;
      const gp_Pnt& p = poles(poles.LowerRow() + i, poles.LowerCol() + j);
      cps[k] = Eigen::Vector3d(p.X(), p.Y(), p.Z());
      if (weights) w[k] = (*weights)(weights->LowerRow() + i, weights->LowerCol() + j);
    }
  }
  return NurbsSurface(b.UDegree(), b.VDegree(), std::move(knots_u), std::move(knots_v), nu, nv,
                      std::move(cps), std::move(w));
}

// GeomConvert's exact B-spline of the canonical non-B-spline surface s over the face's range,
// cut to s's bounds along a non-periodic direction the face's pcurves reach past (a rectangular
// trim refuses to go there); *cut: the face's range with those cuts. Throws Standard_Failure.
Handle(Geom_BSplineSurface) ConvertedBSpline(const Handle(Geom_Surface)& s, double u1, double u2,
                                             double v1, double v2, Eigen::AlignedBox2d* cut) {
  // Bounds a rounding error off a period boundary (-1e-16 .. 2 pi) would wrap around.
  const auto snap = [](bool periodic, double period, double* lo, double* hi) {
    if (!periodic) return;
    const double eps = 1e-9 * period;
    const double k = std::round(*lo / period);
    if (std::abs(*lo - k * period) < eps) *lo = k * period;
    if (*hi - *lo > period - eps) *hi = *lo + period;
  };
  snap(s->IsUPeriodic(), s->IsUPeriodic() ? s->UPeriod() : 0.0, &u1, &u2);
  snap(s->IsVPeriodic(), s->IsVPeriodic() ? s->VPeriod() : 0.0, &v1, &v2);
  double a, b, c, d;
  s->Bounds(a, b, c, d);
  const double tolerance = Precision::PConfusion();  // what the trim accepts past the bounds
  if (!s->IsUPeriodic()) {
    if (a - u1 > tolerance) u1 = cut->min().x() = a;
    if (u2 - b > tolerance) u2 = cut->max().x() = b;
  }
  if (!s->IsVPeriodic()) {
    if (c - v1 > tolerance) v1 = cut->min().y() = c;
    if (v2 - d > tolerance) v2 = cut->max().y() = d;
  }
  const Handle(Geom_Surface) trimmed = new Geom_RectangularTrimmedSurface(s, u1, u2, v1, v2);
  Handle(Geom_BSplineSurface) result = GeomConvert::SurfaceToBSplineSurface(trimmed);
  if (result.IsNull()) return result;
  MakeClamped(result);
  AlignPeriods(*s, u1, v1, result);
  return result;
}

// Largest distance between surface at the face's range end and at the converted range's end
// along direction k (0: u), over five parameters of the other direction, mm: how far the part of
// the face past the surface's bounds reaches.
double ReachPastCut(const Geom_Surface& surface, const Eigen::AlignedBox2d& face,
                    const Eigen::AlignedBox2d& cut, int k) {
  double worst = 0.0;
  for (const bool at_max : {false, true}) {
    const double from = at_max ? cut.max()[k] : cut.min()[k], to = at_max ? face.max()[k] : face.min()[k];
    if (from == to) continue;
    for (int i = 0; i <= 4; ++i) {
      const double o = face.min()[1 - k] + (face.max()[1 - k] - face.min()[1 - k]) * i / 4.0;
      const gp_Pnt p = k == 0 ? surface.Value(from, o) : surface.Value(o, from);
      const gp_Pnt q = k == 0 ? surface.Value(to, o) : surface.Value(o, to);
      if (std::isnan(p.Distance(q))) return p.Distance(q);
      worst = std::max(worst, p.Distance(q));
    }
  }
  return worst;
}

// Largest distance between surface and b (identity map along k) at five points of each end of
// the face's range along k, mm.
double EndError(const Geom_Surface& surface, const Geom_BSplineSurface& b, const UvMap& map,
                const Eigen::AlignedBox2d& face, int k) {
  double worst = 0.0;
  for (const double end : {face.min()[k], face.max()[k]}) {
    for (int i = 0; i <= 4; ++i) {
      Eigen::Vector2d uv;
      uv[k] = end;
      uv[1 - k] = face.min()[1 - k] + (face.max()[1 - k] - face.min()[1 - k]) * (0.1 + 0.2 * i);
      const Eigen::Vector2d m = map(uv);
      const double d = surface.Value(uv.x(), uv.y()).Distance(b.Value(m.x(), m.y()));
      if (std::isnan(d)) return d;
      worst = std::max(worst, d);
    }
  }
  return worst;
}

std::string Mm(double value) {
  std::ostringstream text;
  text << value << " mm";
  return text.str();
}

}  // namespace

Handle(Geom_Surface) CanonicalSurface(const Handle(Geom_Surface)& surface) {
  Handle(Geom_Surface) s = surface;
  for (;;) {
    if (auto trimmed = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) {
      s = trimmed->BasisSurface();
    } else if (auto offset = Handle(Geom_OffsetSurface)::DownCast(s); offset && !offset->Surface().IsNull()) {
      s = offset->Surface();
    } else if (auto revolution = Handle(Geom_SurfaceOfRevolution)::DownCast(s);
               revolution && revolution->BasisCurve()->IsKind(STANDARD_TYPE(Geom_TrimmedCurve))) {
      s = new Geom_SurfaceOfRevolution(Untrimmed(revolution->BasisCurve()), revolution->Axis());
    } else if (auto extrusion = Handle(Geom_SurfaceOfLinearExtrusion)::DownCast(s);
               extrusion && extrusion->BasisCurve()->IsKind(STANDARD_TYPE(Geom_TrimmedCurve))) {
      s = new Geom_SurfaceOfLinearExtrusion(Untrimmed(extrusion->BasisCurve()), extrusion->Direction());
    } else {
      return s;
    }
  }
}

bool ToExactNurbs(const Handle(Geom_Surface)& surface, double u1, double u2, double v1, double v2,
                  NurbsSurface* nurbs, UvMap* map, std::string* why) {
  *map = UvMap{};
  try {
    const Handle(Geom_Surface) s = CanonicalSurface(surface);
    if (const std::string no = NoExactForm(s); !no.empty()) {
      *why = no + " has no exact NURBS form";
      return false;
    }
    const Eigen::AlignedBox2d face(Eigen::Vector2d(u1, v1), Eigen::Vector2d(u2, v2));
    Handle(Geom_BSplineSurface) b;
    if (const auto native = Handle(Geom_BSplineSurface)::DownCast(s)) {
      b = BSplineCoveringRange(*native, u1, u2, v1, v2);
    } else {
      Eigen::AlignedBox2d cut = face;
      b = ConvertedBSpline(s, u1, u2, v1, v2, &cut);
      if (b.IsNull()) {
        *why = "GeomConvert gave no NURBS";
        return false;
      }
      const GeomAbs_SurfaceType type = GeomAdaptor_Surface(s).GetType();
      const bool circular_u = type == GeomAbs_Cylinder || type == GeomAbs_Cone || type == GeomAbs_Sphere ||
                              type == GeomAbs_Torus || type == GeomAbs_SurfaceOfRevolution;
      const bool circular_v = type == GeomAbs_Sphere || type == GeomAbs_Torus;
      double error = 0.0;
      *map = ChooseUvMap(*surface, *b, circular_u, circular_v, u1, u2, v1, v2, kExactConversionMm, &error);
      if (!(error <= kExactConversionMm)) {
        *why = "no closed-form parameter map reaches its NURBS (off by " + Mm(error) + ")";
        return false;
      }
      // Where the pcurves reach past the surface's bounds: a polynomial direction (identity
      // map: B-spline, Bezier or line) continues exactly; an angular one is cut there, which
      // is exact only while that part of the face is below the conversion's tolerance.
      for (int k = 0; k < 2; ++k) {
        if (cut.min()[k] == face.min()[k] && cut.max()[k] == face.max()[k]) continue;
        const bool identity = (k == 0 ? map->u() : map->v()).kind == UvMap::Table::Kind::kIdentity;
        if (!identity) {
          if (const double reach = ReachPastCut(*surface, face, cut, k); !(reach <= kExactConversionMm)) {
            *why = "the face reaches " + Mm(reach) + " past its surface's angular bounds";
            return false;
          }
          continue;
        }
        if (k == 0) ExtendU(b, u1, u2);
        else ExtendV(b, v1, v2);
        if (const double e = EndError(*surface, *b, *map, face, k); !(e <= kExactConversionMm)) {
          *why = "its NURBS continued past the surface's bounds is off by " + Mm(e);
          return false;
        }
      }
    }
    NurbsSurface converted = ToNurbs(*b);
    std::string error;
    if (!converted.Check(&error)) {
      *why = "its NURBS is invalid: " + error;
      return false;
    }
    *nurbs = std::move(converted);
    return true;
  } catch (const Standard_Failure& e) {
    *why = std::string("the conversion to NURBS failed: ") + e.GetMessageString();
    return false;
  }
}

}  // namespace cadinspect
