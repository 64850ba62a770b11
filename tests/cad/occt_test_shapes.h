#pragma once
// OpenCASCADE solids with known dimensions for the cad/ tests, and helpers that write them as
// IGES/STEP files.

#include <TopoDS_Shape.hxx>

#include <string>

#include "cad/cad_model.h"

namespace cadinspect::testing {

// Box [0,40] x [0,30] x [0,20] mm with a through hole of radius 6 mm along z at (20, 15):
// 7 faces (6 planes, 1 cylinder whose outward normal points towards the axis).
inline constexpr double kBoxX = 40.0, kBoxY = 30.0, kBoxZ = 20.0, kHoleRadius = 6.0;
TopoDS_Shape BoxWithHole();
// Box [0,40] x [0,30] x [0,20] with a boss of radius 6 and height 10 on top at (20, 15):
// 8 faces (7 planes, 1 cylinder whose outward normal points away from the axis).
inline constexpr double kBossHeight = 10.0;
TopoDS_Shape BoxWithBoss();
// Sphere of radius r centred at c.
TopoDS_Shape Sphere(double radius_mm, const Eigen::Vector3d& centre);
// Torus around z through the origin.
TopoDS_Shape Torus(double major_mm, double minor_mm);
// Truncated cone along z from radius r1 at z = 0 to r2 at z = h.
TopoDS_Shape Cone(double r1_mm, double r2_mm, double h_mm);

// One face: the offset by offset_mm of a biquadratic B-spline patch over [10, 30] x [10, 30]
// mm with a 6 mm bump, over the patch's range [0, 1]^2 (a surface with no exact NURBS form).
TopoDS_Shape OffsetBSplineFace(double offset_mm);

// CadModelFromShape with default options; fails the calling test on error.
CadModel ModelOf(const TopoDS_Shape& shape);

// Writes shape as IGES in the given unit ("MM", "CM", ...) as BRep solids (186/510/508) or
// STEP AP214; return false on failure.
bool WriteIges(const TopoDS_Shape& shape, const std::string& path, const char* unit = "MM");
bool WriteStep(const TopoDS_Shape& shape, const std::string& path);

// Signed volume enclosed by a closed triangle mesh (positive when windings point outward).
double SignedVolume(const Mesh& mesh);

}  // namespace cadinspect::testing
