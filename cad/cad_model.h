#pragma once
// CadModel: the faces of a part, each an exact NURBS with trims, plus a tessellation whose
// triangles carry face ids.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "cad/mesh.h"
#include "cad/nurbs_surface.h"
#include "cad/occt_surface.h"

namespace cadinspect {

enum class SurfaceType {
  kPlane, kCylinder, kCone, kSphere, kTorus, kRevolution, kExtrusion, kBSpline, kBezier,
  kOffset, kFreeform,  // kFreeform: an STL region that no primitive fits
  kOther,
};
const char* ToString(SurfaceType type);  // "plane", "cylinder", ..., "bspline", "freeform", "other"
bool FromString(const std::string& text, SurfaceType* type);

// Nominal analytic parameters of a plane / cylinder / cone / sphere / torus face, in mm.
// Axis directions are unit vectors; for a plane, axis is the outward normal.
struct Primitive {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // plane: a point; cylinder/cone: a point on the axis (cone: apex); sphere/torus: centre
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius_mm = 0.0;       // cylinder, sphere, torus major radius; cone: 0 (apex form)
  double minor_radius_mm = 0.0; // torus
  double half_angle_rad = 0.0;  // cone
};

struct Face {
  int id = 0;              // 1-based, in TopExp_Explorer(shape, TopAbs_FACE) order
  int source_id = 0;       // IGES directory-entry number or STEP #id; 0 when unknown
  std::string name;        // from the file when it has one
  SurfaceType type = SurfaceType::kOther;
  double area_mm2 = 0.0;
  Eigen::AlignedBox3d bbox;
  // True when the outward (out of material) normal is -(su x sv).
  bool reversed = false;
  // The exact surface as NURBS; empty for STL regions, for faces evaluated by OpenCASCADE and
  // for faces that could not be read.
  std::optional<NurbsSurface> surface;
  // The exact surface of a face that has no exact NURBS form, evaluated by OpenCASCADE itself
  // (trims and tessellation (u, v) are then that surface's parameters); set only when surface
  // is empty.
  std::optional<OcctSurface> occt_surface;
  // Why the face has no surface or cannot be inspected (empty when fine).
  std::string unsupported_reason;
  // Parametric box of the trimmed face.
  Eigen::AlignedBox2d uv_domain;
  // Trimming boundary: closed polylines in (u, v); the first is the outer loop.
  std::vector<std::vector<Eigen::Vector2d>> trim_loops_uv;
  std::optional<Primitive> primitive;

  double OutwardSign() const { return reversed ? -1.0 : 1.0; }
  // True when the face has an exact surface (NURBS or OpenCASCADE's).
  bool has_exact_surface() const { return surface.has_value() || occt_surface.has_value(); }
  // Point and derivatives (order 0, 1 or 2) of the exact surface at (u, v); zeros when there
  // is none.
  SurfaceDerivatives SurfaceDerivativesAt(double u, double v, int order = 2) const;
};

// How a face's geometry is measured.
enum class FaceEvaluation {
  kNurbs,        // exact NURBS, our evaluator
  kOpenCascade,  // exact, OpenCASCADE's evaluation of the file's surface (slower)
  kMesh,         // the tessellation only (faces of STL/PLY/OBJ meshes)
  kUnsupported,  // not measurable: unsupported_reason says why
};
const char* ToString(FaceEvaluation evaluation);  // "nurbs", "opencascade", "mesh", "unsupported"
bool FromString(const std::string& text, FaceEvaluation* evaluation);
FaceEvaluation EvaluationOf(const Face& face);

struct CadModel {
  std::string path;        // file it was read from
  std::string format;      // "iges", "step", "stl-ascii", "stl-binary", "ply-...", "obj"
  std::vector<Face> faces; // faces[i].id == i + 1
  Mesh mesh;               // tessellation; mesh.triangle_face_id refers to faces
  double chord_tolerance_mm = 0.0;  // deflection used for the tessellation (0 for a read mesh)

  const Face& face(int id) const { return faces.at(static_cast<size_t>(id - 1)); }
  Eigen::AlignedBox3d BoundingBox() const { return mesh.BoundingBox(); }
};

}  // namespace cadinspect
