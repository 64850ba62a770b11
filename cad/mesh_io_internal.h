#pragma once
// Internals shared by the mesh readers/writers (mesh_io.cpp STL, mesh_io_ply_obj.cpp PLY and
// OBJ, mesh_io_write.cpp). Not part of the cad interface: include cad/mesh_io.h instead.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

#include "cad/mesh_io.h"

namespace cadinspect::mesh_io_internal {

// Builds an indexed mesh from triangle soup (STL), welding bit-identical vertices.
class MeshBuilder {
 public:
  explicit MeshBuilder(Mesh* mesh) : mesh_(mesh) {}
  // Adds a triangle (mm); one with a non-finite coordinate is dropped and counted.
  void AddTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);
  size_t dropped() const { return dropped_; }

 private:
  using Key = std::array<uint64_t, 3>;
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  int Weld(const Eigen::Vector3d& p);

  Mesh* mesh_;
  std::unordered_map<Key, int, KeyHash> index_;
  size_t dropped_ = 0;
};

// Indexed formats (PLY, OBJ): removes non-finite vertices and the triangles using them
// (counted in info->dropped_non_finite), then FinishMesh.
void FinishIndexedMesh(const std::string& path, Mesh* mesh, MeshReadInfo* info);
// Counts degenerate triangles and logs drops.
void FinishMesh(const std::string& path, Mesh* mesh, MeshReadInfo* info);

Status ReadPlyMesh(const std::string& path, std::string_view file, double mm, Mesh* mesh, MeshReadInfo* info);
Status ReadObj(const std::string& path, std::string_view file, double mm, Mesh* mesh, MeshReadInfo* info);

}  // namespace cadinspect::mesh_io_internal
