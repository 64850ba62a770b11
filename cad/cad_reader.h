#pragma once
// Reads any CAD model: IGES and STEP through OpenCASCADE (exact NURBS faces, tessellated),
// STL/PLY/OBJ meshes (faces found by region growing and classified by primitive fits).

#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "common/progress.h"
#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

struct CadReadOptions {
  // Tessellation chord deviation, mm; <= 0 means max(0.005 mm, 1e-4 of the bbox diagonal)...
  // see cad/tessellation.h for the exact rule.
  double chord_tolerance_mm = 0.0;
  // Angular deflection of the tessellation, degrees.
  double angular_tolerance_deg = 10.0;
  // Unit of a mesh file's coordinates (IGES/STEP carry their own unit).
  LengthUnit mesh_units = LengthUnit::kMillimetre;
  // STL region growing: neighbouring triangles whose normals differ by more than this start a
  // new face, degrees.
  double feature_angle_deg = 30.0;
  bool Check(std::string* error) const;
};

struct CadReadSummary {
  std::vector<std::string> warnings;  // e.g. "face 12 (IGES DE 245): surface could not be converted to NURBS"
  int unsupported_faces = 0;
  double read_seconds = 0.0;
  double tessellate_seconds = 0.0;
};

// Dispatches on content/extension (.igs/.iges, .stp/.step, .stl/.ply/.obj). Exit-code class
// kInvalidInput (3) when nothing usable remains; OpenCASCADE exceptions never escape.
Status ReadCadModel(const std::string& path, const CadReadOptions& options, CadModel* model,
                    CadReadSummary* summary, Progress* progress = nullptr);

}  // namespace cadinspect
