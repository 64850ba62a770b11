#include "cad/mesh.h"

namespace cadinspect {

Eigen::AlignedBox3d Mesh::BoundingBox() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Eigen::Vector3d Mesh::TriangleNormal(size_t t) const {
  const Eigen::Vector3i& tri = triangles[t];
  const Eigen::Vector3d n =
      (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]);
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

double Mesh::TriangleArea(size_t t) const {
  const Eigen::Vector3i& tri = triangles[t];
  return 0.5 * (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]).norm();
}

}  // namespace cadinspect
