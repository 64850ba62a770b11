// Mesh writers: STL binary/ascii, PLY binary/ascii, OBJ; all atomic.
#include <cstring>

#include "cad/mesh_io.h"
#include "common/atomic_file.h"
#include "common/binary_scalars.h"
#include "common/number_format.h"
#include "common/ply_format.h"

namespace cadinspect {
namespace {

Status CheckMeshForWriting(const std::string& path, const Mesh& mesh) {
  const int nv = static_cast<int>(mesh.vertices.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if (tri.minCoeff() < 0 || tri.maxCoeff() >= nv) {
      return Status::InvalidArgument(path + ": cannot write mesh: triangle " + std::to_string(t) +
                                     " has a vertex index outside [0, " + std::to_string(nv) + ")");
    }
  }
  if (!mesh.triangle_face_id.empty() && mesh.triangle_face_id.size() != mesh.triangles.size()) {
    return Status::InvalidArgument(path + ": cannot write mesh: " + std::to_string(mesh.triangle_face_id.size()) +
                                   " face ids for " + std::to_string(mesh.triangles.size()) + " triangles");
  }
  if (!mesh.vertex_uv.empty() && mesh.vertex_uv.size() != mesh.vertices.size()) {
    return Status::InvalidArgument(path + ": cannot write mesh: " + std::to_string(mesh.vertex_uv.size()) +
                                   " uv pairs for " + std::to_string(mesh.vertices.size()) + " vertices");
  }
  return Status::Ok();
}

void AppendVector(std::string* out, const Eigen::Vector3d& v) {
  for (int c = 0; c < 3; ++c) {
    out->push_back(' ');
    AppendDouble(out, v[c]);
  }
}

Status WriteStl(const std::string& path, const Mesh& mesh, bool binary) {
  AtomicFile out(path, binary);
  if (!out.is_open()) return Status::InvalidInput(path + ": cannot create file");
  std::string buffer;
  if (binary) {
    // The header must not begin with "solid": some readers take that for ascii.
    char header[80] = {};
    std::snprintf(header, sizeof(header), "binary STL written by cadinspect, mm");
    buffer.append(header, 80);
    char count[4];
    StoreScalar(count, ScalarType::kUint32, static_cast<double>(mesh.triangles.size()), !HostIsLittleEndian());
    buffer.append(count, 4);
    const bool swap = !HostIsLittleEndian();
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      char record[50] = {};
      const Eigen::Vector3d n = mesh.TriangleNormal(t);
      for (int c = 0; c < 3; ++c) StoreScalar(record + 4 * c, ScalarType::kFloat32, n[c], swap);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& v = mesh.vertices[static_cast<size_t>(mesh.triangles[t][k])];
        for (int c = 0; c < 3; ++c) StoreScalar(record + 12 + 12 * k + 4 * c, ScalarType::kFloat32, v[c], swap);
      }
      buffer.append(record, 50);
    }
  } else {
    buffer = "solid cadinspect\n";
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      buffer += "  facet normal";
      AppendVector(&buffer, mesh.TriangleNormal(t));
      buffer += "\n    outer loop\n";
      for (int k = 0; k < 3; ++k) {
        buffer += "      vertex";
        AppendVector(&buffer, mesh.vertices[static_cast<size_t>(mesh.triangles[t][k])]);
        buffer += "\n";
      }
      buffer += "    endloop\n  endfacet\n";
    }
    buffer += "endsolid cadinspect\n";
  }
  out.stream().write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  return out.Commit();
}

Status WritePlyMesh(const std::string& path, const Mesh& mesh, bool binary) {
  PlyHeader header;
  header.encoding = binary ? PlyEncoding::kBinaryLittleEndian : PlyEncoding::kAscii;
  header.comments.push_back("written by cadinspect; coordinates in mm");
  PlyElement vertex{"vertex", mesh.vertices.size(), {}, 0};
  for (const char* name : {"x", "y", "z"}) vertex.properties.push_back({name, ScalarType::kFloat64, false, ScalarType::kUint8});
  const bool uv = !mesh.vertex_uv.empty();
  if (uv) {
    for (const char* name : {"u", "v"}) vertex.properties.push_back({name, ScalarType::kFloat64, false, ScalarType::kUint8});
  }
  PlyElement face{"face", mesh.triangles.size(), {{"vertex_indices", ScalarType::kInt32, true, ScalarType::kUint8}}, 0};
  const bool ids = !mesh.triangle_face_id.empty();
  if (ids) face.properties.push_back({"face_id", ScalarType::kInt32, false, ScalarType::kUint8});
  header.elements = {vertex, face};
  std::string buffer = FormatPlyHeader(header);
  const bool swap = !HostIsLittleEndian();
  char scalar[8];
  auto put = [&](ScalarType type, double value) {
    if (binary) {
      StoreScalar(scalar, type, value, swap);
      buffer.append(scalar, ScalarSize(type));
    } else {
      if (buffer.back() != '\n') buffer.push_back(' ');
      AppendDouble(&buffer, value);
    }
  };
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) put(ScalarType::kFloat64, mesh.vertices[i][c]);
    if (uv) {
      for (int c = 0; c < 2; ++c) put(ScalarType::kFloat64, mesh.vertex_uv[i][c]);
    }
    if (!binary) buffer.push_back('\n');
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    put(ScalarType::kUint8, 3);
    for (int k = 0; k < 3; ++k) put(ScalarType::kInt32, mesh.triangles[t][k]);
    if (ids) put(ScalarType::kInt32, mesh.triangle_face_id[t]);
    if (!binary) buffer.push_back('\n');
  }
  AtomicFile out(path, binary);
  if (!out.is_open()) return Status::InvalidInput(path + ": cannot create file");
  out.stream().write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  return out.Commit();
}

Status WriteObj(const std::string& path, const Mesh& mesh) {
  std::string buffer = "# written by cadinspect; coordinates in mm\n";
  for (const Eigen::Vector3d& v : mesh.vertices) {
    buffer += "v";
    AppendVector(&buffer, v);
    buffer += "\n";
  }
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    buffer += "f " + std::to_string(tri[0] + 1) + " " + std::to_string(tri[1] + 1) + " " + std::to_string(tri[2] + 1) + "\n";
  }
  return WriteFileAtomically(path, buffer);
}

}  // namespace

Status WriteMesh(const std::string& path, const Mesh& mesh, MeshFormat format) {
  Status status = CheckMeshForWriting(path, mesh);
  if (!status.ok()) return status;
  switch (format) {
    case MeshFormat::kStlBinary: return WriteStl(path, mesh, true);
    case MeshFormat::kStlAscii: return WriteStl(path, mesh, false);
    case MeshFormat::kPlyBinary: return WritePlyMesh(path, mesh, true);
    case MeshFormat::kPlyAscii: return WritePlyMesh(path, mesh, false);
    case MeshFormat::kObj: return WriteObj(path, mesh);
  }
  return Status::InvalidArgument(path + ": unknown mesh format");
}

}  // namespace cadinspect
