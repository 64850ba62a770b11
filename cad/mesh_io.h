#pragma once
// Mesh files: STL (ascii/binary), PLY (ascii/binary le/be) and OBJ triangle meshes.

#include <string>

#include "cad/mesh.h"
#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

struct MeshReadOptions {
  LengthUnit units = LengthUnit::kMillimetre;  // unit of the file's coordinates
};

// What the reader found; format is "stl-ascii", "stl-binary", "ply-ascii", "ply-binary-le",
// "ply-binary-be" or "obj".
struct MeshReadInfo {
  std::string format;
  size_t dropped_non_finite = 0;  // triangles dropped for NaN/Inf coordinates
  size_t degenerate_triangles = 0;
};

// Reads a mesh; the format is detected from content (binary STL by size arithmetic, not by the
// word "solid"). Errors name the file and line or byte offset (StatusCode::kInvalidInput).
Status ReadMesh(const std::string& path, const MeshReadOptions& options, Mesh* mesh,
                MeshReadInfo* info);

enum class MeshFormat { kStlBinary, kStlAscii, kPlyBinary, kPlyAscii, kObj };
// Writes atomically (temporary name, then rename).
Status WriteMesh(const std::string& path, const Mesh& mesh, MeshFormat format);

}  // namespace cadinspect
