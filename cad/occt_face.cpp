#include "cad/occt_face.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <GCPnts_TangentialDeflection.hxx>
#include <GProp_GProps.hxx>
#include <Geom2d_Curve.hxx>
#include <GeomConvert.hxx>
#include <GeomConvert_ApproxSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cadinspect {
namespace {

// Faces whose surface OpenCASCADE cannot convert exactly (offset, "other") are approximated
// to this 3D tolerance, mm: 10 nm, two orders below the finest tolerance a part is checked to.
constexpr double kApproximationToleranceMm = 1e-5;
// A parameter-map error above this (mm) is reported: the map is then no longer exact to the
// evaluator's precision and projection seeds/trims lose that much.
constexpr double kUvMapWarnMm = 1e-7;
// Samples per degenerate edge (a pole): its 3D length is zero, so only its uv matters.
constexpr int kDegenerateEdgeSamples = 8;
// Angular deflection of the trimming-loop sampling, radians (about 3 degrees).
constexpr double kTrimAngleRad = 0.05;

Eigen::Vector3d ToEigen(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
Eigen::Vector3d ToEigen(const gp_Dir& d) { return {d.X(), d.Y(), d.Z()}; }

SurfaceType TypeOf(GeomAbs_SurfaceType type) {
  switch (type) {
    case GeomAbs_Plane: return SurfaceType::kPlane;
    case GeomAbs_Cylinder: return SurfaceType::kCylinder;
    case GeomAbs_Cone: return SurfaceType::kCone;
    case GeomAbs_Sphere: return SurfaceType::kSphere;
    case GeomAbs_Torus: return SurfaceType::kTorus;
    case GeomAbs_BezierSurface: return SurfaceType::kBezier;
    case GeomAbs_BSplineSurface: return SurfaceType::kBSpline;
    case GeomAbs_SurfaceOfRevolution: return SurfaceType::kRevolution;
    case GeomAbs_SurfaceOfExtrusion: return SurfaceType::kExtrusion;
    case GeomAbs_OffsetSurface: return SurfaceType::kOffset;
    default: return SurfaceType::kOther;
  }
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
      cps[k] = ToEigen(poles(poles.LowerRow() + i, poles.LowerCol() + j));
      if (weights) w[k] = (*weights)(weights->LowerRow() + i, weights->LowerCol() + j);
    }
  }
  return NurbsSurface(b.UDegree(), b.VDegree(), std::move(knots_u), std::move(knots_v), nu, nv,
                      std::move(cps), std::move(w));
}

// Non-periodic with clamped knot vectors (end knots of multiplicity degree + 1), the form
// cad/nurbs_surface.h documents. SetNotPeriodic leaves unclamped ends; Segment on the own
// bounds clamps them without changing the parameters.
void MakeClamped(const Handle(Geom_BSplineSurface)& b) {
  if (b->IsUPeriodic()) b->SetUNotPeriodic();
  if (b->IsVPeriodic()) b->SetVNotPeriodic();
  const TColStd_Array1OfReal& ku = b->UKnotSequence();
  const TColStd_Array1OfReal& kv = b->VKnotSequence();
  const bool clamped = ku(ku.Lower()) == ku(ku.Lower() + b->UDegree()) &&
                       ku(ku.Upper()) == ku(ku.Upper() - b->UDegree()) &&
                       kv(kv.Lower()) == kv(kv.Lower() + b->VDegree()) &&
                       kv(kv.Upper()) == kv(kv.Upper() - b->VDegree());
  if (clamped) return;
  double u1, u2, v1, v2;
  b->Bounds(u1, u2, v1, v2);
  b->Segment(u1, u2, v1, v2);
}

// Trimming or segmenting a periodic surface may move the range by whole periods
// (u1 = -1 comes back as 2 pi - 1); shift the knots back so that the NURBS parameters are the
// face's own (those of its pcurves and tessellation).
void AlignPeriods(const Geom_Surface& surf, double u1, double v1,
                  const Handle(Geom_BSplineSurface)& b) {
  double bu1, bu2, bv1, bv2;
  b->Bounds(bu1, bu2, bv1, bv2);
  for (const bool along_u : {true, false}) {
    const bool periodic = along_u ? surf.IsUPeriodic() : surf.IsVPeriodic();
    if (!periodic) continue;
    const double period = along_u ? surf.UPeriod() : surf.VPeriod();
    const double shift = along_u ? u1 - bu1 : v1 - bv1;
    const double periods = shift / period;
    if (std::abs(shift) < 1e-12 * period || std::abs(periods - std::round(periods)) > 1e-6)
      continue;
    TColStd_Array1OfReal knots = along_u ? b->UKnots() : b->VKnots();
    for (double& k : knots) k += std::round(periods) * period;
    if (along_u) b->SetUKnots(knots);
    else b->SetVKnots(knots);
  }
}

// The face's surface as a non-periodic B-spline; *native when it already was one (the
// parameters are then the same), *approximated when only an approximation exists.
Handle(Geom_BSplineSurface) ConvertSurface(const Handle(Geom_Surface)& surf, GeomAbs_SurfaceType type,
                                           double u1, double u2, double v1, double v2, bool* native,
                                           double* approx_error, std::string* reason) {
  *native = false;
  *approx_error = 0.0;
  Handle(Geom_Surface) basis = surf;
  while (auto trimmed = Handle(Geom_RectangularTrimmedSurface)::DownCast(basis))
    basis = trimmed->BasisSurface();
  if (auto bs = Handle(Geom_BSplineSurface)::DownCast(basis)) {
    auto copy = Handle(Geom_BSplineSurface)::DownCast(bs->Copy());
    double a, b, c, d;
    copy->Bounds(a, b, c, d);
    const double eps = 1e-9 * std::max({1.0, b - a, d - c});
    const bool u_inside = u1 >= a - eps && u2 <= b + eps;
    const bool v_inside = v1 >= c - eps && v2 <= d + eps;
    if (!u_inside || !v_inside) {
      // A periodic surface used beyond its first period: cut the face's own range out.
      copy->Segment(u1, u2, v1, v2);
      MakeClamped(copy);
      AlignPeriods(*basis, u1, v1, copy);
    }
    MakeClamped(copy);
    *native = true;
    return copy;
  }
  // Bounds a rounding error off a period boundary (-1e-16 .. 2 pi) would wrap around.
  const auto snap = [](bool periodic, double period, double* lo, double* hi) {
    if (!periodic) return;
    const double eps = 1e-9 * period;
    const double k = std::round(*lo / period);
    if (std::abs(*lo - k * period) < eps) *lo = k * period;
    if (*hi - *lo > period - eps) *hi = *lo + period;
  };
  snap(surf->IsUPeriodic(), surf->IsUPeriodic() ? surf->UPeriod() : 0.0, &u1, &u2);
  snap(surf->IsVPeriodic(), surf->IsVPeriodic() ? surf->VPeriod() : 0.0, &v1, &v2);
  Handle(Geom_Surface) trimmed = new Geom_RectangularTrimmedSurface(surf, u1, u2, v1, v2);
  Handle(Geom_BSplineSurface) result;
  try {
    result = GeomConvert::SurfaceToBSplineSurface(trimmed);
  } catch (const Standard_Failure&) {
    result.Nullify();
  }
  const bool exact_kind = type != GeomAbs_OffsetSurface && type != GeomAbs_OtherSurface;
  if (result.IsNull() || !exact_kind) {
    // GeomConvert approximates offsets itself (to 1e-4); approximate ourselves to a known bound.
    GeomConvert_ApproxSurface approx(trimmed, kApproximationToleranceMm, GeomAbs_C2, GeomAbs_C2,
                                     9, 9, 200, 1);
    if (!approx.HasResult() || approx.MaxError() > 10.0 * kApproximationToleranceMm) {
      *reason = "surface (" + std::string(surf->DynamicType()->Name()) +
                ") cannot be converted to NURBS";
      return nullptr;
    }
    result = approx.Surface();
    *approx_error = std::max(approx.MaxError(), 1e-300);
  }
  MakeClamped(result);
  AlignPeriods(*surf, u1, v1, result);
  return result;
}

std::optional<Primitive> PrimitiveOf(const BRepAdaptor_Surface& a, double outward_sign) {
  Primitive p;
  switch (a.GetType()) {
    case GeomAbs_Plane: {
      const gp_Ax3 ax = a.Plane().Position();
      p.origin = ToEigen(ax.Location());
      p.axis = outward_sign * ToEigen(ax.XDirection()).cross(ToEigen(ax.YDirection()));
      return p;
    }
    case GeomAbs_Cylinder: {
      const gp_Cylinder c = a.Cylinder();
      p.origin = ToEigen(c.Location());
      p.axis = ToEigen(c.Axis().Direction());
      p.radius_mm = c.Radius();
      return p;
    }
    case GeomAbs_Cone: {
      const gp_Cone c = a.Cone();
      p.origin = ToEigen(c.Apex());
      // From the apex towards the opening.
      p.axis = (c.SemiAngle() >= 0.0 ? 1.0 : -1.0) * ToEigen(c.Axis().Direction());
      p.half_angle_rad = std::abs(c.SemiAngle());
      return p;
    }
    case GeomAbs_Sphere: {
      const gp_Sphere s = a.Sphere();
      p.origin = ToEigen(s.Location());
      p.axis = ToEigen(s.Position().Direction());
      p.radius_mm = s.Radius();
      return p;
    }
    case GeomAbs_Torus: {
      const gp_Torus t = a.Torus();
      p.origin = ToEigen(t.Location());
      p.axis = ToEigen(t.Axis().Direction());
      p.radius_mm = t.MajorRadius();
      p.minor_radius_mm = t.MinorRadius();
      return p;
    }
    default: return std::nullopt;
  }
}

// Appends one wire as an implicitly closed uv polyline (OpenCASCADE parameters).
std::vector<Eigen::Vector2d> SampleWire(const TopoDS_Wire& wire, const TopoDS_Face& face,
                                        double chord_mm) {
  std::vector<Eigen::Vector2d> loop;
  for (BRepTools_WireExplorer ex(wire, face); ex.More(); ex.Next()) {
    const TopoDS_Edge& edge = ex.Current();
    double f = 0.0, l = 0.0;
    const Handle(Geom2d_Curve) pcurve = BRep_Tool::CurveOnSurface(edge, face, f, l);
    if (pcurve.IsNull()) continue;
    std::vector<double> params;
    if (BRep_Tool::Degenerated(edge) || !BRep_Tool::IsGeometric(edge)) {
      for (int i = 0; i <= kDegenerateEdgeSamples; ++i)
        params.push_back(f + (l - f) * i / kDegenerateEdgeSamples);
    } else {
      const BRepAdaptor_Curve curve(edge);
      GCPnts_TangentialDeflection sampler(curve, f, l, kTrimAngleRad, chord_mm, 2);
      for (int i = 1; i <= sampler.NbPoints(); ++i) params.push_back(sampler.Parameter(i));
    }
    if (edge.Orientation() == TopAbs_REVERSED) std::reverse(params.begin(), params.end());
    // The last point of an edge is the first of the next one.
    for (size_t i = 0; i + 1 < params.size(); ++i) {
      const gp_Pnt2d uv = pcurve->Value(params[i]);
      loop.emplace_back(uv.X(), uv.Y());
    }
  }
  return loop;
}

}  // namespace

void ConvertFace(const TopoDS_Face& face, double trim_chord_mm, Face* out, UvMap* uv_map,
                 std::vector<std::string>* warnings) {
  *uv_map = UvMap{};
  out->reversed = face.Orientation() == TopAbs_REVERSED;
  try {
    const BRepAdaptor_Surface adaptor(face, /*restriction=*/false);
    out->type = TypeOf(adaptor.GetType());
    out->primitive = PrimitiveOf(adaptor, out->OutwardSign());

    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    out->area_mm2 = std::abs(props.Mass());

    double u1, u2, v1, v2;
    BRepTools::UVBounds(face, u1, u2, v1, v2);
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
    if (surface.IsNull()) {
      out->unsupported_reason = "face has no surface";
    } else if (!(u2 > u1 && v2 > v1)) {
      out->unsupported_reason = "face has an empty parametric range";
    } else {
      bool native = false;
      double approx_error = 0.0;
      std::string reason;
      const Handle(Geom_BSplineSurface) bspline =
          ConvertSurface(surface, adaptor.GetType(), u1, u2, v1, v2, &native, &approx_error, &reason);
      if (bspline.IsNull()) {
        out->unsupported_reason = reason;
      } else {
        NurbsSurface nurbs = ToNurbs(*bspline);
        std::string error;
        if (!nurbs.Check(&error)) {
          out->unsupported_reason = "converted NURBS is invalid: " + error;
        } else {
          out->surface = std::move(nurbs);
          if (approx_error > 0.0) {
            std::ostringstream w;
            w << surface->DynamicType()->Name()
              << " has no exact NURBS form; approximated within " << approx_error << " mm";
            warnings->push_back(w.str());
          }
          if (!native) {
            double map_error = 0.0;
            const double tolerance = std::max(kUvMapWarnMm, 10.0 * approx_error);
            const GeomAbs_SurfaceType type = adaptor.GetType();
            const bool circular_u = type == GeomAbs_Cylinder || type == GeomAbs_Cone ||
                                    type == GeomAbs_Sphere || type == GeomAbs_Torus ||
                                    type == GeomAbs_SurfaceOfRevolution;
            const bool circular_v = type == GeomAbs_Sphere || type == GeomAbs_Torus;
            *uv_map = ChooseUvMap(*surface, *bspline, circular_u, circular_v, u1, u2, v1, v2,
                                  tolerance, &map_error);
            if (map_error > tolerance) {
              std::ostringstream w;
              w << "parameter map to the NURBS is off by " << map_error << " mm";
              warnings->push_back(w.str());
            }
          }
        }
      }
    }

    const Eigen::Vector2d lo = (*uv_map)(Eigen::Vector2d(u1, v1));
    const Eigen::Vector2d hi = (*uv_map)(Eigen::Vector2d(u2, v2));
    out->uv_domain = Eigen::AlignedBox2d(lo.cwiseMin(hi), lo.cwiseMax(hi));
    out->trim_loops_uv.clear();
    const TopoDS_Wire outer = BRepTools::OuterWire(face);
    std::vector<TopoDS_Wire> wires;
    if (!outer.IsNull()) wires.push_back(outer);
    for (TopExp_Explorer ex(face, TopAbs_WIRE); ex.More(); ex.Next()) {
      if (outer.IsNull() || !ex.Current().IsSame(outer)) wires.push_back(TopoDS::Wire(ex.Current()));
    }
    for (const TopoDS_Wire& wire : wires) {
      std::vector<Eigen::Vector2d> loop = SampleWire(wire, face, trim_chord_mm);
      for (Eigen::Vector2d& uv : loop) uv = (*uv_map)(uv);
      if (loop.size() >= 3) out->trim_loops_uv.push_back(std::move(loop));
    }
    if (out->trim_loops_uv.empty()) warnings->push_back("no trimming loop");
  } catch (const Standard_Failure& e) {
    out->surface.reset();
    out->unsupported_reason =
        std::string("OpenCASCADE failed on the face: ") + e.GetMessageString();
  }
  if (out->unsupported_reason.empty() && out->area_mm2 <= 0.0)
    out->unsupported_reason = "degenerate face: zero area";
}

}  // namespace cadinspect
