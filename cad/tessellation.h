#pragma once
// Tessellation of an OpenCASCADE shape (BRepMesh_IncrementalMesh): every triangle carries its
// CAD face id, every vertex the (u, v) of its face.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cad/mesh.h"
#include "common/status.h"

class TopoDS_Shape;  // OpenCASCADE; the header stays out of ours

namespace cadinspect {

// Chord-tolerance rule: a requested tolerance > 0 is used as given; a requested tolerance <= 0
// means max(kMinChordToleranceMm, kRelativeChordTolerance * bounding-box diagonal), i.e.
// max(0.005 mm, 1e-4 of the diagonal).
inline constexpr double kMinChordToleranceMm = 0.005;
inline constexpr double kRelativeChordTolerance = 1e-4;
double EffectiveChordTolerance(double requested_mm, const Eigen::AlignedBox3d& bbox);

struct TessellationOptions {
  // Maximum distance between a triangle and its face, mm; <= 0: the rule above.
  double chord_tolerance_mm = 0.0;
  // Maximum angle between the normals of neighbouring triangle vertices on a face, degrees;
  // in (0, 90].
  double angular_tolerance_deg = 10.0;
  // Mesh faces in parallel (BRepMesh's own threads); the result does not depend on it.
  bool parallel = true;
  bool Check(std::string* error) const;
};

struct TessellationSummary {
  enum class Termination {
    kNotRun,
    kSuccess,  // every face has triangles
    kPartial,  // some faces have none (listed); points near them cannot be seeded from the mesh
    kFailed,   // no triangles at all
  };
  Termination termination = Termination::kNotRun;
  std::string message;
  double chord_tolerance_mm = 0.0;  // the tolerance actually used
  int num_faces = 0;
  size_t num_triangles = 0;
  size_t num_vertices = 0;
  std::vector<int> faces_without_triangles;  // face ids
  double seconds = 0.0;
  std::string BriefReport() const;
  std::string FullReport() const;
};
const char* ToString(TessellationSummary::Termination termination);  // "not_run", "success", ...
bool FromString(const std::string& text, TessellationSummary::Termination* termination);

// Meshes every face of shape and gathers the triangulations into mesh:
// - face ids are 1-based in TopExp_Explorer(shape, TopAbs_FACE) order (CadModel's face order);
// - vertices are not shared between faces, so that mesh->vertex_uv holds each vertex's (u, v)
//   on its own face, in the parameters of the face's OpenCASCADE surface (BRep_Tool::Surface;
//   the OCCT reader maps them to its NURBS parameters afterwards);
// - the face Location is applied to the nodes;
// - triangles are wound counter-clockwise seen from outside the material: flipped for faces
//   whose orientation is TopAbs_REVERSED.
// Existing triangulations of the shape are discarded first, so the result depends only on the
// shape and the options. Status kInvalidInput when no face gets any triangle.
Status TessellateShape(const TopoDS_Shape& shape, const TessellationOptions& options, Mesh* mesh,
                       TessellationSummary* summary);

}  // namespace cadinspect
