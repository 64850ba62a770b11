// Indexed mesh formats: PLY meshes (vertex + face elements) and Wavefront OBJ.
#include <cmath>
#include <limits>
#include <string>

#include "cad/mesh_io_internal.h"
#include "common/number_format.h"
#include "common/ply_format.h"
#include "common/text_parse.h"

namespace cadinspect::mesh_io_internal {
namespace {

// Adds the fan of a polygon (vertex indices already validated).
template <typename Index>
void AddFan(const Index* v, size_t n, std::vector<Eigen::Vector3i>* triangles) {
  for (size_t k = 1; k + 1 < n; ++k) {
    triangles->emplace_back(static_cast<int>(v[0]), static_cast<int>(v[k]), static_cast<int>(v[k + 1]));
  }
}

}  // namespace

Status ReadPlyMesh(const std::string& path, std::string_view file, double mm, Mesh* mesh, MeshReadInfo* info) {
  PlyHeader header;
  Status status = ParsePlyHeader(path, file, &header);
  if (!status.ok()) return status;
  const int v = header.FindElement("vertex");
  const int f = header.FindElement("face");
  if (v < 0) return ErrorAtLine(path, file, 0, "PLY file has no 'vertex' element");
  if (f < 0 || header.elements[static_cast<size_t>(f)].count == 0) {
    return ErrorAtLine(path, file, 0, "PLY file has no faces: a point cloud, not a mesh (read it as a scan)");
  }
  const PlyElement& vertex = header.elements[static_cast<size_t>(v)];
  const PlyElement& face = header.elements[static_cast<size_t>(f)];
  const int px = vertex.FindProperty("x"), py = vertex.FindProperty("y"), pz = vertex.FindProperty("z");
  if (px < 0 || py < 0 || pz < 0) {
    return Status::InvalidInput(path + ": line " + std::to_string(vertex.header_line) +
                                ": element 'vertex' lacks one of the properties x, y, z");
  }
  int list = face.FindProperty("vertex_indices");
  if (list < 0) list = face.FindProperty("vertex_index");
  if (list < 0 || !face.properties[static_cast<size_t>(list)].is_list) {
    return Status::InvalidInput(path + ": line " + std::to_string(face.header_line) +
                                ": element 'face' has no list property vertex_indices");
  }
  if (vertex.count == 0) {
    return Status::InvalidInput(path + ": line " + std::to_string(vertex.header_line) +
                                ": element 'vertex' is empty, but the faces need vertices");
  }
  // Counts were checked against the file size by ParsePlyHeader, so these allocations are bounded.
  mesh->vertices.resize(vertex.count);  // uninitialised (Eigen): the decoder writes them
  std::vector<PlyBodyReader::Column> vertex_columns = {
      {px, mesh->vertices.data()->data() + 0, 3, mm},
      {py, mesh->vertices.data()->data() + 1, 3, mm},
      {pz, mesh->vertices.data()->data() + 2, 3, mm}};
  const int pu = vertex.FindProperty("u"), pv = vertex.FindProperty("v");
  if (pu >= 0 && pv >= 0) {
    mesh->vertex_uv.resize(vertex.count);
    vertex_columns.push_back({pu, mesh->vertex_uv.data()->data() + 0, 2, 1.0});
    vertex_columns.push_back({pv, mesh->vertex_uv.data()->data() + 1, 2, 1.0});
  }
  const int pid = face.FindProperty("face_id");
  std::vector<double> face_ids;
  std::vector<PlyBodyReader::Column> face_columns;
  if (pid >= 0 && !face.properties[static_cast<size_t>(pid)].is_list) {
    face_ids.resize(face.count);
    face_columns.push_back({pid, face_ids.data(), 1, 1.0});
  }
  std::vector<uint64_t> triangle_item;  // the face item of each triangle, for face_id
  std::vector<int> polygon;
  const double vertex_count = static_cast<double>(vertex.count);
  auto sink = [&](uint64_t item, const double* values, size_t n, std::string* error) {
    if (n < 3) {
      *error = "face with " + std::to_string(n) + " vertices (at least 3 needed)";
      return false;
    }
    polygon.resize(n);
    for (size_t k = 0; k < n; ++k) {
      if (!(values[k] >= 0.0 && values[k] < vertex_count) || values[k] != std::floor(values[k])) {
        *error = "vertex index " + std::to_string(values[k]) + " out of range [0, " + std::to_string(vertex.count) + ")";
        return false;
      }
      polygon[k] = static_cast<int>(values[k]);
    }
    AddFan(polygon.data(), n, &mesh->triangles);
    triangle_item.resize(mesh->triangles.size(), item);
    return true;
  };
  PlyBodyReader reader(path, file, header);
  // Elements are stored in header order; read whichever comes first first.
  if (v < f) {
    status = reader.Read(static_cast<size_t>(v), vertex_columns);
    if (status.ok()) status = reader.Read(static_cast<size_t>(f), face_columns, list, sink);
  } else {
    status = reader.Read(static_cast<size_t>(f), face_columns, list, sink);
    if (status.ok()) status = reader.Read(static_cast<size_t>(v), vertex_columns);
  }
  if (status.ok()) status = reader.Finish();
  if (!status.ok()) return status;
  if (!face_ids.empty()) {
    mesh->triangle_face_id.resize(mesh->triangles.size());
    for (size_t t = 0; t < mesh->triangles.size(); ++t) {
      const double id = face_ids[triangle_item[t]];
      // A face id is a 1-based int; anything else (NaN, 2.5, 1e47) has no face to name.
      if (!(id >= 1.0 && id <= static_cast<double>(std::numeric_limits<int>::max())) || id != std::floor(id)) {
        std::string value;
        AppendDouble(&value, id);
        return Status::InvalidInput(path + ": line " + std::to_string(face.header_line) + ": face row " +
                                    std::to_string(triangle_item[t] + 1) + " has face_id " + value +
                                    ", not a positive integer");
      }
      mesh->triangle_face_id[t] = static_cast<int>(id);
    }
  }
  info->format = PlyFormatName(header.encoding);
  FinishIndexedMesh(path, mesh, info);
  return Status::Ok();
}

Status ReadObj(const std::string& path, std::string_view file, double mm, Mesh* mesh, MeshReadInfo* info) {
  if (const size_t at = FindBinaryByte(file); at != std::string_view::npos) {
    return ErrorAtByte(path, at, "binary data in a text OBJ file");
  }
  size_t pos = 0;
  std::vector<int> polygon;
  while (pos < file.size()) {
    const size_t line_start = pos;
    const std::string_view line = NextLine(file, &pos);
    size_t p = 0;
    const std::string_view keyword = NextToken(line, &p);
    auto fail = [&](const std::string& m) { return ErrorAtLine(path, file, line_start, m); };
    if (keyword == "v") {
      Eigen::Vector3d x;
      for (int c = 0; c < 3; ++c) {
        const std::string_view token = NextToken(line, &p);
        if (!ParseDoubleToken(token, &x[c])) {
          return fail("vertex coordinate " + std::to_string(c + 1) + ": expected a number, found " +
                      (token.empty() ? std::string("end of line") : "'" + std::string(token) + "'"));
        }
      }
      mesh->vertices.push_back(x * mm);
    } else if (keyword == "f") {
      polygon.clear();
      for (std::string_view token = NextToken(line, &p); !token.empty(); token = NextToken(line, &p)) {
        int64_t index = 0;
        if (!ParseInt64Token(token.substr(0, token.find('/')), &index) || index == 0) {
          return fail("face vertex '" + std::string(token) + "' is not a vertex index");
        }
        const int64_t count = static_cast<int64_t>(mesh->vertices.size());
        const int64_t resolved = index > 0 ? index - 1 : count + index;  // negative: relative to the end
        if (resolved < 0 || resolved >= count) {
          return fail("face vertex index " + std::to_string(index) + " out of range (" + std::to_string(count) +
                      " vertices defined so far)");
        }
        polygon.push_back(static_cast<int>(resolved));
      }
      if (polygon.size() < 3) return fail("face with " + std::to_string(polygon.size()) + " vertices (at least 3 needed)");
      AddFan(polygon.data(), polygon.size(), &mesh->triangles);
    }
    // Everything else (vt, vn, g, o, s, usemtl, mtllib, l, comments) carries no geometry we use.
  }
  if (mesh->triangles.empty()) return ErrorAtLine(path, file, file.size(), "OBJ file without any face ('f') line");
  info->format = "obj";
  FinishIndexedMesh(path, mesh, info);
  return Status::Ok();
}

}  // namespace cadinspect::mesh_io_internal
