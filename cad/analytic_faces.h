#pragma once
// Exact NURBS faces of planes, cylinders, cones, spheres and tori (rational quadratic arcs,
// Piegl & Tiller §7.5 and A8.1 surfaces of revolution), and a uniform (u, v) tessellation of
// untrimmed faces: test parts built without OpenCASCADE.
//
// Every builder returns a Face with id 0 (AddFace numbers it), surface, primitive, type,
// area, bbox, uv_domain = the NURBS domain and one trim loop = that domain rectangle.
// Angles are radians. In the rational-arc directions the NURBS parameter equals the true
// angle at every arc segment end (segments of at most 90 degrees) and deviates from it
// in between; the geometry is exact everywhere.

#include <Eigen/Core>

#include "cad/cad_model.h"

namespace cadinspect {

// Position and orientation of an analytic surface: origin, unit axis, unit reference direction
// x_dir perpendicular to axis (angle 0); y_dir = axis x x_dir.
struct AnalyticFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d x_dir = Eigen::Vector3d::UnitX();
};

// Plane origin + u x_dir + v y_dir, (u, v) in u_range_mm x v_range_mm; x_dir, y_dir unit and
// perpendicular; the outward normal is x_dir x y_dir.
Face MakePlaneFace(const Eigen::Vector3d& origin, const Eigen::Vector3d& x_dir,
                   const Eigen::Vector3d& y_dir, const Eigen::Vector2d& u_range_mm,
                   const Eigen::Vector2d& v_range_mm);

// Cylinder of radius_mm around frame.axis: u = angle from x_dir in angle_range_rad (span
// <= 2 pi), v = height along the axis in height_range_mm. outward_away_from_axis: true for a
// shaft (material inside), false for a bore.
Face MakeCylinderFace(const AnalyticFrame& frame, double radius_mm,
                      const Eigen::Vector2d& angle_range_rad,
                      const Eigen::Vector2d& height_range_mm, bool outward_away_from_axis = true);

// Cone with apex frame.origin opening along frame.axis with half_angle_rad in (0, pi/2):
// u = angle, v = height above the apex in height_range_mm (0 <= h0 < h1; h0 = 0 puts a
// degenerate edge at the apex).
Face MakeConeFace(const AnalyticFrame& frame, double half_angle_rad,
                  const Eigen::Vector2d& angle_range_rad, const Eigen::Vector2d& height_range_mm,
                  bool outward_away_from_axis = true);

// Sphere of radius_mm centred at frame.origin: u = longitude from x_dir, v = latitude in
// [-pi/2, pi/2] (a full latitude range puts degenerate poles at the domain's v edges).
Face MakeSphereFace(const AnalyticFrame& frame, double radius_mm,
                    const Eigen::Vector2d& longitude_range_rad,
                    const Eigen::Vector2d& latitude_range_rad,
                    bool outward_away_from_centre = true);

// Torus centred at frame.origin around frame.axis: u = angle around the axis, v = angle
// around the tube (0 on the outer equator, pi/2 on top); major > minor > 0.
Face MakeTorusFace(const AnalyticFrame& frame, double major_radius_mm, double minor_radius_mm,
                   const Eigen::Vector2d& angle_range_rad, const Eigen::Vector2d& tube_range_rad,
                   bool outward_away_from_tube_centre = true);

// Appends face to model with id = model->faces.size() + 1; returns that id.
int AddFace(CadModel* model, Face face);

// Replaces model->mesh by a uniform cells_per_side x cells_per_side grid over each face's
// uv_domain (two triangles per cell, wound counter-clockwise seen from outside, zero-area
// triangles at poles dropped), with triangle_face_id and vertex_uv; vertices are not shared
// between faces. Faces without a surface are skipped. Sets model->chord_tolerance_mm to the
// largest distance measured between a cell's triangle centroids and the surface.
// Trims are ignored: meant for faces whose trim is their domain rectangle.
void TessellateUntrimmedFaces(CadModel* model, int cells_per_side);

// Axis-aligned box [-size/2, size/2] (mm) centred at the origin: six planar faces with outward
// normals, ids 1..6 in the order +x, -x, +y, -y, +z, -z, tessellated with cells_per_side.
CadModel MakeBoxModel(const Eigen::Vector3d& size_mm, int cells_per_side = 4);

}  // namespace cadinspect
