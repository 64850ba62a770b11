#pragma once
// A triangle mesh (STL/PLY/OBJ) as a CadModel: coincident vertices welded, faces found by
// region growing over the triangle adjacency with a feature-angle threshold, each region
// classified plane / cylinder / sphere / cone / free-form by least-squares fits
// (cad/primitive_fit.h) of its vertices.

#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "cad/mesh.h"
#include "common/status.h"

namespace cadinspect {

struct MeshFacesOptions {
  // Neighbouring triangles whose normals differ by more than this start a new face, degrees;
  // in (0, 180).
  double feature_angle_deg = 30.0;
  // Vertices closer than this are one vertex, mm; <= 0: 1e-6 of the bounding-box diagonal
  // (float rounding of a binary STL is about 6e-8 of the coordinates).
  double weld_tolerance_mm = 0.0;
  // A region is a primitive when the RMS orthogonal distance of its vertices to the fitted
  // primitive is at most this, mm; <= 0: 1e-4 of the bounding-box diagonal (the chord rule of
  // cad/tessellation.h: a CAD tessellation's vertices lie on the surface up to file rounding,
  // so an exact primitive fits far better than this, a free-form surface far worse).
  double fit_tolerance_mm = 0.0;
  bool Check(std::string* error) const;
};

struct MeshFacesSummary {
  enum class Termination {
    kNotRun,
    kSuccess,
    kFailed,  // no usable triangle
  };
  Termination termination = Termination::kNotRun;
  std::string message;
  size_t input_vertices = 0;
  size_t welded_vertices = 0;        // vertices after welding
  size_t degenerate_triangles = 0;   // zero-area or collapsed triangles (dropped)
  size_t boundary_edges = 0;         // edges with one triangle (an open mesh)
  size_t non_manifold_edges = 0;     // edges with more than two triangles (never grown across)
  int num_faces = 0;
  int planes = 0, cylinders = 0, spheres = 0, cones = 0, freeform = 0;
  double weld_tolerance_mm = 0.0;    // tolerances actually used
  double fit_tolerance_mm = 0.0;
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string BriefReport() const;
  std::string FullReport() const;
};
const char* ToString(MeshFacesSummary::Termination termination);  // "not_run", "success", "failed"
bool FromString(const std::string& text, MeshFacesSummary::Termination* termination);

// Builds model from mesh: model->mesh is the welded mesh with triangle_face_id (no vertex_uv),
// model->faces the regions in the order of their lowest triangle index, each with type,
// primitive (plane normal pointing out of the material, i.e. along the triangles' winding
// normals), area, bounding box and no NURBS surface. model->chord_tolerance_mm is 0.
// kInvalidInput when the mesh has no triangle of positive area.
Status MeshToCadModel(Mesh mesh, const MeshFacesOptions& options, CadModel* model,
                      MeshFacesSummary* summary);

}  // namespace cadinspect
