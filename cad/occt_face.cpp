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
#include <GeomAdaptor_Surface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>

#include <cmath>

#include "cad/occt_exact_nurbs.h"

namespace cadinspect {
namespace {

// Points per direction of the grid on which a surface left to OpenCASCADE must evaluate.
constexpr int kEvaluationGrid = 5;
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

std::optional<Primitive> PrimitiveOf(const Adaptor3d_Surface& a, double outward_sign) {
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

// Empty when OpenCASCADE evaluates surface (point and first derivatives) on a grid over the
// face's range, else why not.
std::string WhyNotEvaluable(const Geom_Surface& surface, double u1, double u2, double v1, double v2) {
  try {
    for (int i = 0; i < kEvaluationGrid; ++i) {
      for (int j = 0; j < kEvaluationGrid; ++j) {
        gp_Pnt p;
        gp_Vec su, sv;
        surface.D1(u1 + (u2 - u1) * i / (kEvaluationGrid - 1), v1 + (v2 - v1) * j / (kEvaluationGrid - 1), p, su, sv);
        if (!(std::isfinite(p.X()) && std::isfinite(p.Y()) && std::isfinite(p.Z()))) return "not finite";
      }
    }
  } catch (const Standard_Failure& e) {
    return e.GetMessageString();
  }
  return "";
}

}  // namespace

void ConvertFace(const TopoDS_Face& face, double trim_chord_mm, Face* out, UvMap* uv_map,
                 std::vector<std::string>* warnings) {
  *uv_map = UvMap{};
  out->reversed = face.Orientation() == TopAbs_REVERSED;
  try {
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
    const BRepAdaptor_Surface adaptor(face, /*restriction=*/false);
    const Handle(Geom_Surface) canonical = surface.IsNull() ? surface : CanonicalSurface(surface);
    if (!surface.IsNull() && surface->IsKind(STANDARD_TYPE(Geom_OffsetSurface)) &&
        !canonical->IsKind(STANDARD_TYPE(Geom_OffsetSurface))) {
      // An offset plane, cylinder, ... is that surface: type and primitive as such.
      const GeomAdaptor_Surface equivalent(canonical);
      out->type = TypeOf(equivalent.GetType());
      out->primitive = PrimitiveOf(equivalent, out->OutwardSign());
    } else {
      out->type = TypeOf(adaptor.GetType());
      out->primitive = PrimitiveOf(adaptor, out->OutwardSign());
    }

    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    out->area_mm2 = std::abs(props.Mass());

    double u1, u2, v1, v2;
    BRepTools::UVBounds(face, u1, u2, v1, v2);
    if (surface.IsNull()) {
      out->unsupported_reason = "face has no surface";
    } else if (!(u2 > u1 && v2 > v1)) {
      out->unsupported_reason = "face has an empty parametric range";
    } else {
      NurbsSurface nurbs;
      std::string why_not_nurbs;
      if (ToExactNurbs(surface, u1, u2, v1, v2, &nurbs, uv_map, &why_not_nurbs)) {
        out->surface = std::move(nurbs);
      } else if (const std::string why = WhyNotEvaluable(*surface, u1, u2, v1, v2); why.empty()) {
        *uv_map = UvMap{};
        out->occt_surface.emplace(surface);
        warnings->push_back("evaluated by OpenCASCADE (slower): " + why_not_nurbs);
      } else {
        out->unsupported_reason = "OpenCASCADE cannot evaluate its " + std::string(surface->DynamicType()->Name()) +
                                  ": " + why;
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
    out->occt_surface.reset();
    out->unsupported_reason =
        std::string("OpenCASCADE failed on the face: ") + e.GetMessageString();
  }
  if (out->unsupported_reason.empty() && out->area_mm2 <= 0.0)
    out->unsupported_reason = "degenerate face: zero area";
}

}  // namespace cadinspect
