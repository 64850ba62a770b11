#include "cad/analytic_faces.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/logging.h"

namespace cadinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A rational quadratic arc of the unit circle from angle a0 to a1 (Piegl & Tiller A7.1):
// segments of at most 90 degrees, knots at the segment end angles.
struct UnitArc {
  std::vector<double> knots;
  std::vector<Eigen::Vector2d> points;  // (cos, sin) frame coordinates
  std::vector<double> weights;
};

// cos and sin with the rounding residue of multiples of pi/2 removed (cos(pi/2) = 6e-17),
// so that e.g. a sphere's pole row of control points coincides exactly.
Eigen::Vector2d CosSin(double angle) {
  Eigen::Vector2d c(std::cos(angle), std::sin(angle));
  for (int k = 0; k < 2; ++k)
    if (std::abs(c[k]) < 1e-15) c[k] = 0.0;
  return c;
}

UnitArc MakeUnitArc(double a0, double a1) {
  UnitArc arc;
  const double span = a1 - a0;
  // 1e-9 keeps a span of exactly k * 90 degrees (up to rounding) at k segments.
  const int segments = std::max(1, static_cast<int>(std::ceil(span / (0.5 * kPi) - 1e-9)));
  const double step = span / segments;
  const double mid_weight = std::cos(0.5 * step);
  arc.knots = {a0, a0, a0};
  for (int k = 0; k < segments; ++k) {
    const double t0 = a0 + k * step;
    const double tm = t0 + 0.5 * step;
    if (k == 0) {
      arc.points.push_back(CosSin(t0));
      arc.weights.push_back(1.0);
    }
    arc.points.push_back(CosSin(tm) / mid_weight);
    arc.weights.push_back(mid_weight);
    const double t1 = (k + 1 == segments) ? a1 : t0 + step;
    arc.points.push_back(CosSin(t1));
    arc.weights.push_back(1.0);
    if (k + 1 < segments) {
      arc.knots.push_back(t1);
      arc.knots.push_back(t1);
    }
  }
  arc.knots.insert(arc.knots.end(), {a1, a1, a1});
  return arc;
}

// Degree-1 "arc" (a straight profile) between two values, for cylinders, cones and planes.
struct Profile {
  std::vector<double> knots;
  std::vector<Eigen::Vector2d> points;  // (rho, z) in the frame
  std::vector<double> weights;
  int degree = 1;
};

Profile LineProfile(double t0, double t1, const Eigen::Vector2d& p0, const Eigen::Vector2d& p1) {
  return Profile{{t0, t0, t1, t1}, {p0, p1}, {1.0, 1.0}, 1};
}

// Surface of revolution (Piegl & Tiller A8.1): the profile (rho, z) swept around frame.axis
// by the arc of u: P_ij = origin + z_j axis + rho_j (c_i.x x_dir + c_i.y y_dir),
// w_ij = w_i w_j. Exact because the arc's weighted points and the profile factor.
NurbsSurface Revolve(const AnalyticFrame& frame, const UnitArc& arc, const Profile& profile) {
  const Eigen::Vector3d y_dir = frame.axis.cross(frame.x_dir);
  const int num_u = static_cast<int>(arc.points.size());
  const int num_v = static_cast<int>(profile.points.size());
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  points.reserve(num_u * num_v);
  for (int i = 0; i < num_u; ++i) {
    const Eigen::Vector3d radial = arc.points[i].x() * frame.x_dir + arc.points[i].y() * y_dir;
    for (int j = 0; j < num_v; ++j) {
      points.push_back(frame.origin + profile.points[j].y() * frame.axis +
                       profile.points[j].x() * radial);
      weights.push_back(arc.weights[i] * profile.weights[j]);
    }
  }
  return NurbsSurface(2, profile.degree, arc.knots, profile.knots, num_u, num_v,
                      std::move(points), std::move(weights));
}

// Primitive of a surface of revolution around frame.axis.
Primitive AxisPrimitive(const AnalyticFrame& frame, double radius_mm, double minor_radius_mm,
                        double half_angle_rad) {
  Primitive prim;
  prim.origin = frame.origin;
  prim.axis = frame.axis;
  prim.radius_mm = radius_mm;
  prim.minor_radius_mm = minor_radius_mm;
  prim.half_angle_rad = half_angle_rad;
  return prim;
}

// Fills domain, trim rectangle and bbox (from a 65 x 65 sample grid) of a face with a surface.
void FinishFace(Face* face) {
  const NurbsSurface& s = *face->surface;
  face->uv_domain = Eigen::AlignedBox2d(Eigen::Vector2d(s.u_min(), s.v_min()),
                                        Eigen::Vector2d(s.u_max(), s.v_max()));
  const Eigen::Vector2d lo = face->uv_domain.min(), hi = face->uv_domain.max();
  face->trim_loops_uv = {{lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())}};
  constexpr int kSamples = 64;
  face->bbox.setEmpty();
  for (int i = 0; i <= kSamples; ++i) {
    for (int j = 0; j <= kSamples; ++j) {
      const double u = lo.x() + (hi.x() - lo.x()) * i / kSamples;
      const double v = lo.y() + (hi.y() - lo.y()) * j / kSamples;
      face->bbox.extend(s.Evaluate(u, v));
    }
  }
}

}  // namespace

Face MakePlaneFace(const Eigen::Vector3d& origin, const Eigen::Vector3d& x_dir,
                   const Eigen::Vector3d& y_dir, const Eigen::Vector2d& u_range_mm,
                   const Eigen::Vector2d& v_range_mm) {
  Face face;
  face.type = SurfaceType::kPlane;
  const double u0 = u_range_mm[0], u1 = u_range_mm[1], v0 = v_range_mm[0], v1 = v_range_mm[1];
  std::vector<Eigen::Vector3d> points = {origin + u0 * x_dir + v0 * y_dir, origin + u0 * x_dir + v1 * y_dir,
                                         origin + u1 * x_dir + v0 * y_dir, origin + u1 * x_dir + v1 * y_dir};
  face.surface = NurbsSurface(1, 1, {u0, u0, u1, u1}, {v0, v0, v1, v1}, 2, 2, std::move(points),
                              {1.0, 1.0, 1.0, 1.0});
  Primitive prim;  // a plane's axis is its outward normal
  prim.origin = origin;
  prim.axis = x_dir.cross(y_dir).normalized();
  face.primitive = prim;
  face.area_mm2 = (u1 - u0) * (v1 - v0);
  FinishFace(&face);
  return face;
}

Face MakeCylinderFace(const AnalyticFrame& frame, double radius_mm,
                      const Eigen::Vector2d& angle_range_rad,
                      const Eigen::Vector2d& height_range_mm, bool outward_away_from_axis) {
  Face face;
  face.type = SurfaceType::kCylinder;
  const double h0 = height_range_mm[0], h1 = height_range_mm[1];
  face.surface = Revolve(frame, MakeUnitArc(angle_range_rad[0], angle_range_rad[1]),
                         LineProfile(h0, h1, {radius_mm, h0}, {radius_mm, h1}));
  face.reversed = !outward_away_from_axis;  // su x sv points away from the axis
  face.primitive = AxisPrimitive(frame, radius_mm, 0.0, 0.0);
  face.area_mm2 = radius_mm * (angle_range_rad[1] - angle_range_rad[0]) * (h1 - h0);
  FinishFace(&face);
  return face;
}

Face MakeConeFace(const AnalyticFrame& frame, double half_angle_rad,
                  const Eigen::Vector2d& angle_range_rad, const Eigen::Vector2d& height_range_mm,
                  bool outward_away_from_axis) {
  Face face;
  face.type = SurfaceType::kCone;
  const double h0 = height_range_mm[0], h1 = height_range_mm[1], t = std::tan(half_angle_rad);
  face.surface = Revolve(frame, MakeUnitArc(angle_range_rad[0], angle_range_rad[1]),
                         LineProfile(h0, h1, {h0 * t, h0}, {h1 * t, h1}));
  face.reversed = !outward_away_from_axis;
  face.primitive = AxisPrimitive(frame, 0.0, 0.0, half_angle_rad);
  // Lateral area: integral of (angle span) * h tan(a) * dh / cos(a).
  face.area_mm2 = (angle_range_rad[1] - angle_range_rad[0]) * t * (h1 * h1 - h0 * h0) /
                  (2.0 * std::cos(half_angle_rad));
  FinishFace(&face);
  return face;
}

Face MakeSphereFace(const AnalyticFrame& frame, double radius_mm,
                    const Eigen::Vector2d& longitude_range_rad,
                    const Eigen::Vector2d& latitude_range_rad, bool outward_away_from_centre) {
  Face face;
  face.type = SurfaceType::kSphere;
  const UnitArc meridian = MakeUnitArc(latitude_range_rad[0], latitude_range_rad[1]);
  Profile profile{meridian.knots, {}, meridian.weights, 2};
  for (const Eigen::Vector2d& c : meridian.points) profile.points.push_back(radius_mm * c);
  face.surface = Revolve(frame, MakeUnitArc(longitude_range_rad[0], longitude_range_rad[1]), profile);
  face.reversed = !outward_away_from_centre;  // east x north = up
  face.primitive = AxisPrimitive(frame, radius_mm, 0.0, 0.0);
  face.area_mm2 = radius_mm * radius_mm * (longitude_range_rad[1] - longitude_range_rad[0]) *
                  (std::sin(latitude_range_rad[1]) - std::sin(latitude_range_rad[0]));
  FinishFace(&face);
  return face;
}

Face MakeTorusFace(const AnalyticFrame& frame, double major_radius_mm, double minor_radius_mm,
                   const Eigen::Vector2d& angle_range_rad, const Eigen::Vector2d& tube_range_rad,
                   bool outward_away_from_tube_centre) {
  Face face;
  face.type = SurfaceType::kTorus;
  const UnitArc tube = MakeUnitArc(tube_range_rad[0], tube_range_rad[1]);
  Profile profile{tube.knots, {}, tube.weights, 2};
  // Translating a rational curve's control points (same weights) translates the curve.
  for (const Eigen::Vector2d& c : tube.points)
    profile.points.push_back(Eigen::Vector2d(major_radius_mm, 0.0) + minor_radius_mm * c);
  face.surface = Revolve(frame, MakeUnitArc(angle_range_rad[0], angle_range_rad[1]), profile);
  face.reversed = !outward_away_from_tube_centre;
  face.primitive = AxisPrimitive(frame, major_radius_mm, minor_radius_mm, 0.0);
  face.area_mm2 = (angle_range_rad[1] - angle_range_rad[0]) * minor_radius_mm *
                  (major_radius_mm * (tube_range_rad[1] - tube_range_rad[0]) +
                   minor_radius_mm * (std::sin(tube_range_rad[1]) - std::sin(tube_range_rad[0])));
  FinishFace(&face);
  return face;
}

int AddFace(CadModel* model, Face face) {
  face.id = static_cast<int>(model->faces.size()) + 1;
  model->faces.push_back(std::move(face));
  return model->faces.back().id;
}

void TessellateUntrimmedFaces(CadModel* model, int cells_per_side) {
  const int n = std::max(1, cells_per_side);
  Mesh& mesh = model->mesh;
  mesh = Mesh();
  double chord_mm = 0.0;
  for (const Face& face : model->faces) {
    if (!face.surface) {
      CI_LOG(kWarning) << "TessellateUntrimmedFaces: face " << face.id << " has no surface, skipped";
      continue;
    }
    const NurbsSurface& s = *face.surface;
    const Eigen::Vector2d lo = face.uv_domain.min(), hi = face.uv_domain.max();
    const int base = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const Eigen::Vector2d uv(lo.x() + (hi.x() - lo.x()) * i / n, lo.y() + (hi.y() - lo.y()) * j / n);
        mesh.vertices.push_back(s.Evaluate(uv.x(), uv.y()));
        mesh.vertex_uv.push_back(uv);
      }
    }
    auto index = [&](int i, int j) { return base + i * (n + 1) + j; };
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        // Counter-clockwise in (u, v) maps to su x sv; reversed faces are wound the other way.
        const Eigen::Vector3i tris[2] = {{index(i, j), index(i + 1, j), index(i + 1, j + 1)},
                                         {index(i, j), index(i + 1, j + 1), index(i, j + 1)}};
        for (Eigen::Vector3i tri : tris) {
          if (face.reversed) std::swap(tri[1], tri[2]);
          const Eigen::Vector3d& a = mesh.vertices[tri[0]];
          const Eigen::Vector3d& b = mesh.vertices[tri[1]];
          const Eigen::Vector3d& c = mesh.vertices[tri[2]];
          // Collapsed at a pole or apex (area below 1e-12 of the squared edge length: rounding).
          const double edge2 = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
          if (!((b - a).cross(c - a).norm() > 1e-12 * edge2)) continue;
          const Eigen::Vector2d uv_c =
              (mesh.vertex_uv[tri[0]] + mesh.vertex_uv[tri[1]] + mesh.vertex_uv[tri[2]]) / 3.0;
          chord_mm = std::max(chord_mm, (s.Evaluate(uv_c.x(), uv_c.y()) - (a + b + c) / 3.0).norm());
          mesh.triangles.push_back(tri);
          mesh.triangle_face_id.push_back(face.id);
        }
      }
    }
  }
  model->chord_tolerance_mm = chord_mm;
}

CadModel MakeBoxModel(const Eigen::Vector3d& size_mm, int cells_per_side) {
  CadModel model;
  model.format = "analytic";
  const Eigen::Vector3d h = 0.5 * size_mm;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  // (origin, x_dir, y_dir, half extents along x_dir and y_dir); x_dir x y_dir = outward.
  const struct {
    Eigen::Vector3d origin, xd, yd;
    double hu, hv;
  } sides[6] = {{h.x() * x, y, z, h.y(), h.z()},  {-h.x() * x, z, y, h.z(), h.y()},
                {h.y() * y, z, x, h.z(), h.x()},  {-h.y() * y, x, z, h.x(), h.z()},
                {h.z() * z, x, y, h.x(), h.y()},  {-h.z() * z, y, x, h.y(), h.x()}};
  for (const auto& side : sides) {
    AddFace(&model, MakePlaneFace(side.origin, side.xd, side.yd, {-side.hu, side.hu}, {-side.hv, side.hv}));
  }
  TessellateUntrimmedFaces(&model, cells_per_side);
  return model;
}

}  // namespace cadinspect
