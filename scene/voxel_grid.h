#pragma once
// Voxel-grid downsampling for the search stages (support plane, clustering, global
// registration), never for measuring: one point per occupied voxel at the centroid of the
// points in it, with a unit normal from the principal axes of the points in the 3 x 3 x 3
// voxels around it (a neighbourhood about three voxels wide, whatever the scan's density).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

namespace cadinspect {

struct VoxelCloud {
  double voxel_mm = 0.0;                 // edge of a voxel
  std::vector<Eigen::Vector3d> points;   // #V centroids, mm
  std::vector<Eigen::Vector3d> normals;  // #V unit normals, sign arbitrary (see OrientNormals)
  // #V: smallest eigenvalue of the neighbourhood's covariance over their sum (0: a plane,
  // 1/3: isotropic scatter).
  std::vector<float> surface_variation;
  std::vector<uint32_t> counts;          // #V input points per voxel
  // #P (input size): the voxel of each input point, kNoVoxel for points left out.
  std::vector<uint32_t> voxel_of_point;
  static constexpr uint32_t kNoVoxel = std::numeric_limits<uint32_t>::max();
  size_t size() const { return points.size(); }
};

// Downsamples the points whose use[i] is non-zero (use empty: every finite point) on a grid of
// voxel_mm (> 0). Deterministic; parallel.
VoxelCloud VoxelDownsample(const std::vector<Eigen::Vector3d>& points, const std::vector<uint8_t>& use,
                           double voxel_mm);

// Flips each normal to face its viewpoint: viewpoints has one entry (all points) or #V.
void OrientNormals(const std::vector<Eigen::Vector3d>& viewpoints, VoxelCloud* cloud);

}  // namespace cadinspect
