#pragma once
// Triangle mesh with a CAD face id per triangle: an STL/PLY/OBJ file or a CAD tessellation.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace cadinspect {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;   // #V, mm
  std::vector<Eigen::Vector3i> triangles;  // #T vertex indices, counter-clockwise seen from outside
  std::vector<int> triangle_face_id;       // #T, 1-based CadModel face id; empty until faces exist
  std::vector<Eigen::Vector2d> vertex_uv;  // #V (u, v) on the face of the vertex's triangles, or empty

  size_t num_triangles() const { return triangles.size(); }
  Eigen::AlignedBox3d BoundingBox() const;
  // Unit normal of triangle t from its winding (zero vector for a degenerate triangle).
  Eigen::Vector3d TriangleNormal(size_t t) const;
  double TriangleArea(size_t t) const;
};

}  // namespace cadinspect
