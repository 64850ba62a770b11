#include "registration/outside_surface.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "cad/closest_point.h"
#include "registration/surface_model.h"
#include "scene/voxel_grid.h"

namespace cadinspect {
namespace {

// Samples per step_mm voxel of surface, and the cap on all samples.
constexpr double kSamplesPerVoxel = 16.0;
constexpr size_t kMaxSamples = 400000;

// Directions around n: n itself and four at 60 degrees from it.
std::vector<Eigen::Vector3d> Fan(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = (std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(n).normalized();
  const Eigen::Vector3d b = n.cross(a);
  const double c = 0.5, s = std::sqrt(3.0) / 2.0;
  return {n, c * n + s * a, c * n - s * a, c * n + s * b, c * n - s * b};
}

}  // namespace

OrientedPoints SampleOutsideSurface(const MeshIndex& index, double step_mm, uint64_t seed) {
  OrientedPoints out;
  const Mesh& mesh = index.mesh();
  double area = 0.0;
  for (size_t t = 0; t < mesh.num_triangles(); ++t) area += mesh.TriangleArea(t);
  if (!(area > 0.0) || !(step_mm > 0.0)) return out;
  const size_t count = std::min(kMaxSamples, static_cast<size_t>(std::ceil(kSamplesPerVoxel * area / (step_mm * step_mm))));
  std::vector<size_t> triangles;
  const std::vector<Eigen::Vector3d> pts = SampleMeshSurface(mesh, count, seed, &triangles);
  std::vector<Eigen::Vector3d> nrm(pts.size());
  for (size_t k = 0; k < pts.size(); ++k) nrm[k] = mesh.TriangleNormal(triangles[k]);
  // Which sides see out: a fan of rays from just off the surface, one escaping is enough.
  const double lift = 1e-4 * mesh.BoundingBox().diagonal().norm();
  std::vector<uint8_t> side(count, 0);  // bit 0: +n side, bit 1: -n side
  tbb::parallel_for(size_t{0}, count, [&](size_t k) {
    if (nrm[k].squaredNorm() < 0.5) return;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d n = s == 0 ? nrm[k] : Eigen::Vector3d(-nrm[k]);
      for (const Eigen::Vector3d& d : Fan(n)) {
        if (!index.Intersect(pts[k] + lift * n, d).found()) {
          side[k] |= static_cast<uint8_t>(1 << s);
          break;
        }
      }
    }
  });
  // Oriented copies (one per visible side), voxel-averaged per normal direction (the six
  // half-axes) so that the two faces of a sheet thinner than a voxel stay apart.
  std::vector<Eigen::Vector3d> opts, onrm;
  std::vector<uint8_t> bin;
  for (size_t k = 0; k < count; ++k) {
    for (int s = 0; s < 2; ++s) {
      if (!((side[k] >> s) & 1)) continue;
      const Eigen::Vector3d n = s == 0 ? nrm[k] : Eigen::Vector3d(-nrm[k]);
      Eigen::Index axis = 0;
      n.cwiseAbs().maxCoeff(&axis);
      opts.push_back(pts[k]);
      onrm.push_back(n);
      bin.push_back(static_cast<uint8_t>(2 * axis + (n[axis] < 0.0 ? 1 : 0)));
    }
  }
  for (uint8_t b = 0; b < 6; ++b) {
    std::vector<uint8_t> use(opts.size());
    for (size_t k = 0; k < opts.size(); ++k) use[k] = bin[k] == b;
    const VoxelCloud grid = VoxelDownsample(opts, use, step_mm);
    std::vector<Eigen::Vector3d> mean(grid.size(), Eigen::Vector3d::Zero());
    for (size_t k = 0; k < opts.size(); ++k) {
      const uint32_t v = grid.voxel_of_point[k];
      if (v != VoxelCloud::kNoVoxel) mean[v] += onrm[k];
    }
    for (size_t v = 0; v < grid.size(); ++v) {
      if (!(mean[v].norm() > 1e-9)) continue;
      out.points.push_back(grid.points[v]);
      out.normals.push_back(mean[v].normalized());
    }
  }
  return out;
}

}  // namespace cadinspect
