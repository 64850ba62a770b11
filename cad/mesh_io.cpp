#include "cad/mesh_io.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "cad/mesh_io_internal.h"
#include "common/atomic_file.h"
#include "common/file_read.h"
#include "common/text_parse.h"
#include "common/binary_scalars.h"
#include "common/logging.h"
#include "common/ply_format.h"

namespace cadinspect {
namespace mesh_io_internal {

size_t MeshBuilder::KeyHash::operator()(const Key& k) const {
  uint64_t h = 1469598103934665603ull;
  for (uint64_t v : k) h = (h ^ v) * 1099511628211ull ^ (v >> 29);
  return static_cast<size_t>(h);
}

int MeshBuilder::Weld(const Eigen::Vector3d& p) {
  // + 0.0 turns -0 into +0 so that both weld.
  const Key key = {std::bit_cast<uint64_t>(p.x() + 0.0), std::bit_cast<uint64_t>(p.y() + 0.0),
                   std::bit_cast<uint64_t>(p.z() + 0.0)};
  const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(mesh_->vertices.size()));
  if (inserted) mesh_->vertices.push_back(p);
  return it->second;
}

void MeshBuilder::AddTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  if (!a.allFinite() || !b.allFinite() || !c.allFinite()) {
    ++dropped_;
    return;
  }
  mesh_->triangles.emplace_back(Weld(a), Weld(b), Weld(c));
}

void FinishIndexedMesh(const std::string& path, Mesh* mesh, MeshReadInfo* info) {
  // Drop non-finite vertices and the triangles that use them; renumber the rest.
  std::vector<int> new_index(mesh->vertices.size(), -1);
  size_t kept = 0;
  for (size_t v = 0; v < mesh->vertices.size(); ++v) {
    if (!mesh->vertices[v].allFinite()) continue;
    new_index[v] = static_cast<int>(kept);
    mesh->vertices[kept] = mesh->vertices[v];
    if (!mesh->vertex_uv.empty()) mesh->vertex_uv[kept] = mesh->vertex_uv[v];
    ++kept;
  }
  if (kept != mesh->vertices.size()) {
    mesh->vertices.resize(kept);
    if (!mesh->vertex_uv.empty()) mesh->vertex_uv.resize(kept);
    size_t t_kept = 0;
    for (size_t t = 0; t < mesh->triangles.size(); ++t) {
      const Eigen::Vector3i& tri = mesh->triangles[t];
      const Eigen::Vector3i mapped(new_index[tri[0]], new_index[tri[1]], new_index[tri[2]]);
      if (mapped.minCoeff() < 0) continue;
      mesh->triangles[t_kept] = mapped;
      if (!mesh->triangle_face_id.empty()) mesh->triangle_face_id[t_kept] = mesh->triangle_face_id[t];
      ++t_kept;
    }
    info->dropped_non_finite += mesh->triangles.size() - t_kept;
    mesh->triangles.resize(t_kept);
    if (!mesh->triangle_face_id.empty()) mesh->triangle_face_id.resize(t_kept);
  }
  FinishMesh(path, mesh, info);
}

void FinishMesh(const std::string& path, Mesh* mesh, MeshReadInfo* info) {
  info->degenerate_triangles = 0;
  for (size_t t = 0; t < mesh->triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh->triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || mesh->TriangleArea(t) == 0.0) {
      ++info->degenerate_triangles;
    }
  }
  if (info->dropped_non_finite > 0) {
    CI_LOG(kWarning) << path << ": dropped " << info->dropped_non_finite << " triangles with NaN/Inf coordinates";
  }
}

}  // namespace mesh_io_internal

namespace {

using mesh_io_internal::MeshBuilder;

// The triangle count in bytes 80..83 of a binary STL (file.size() >= 84).
uint32_t StlTriangleCount(std::string_view file) {
  return static_cast<uint32_t>(LoadScalar(file.data() + 80, ScalarType::kUint32, !HostIsLittleEndian()));
}

Status ReadBinaryStl(const std::string& path, std::string_view file, double mm, Mesh* mesh, MeshReadInfo* info) {
  const uint32_t n = StlTriangleCount(file);
  MeshBuilder builder(mesh);
  mesh->triangles.reserve(n);
  mesh->vertices.reserve(n / 2 + 3);  // a closed mesh has about half as many vertices as triangles
  const bool swap = !HostIsLittleEndian();
  for (uint32_t t = 0; t < n; ++t) {
    const char* p = file.data() + 84 + 50 * static_cast<size_t>(t) + 12;  // skip the facet normal
    Eigen::Vector3d v[3];
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) v[k][c] = LoadScalar(p + 12 * k + 4 * c, ScalarType::kFloat32, swap) * mm;
    }
    builder.AddTriangle(v[0], v[1], v[2]);
  }
  info->format = "stl-binary";
  info->dropped_non_finite = builder.dropped();
  mesh_io_internal::FinishMesh(path, mesh, info);
  return Status::Ok();
}

Status ReadAsciiStl(const std::string& path, std::string_view file, double mm, Mesh* mesh, MeshReadInfo* info) {
  MeshBuilder builder(mesh);
  size_t pos = 0;
  auto fail = [&](size_t at, const std::string& m) { return ErrorAtLine(path, file, at, m); };
  auto expect = [&](std::string_view word) {
    const std::string_view t = NextToken(file, &pos);
    return t == word;
  };
  size_t facets = 0;
  bool in_solid = false;
  std::vector<Eigen::Vector3d> loop;
  while (true) {
    SkipWhitespace(file, &pos);
    const size_t at = pos;
    const std::string_view token = NextToken(file, &pos);
    if (token.empty()) break;
    if (token == "solid") {
      NextLine(file, &pos);  // the solid's name
      in_solid = true;
    } else if (token == "endsolid") {
      NextLine(file, &pos);
      in_solid = false;
    } else if (token == "facet" && in_solid) {
      if (!expect("normal")) return fail(at, "expected 'facet normal nx ny nz'");
      for (int k = 0; k < 3; ++k) NextToken(file, &pos);  // the facet normal: ignored
      const size_t loop_at = pos;
      if (!expect("outer") || !expect("loop")) return fail(loop_at, "expected 'outer loop'");
      loop.clear();
      while (true) {
        SkipWhitespace(file, &pos);
        const size_t vertex_at = pos;
        const std::string_view word = NextToken(file, &pos);
        if (word == "endloop") break;
        if (word != "vertex") return fail(vertex_at, "expected 'vertex' or 'endloop', found " + DescribeTokenAt(file, vertex_at));
        Eigen::Vector3d v;
        for (int c = 0; c < 3; ++c) {
          SkipBlanks(file, &pos);
          if (!ParseDouble(file, &pos, &v[c])) return fail(pos, "vertex coordinate: expected a number, found " + DescribeTokenAt(file, pos));
        }
        loop.push_back(v * mm);
      }
      if (loop.size() < 3) return fail(at, "facet with " + std::to_string(loop.size()) + " vertices (3 expected)");
      for (size_t k = 1; k + 1 < loop.size(); ++k) builder.AddTriangle(loop[0], loop[k], loop[k + 1]);
      SkipWhitespace(file, &pos);
      const size_t end_at = pos;
      if (!expect("endfacet")) return fail(end_at, "expected 'endfacet', found " + DescribeTokenAt(file, end_at));
      ++facets;
    } else {
      return fail(at, std::string(in_solid ? "expected 'facet' or 'endsolid'" : "expected 'solid'") + ", found " +
                          DescribeTokenAt(file, at));
    }
  }
  if (in_solid) {
    info->warnings.push_back("the ascii STL ends without 'endsolid' after " + std::to_string(facets) +
                             " facets: it may be truncated");
    CI_LOG(kWarning) << path << ": " << info->warnings.back();
  }
  if (facets == 0) return fail(file.size(), "ascii STL without any facet");
  info->format = "stl-ascii";
  info->dropped_non_finite = builder.dropped();
  mesh_io_internal::FinishMesh(path, mesh, info);
  return Status::Ok();
}

Status ReadStl(const std::string& path, std::string_view file, double mm, Mesh* mesh, MeshReadInfo* info) {
  if (IsBinaryStlSize(file, file.size())) return ReadBinaryStl(path, file, mm, mesh, info);
  size_t pos = 0;
  const bool says_solid = NextToken(file, &pos) == "solid";
  // Ascii only when it reads as text: a truncated binary STL often begins with "solid" too.
  const bool text = says_solid && file.find('\0', 0) == std::string_view::npos;
  if (text) return ReadAsciiStl(path, file, mm, mesh, info);
  if (file.size() < 84) {
    return ErrorAtByte(path, file.size(), "too short for a binary STL (" + std::to_string(file.size()) +
                                              " bytes, the header alone is 84) and not ascii STL");
  }
  const uint32_t n = StlTriangleCount(file);
  const uint64_t expected = 84 + 50 * static_cast<uint64_t>(n);
  return ErrorAtByte(path, 80, "binary STL header promises " + std::to_string(n) + " triangles (" +
                                   std::to_string(expected) + " bytes) but the file has " + std::to_string(file.size()) +
                                   " bytes" + (expected > file.size() ? " (truncated)" : ""));
}


}  // namespace

bool IsBinaryStlSize(std::string_view head, size_t file_size) {
  return head.size() >= 84 && 84 + 50 * static_cast<uint64_t>(StlTriangleCount(head)) == file_size;
}

const char* ToString(MeshFormat format) {
  switch (format) {
    case MeshFormat::kStlBinary: return "stl-binary";
    case MeshFormat::kStlAscii: return "stl-ascii";
    case MeshFormat::kPlyBinary: return "ply-binary";
    case MeshFormat::kPlyAscii: return "ply-ascii";
    case MeshFormat::kObj: return "obj";
  }
  return "obj";
}

bool FromString(const std::string& text, MeshFormat* format) {
  for (MeshFormat f : {MeshFormat::kStlBinary, MeshFormat::kStlAscii, MeshFormat::kPlyBinary,
                       MeshFormat::kPlyAscii, MeshFormat::kObj}) {
    if (text == ToString(f)) {
      *format = f;
      return true;
    }
  }
  return false;
}

Status ReadMesh(const std::string& path, const MeshReadOptions& options, Mesh* mesh, MeshReadInfo* info) {
  MeshReadInfo local_info;
  if (!info) info = &local_info;
  *info = MeshReadInfo();
  *mesh = Mesh();
  MappedFile mapped;
  Status status = MapFile(path, &mapped);
  if (!status.ok()) return status;
  info->bytes = mapped.size();
  const std::string_view file = mapped.view();
  const double mm = MillimetresPer(options.units);
  std::string ext = LowerExtension(path);
  if (ext != "stl" && ext != "ply" && ext != "obj") {  // detect from the content
    size_t pos = 0;
    const std::string_view first = NextToken(file, &pos);
    ext = StartsWith(file, "ply\n") || StartsWith(file, "ply\r\n") ? "ply"
          : first == "v" || first == "f" || first == "o" || first == "g" || first == "mtllib" || (!first.empty() && first[0] == '#') ? "obj"
                                                                                                                    : "stl";
  }
  if (ext == "stl") status = ReadStl(path, file, mm, mesh, info);
  else if (ext == "ply") status = mesh_io_internal::ReadPlyMesh(path, file, mm, mesh, info);
  else status = mesh_io_internal::ReadObj(path, file, mm, mesh, info);
  if (!status.ok()) {
    *mesh = Mesh();
    return status;
  }
  if (mesh->triangles.empty()) {
    *mesh = Mesh();
    return Status::InvalidInput(path + ": no triangles with finite coordinates");
  }
  return Status::Ok();
}

}  // namespace cadinspect
