#pragma once
// Mesh files: STL (ascii/binary), PLY (ascii/binary le/be) and OBJ triangle meshes.
//
// STL stores every triangle with its own three vertices; the reader welds vertices whose
// coordinates are bit-identical (after scaling, -0 == +0) so that the Mesh is indexed and
// triangle adjacency is available. STL facet normals and attribute bytes are ignored (the
// winding defines the normal). Binary STL is recognised by its size, 84 + 50 * n bytes for
// the n in bytes 80..83, never by the word "solid" (binary headers often begin with it).
// PLY: element vertex (x y z, optional u v -> vertex_uv), element face (list vertex_indices or
// vertex_index; optional int face_id -> triangle_face_id). PLY and OBJ polygons with more
// than three vertices are split into a triangle fan; OBJ negative (relative) indices are
// resolved, texture/normal indices ("1/2/3") ignored.
// NaN/Inf coordinates: vertices with a non-finite coordinate are removed together with every
// triangle that uses them (counted in MeshReadInfo::dropped_non_finite). Degenerate triangles
// (repeated vertex or zero area) are kept and counted.

#include <string>
#include <string_view>
#include <vector>

#include "cad/mesh.h"
#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

struct MeshReadOptions {
  LengthUnit units = LengthUnit::kMillimetre;  // unit of the file's coordinates
  bool Check(std::string* error) const { return true; }
};

// What the reader found; format is "stl-ascii", "stl-binary", "ply-ascii", "ply-binary-le",
// "ply-binary-be" or "obj".
struct MeshReadInfo {
  std::string format;
  size_t dropped_non_finite = 0;  // triangles dropped for NaN/Inf coordinates
  size_t degenerate_triangles = 0;
  size_t bytes = 0;               // file size
  std::vector<std::string> warnings;  // e.g. an ascii STL that ends without 'endsolid' (truncated?)
};

// Reads a mesh; the format comes from the extension (.stl, .ply, .obj) and the content must
// agree with it; an unknown extension is detected from the content. Errors name the file and
// the line or byte offset (StatusCode::kInvalidInput): truncated data, a header promising
// more than the file holds (checked before allocating), indices out of range, non-numeric
// tokens, a PLY without faces. On error *mesh is left empty.
Status ReadMesh(const std::string& path, const MeshReadOptions& options, Mesh* mesh,
                MeshReadInfo* info);

// True when a file of file_size bytes whose first bytes are `head` is a binary STL: its size
// is exactly 84 + 50 * n for the little-endian n in bytes 80..83 (head needs >= 84 bytes).
bool IsBinaryStlSize(std::string_view head, size_t file_size);

enum class MeshFormat { kStlBinary, kStlAscii, kPlyBinary, kPlyAscii, kObj };
const char* ToString(MeshFormat format);  // "stl-binary", "stl-ascii", "ply-binary", "ply-ascii", "obj"
bool FromString(const std::string& text, MeshFormat* format);

// Writes atomically (temporary name, then rename). Text formats use the shortest decimal that
// reads back exactly; binary STL stores float32 (its format), binary PLY float64. PLY keeps
// triangle_face_id (face_id) and vertex_uv (u v). kInvalidArgument for indices out of range or
// per-triangle/per-vertex arrays of the wrong size.
Status WriteMesh(const std::string& path, const Mesh& mesh, MeshFormat format);

}  // namespace cadinspect
