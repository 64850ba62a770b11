#include "registration/surface_model.h"

#include <algorithm>
#include <cmath>

#include "cad/cad_model.h"
#include "cad/closest_point.h"
#include "common/rng.h"

namespace cadinspect {

std::vector<Eigen::Vector3d> SampleMeshSurface(const Mesh& mesh, size_t count, uint64_t seed,
                                               std::vector<size_t>* triangles) {
  std::vector<double> cumulative(mesh.num_triangles());
  double total = 0.0;
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    total += mesh.TriangleArea(t);
    cumulative[t] = total;
  }
  std::vector<Eigen::Vector3d> out;
  if (!(total > 0.0)) return out;
  Rng rng(seed);
  out.reserve(count);
  if (triangles) triangles->clear();
  for (size_t k = 0; k < count; ++k) {
    const double a = rng.Uniform() * total;
    const size_t t = std::min(mesh.num_triangles() - 1,
                              static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), a) -
                                                  cumulative.begin()));
    double u = rng.Uniform(), v = rng.Uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d& p0 = mesh.vertices[static_cast<size_t>(tri(0))];
    out.push_back(p0 + u * (mesh.vertices[static_cast<size_t>(tri(1))] - p0) +
                  v * (mesh.vertices[static_cast<size_t>(tri(2))] - p0));
    if (triangles) triangles->push_back(t);
  }
  return out;
}

namespace {

class MeshSurface : public SurfaceModel {
 public:
  explicit MeshSurface(const MeshIndex& index) : index_(index) {
    const Mesh& mesh = index.mesh();
    normals_.resize(mesh.num_triangles());
    for (size_t t = 0; t < mesh.num_triangles(); ++t) normals_[t] = mesh.TriangleNormal(t);
    for (int id : mesh.triangle_face_id) num_faces_ = std::max(num_faces_, id);
  }
  void Closest(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
               std::vector<SurfacePoint>* out) const override {
    std::vector<ClosestPointHit> hits;
    index_.ClosestBatch(points, max_distance_mm, &hits);
    out->assign(points.size(), SurfacePoint{});
    for (size_t i = 0; i < points.size(); ++i) {
      const ClosestPointHit& h = hits[i];
      if (!h.found()) continue;
      (*out)[i] = {h.point, normals_[static_cast<size_t>(h.triangle)], h.distance, true, false, h.face_id};
    }
  }
  Eigen::AlignedBox3d BoundingBox() const override { return index_.mesh().BoundingBox(); }
  std::vector<Eigen::Vector3d> SamplePoints(size_t count, uint64_t seed) const override {
    return SampleMeshSurface(index_.mesh(), count, seed);
  }
  int NumFaces() const override { return num_faces_; }

 private:
  const MeshIndex& index_;
  int num_faces_ = 0;
  std::vector<Eigen::Vector3d> normals_;
};

}  // namespace

std::unique_ptr<SurfaceModel> MakeMeshSurface(const MeshIndex& index) {
  return std::make_unique<MeshSurface>(index);
}

}  // namespace cadinspect
