#include "scene/euclidean_clusters.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/knn_index.h"

namespace cadinspect {

bool ClusterOptions::Check(std::string* error) const {
  if (!(tolerance_voxels >= 1.8)) {
    if (error) *error = "ClusterOptions::tolerance_voxels = " + std::to_string(tolerance_voxels) + ", must be >= 1.8";
    return false;
  }
  if (!(min_extent_ratio >= 0.0 && min_extent_ratio < 1.0)) {
    if (error) *error = "ClusterOptions::min_extent_ratio = " + std::to_string(min_extent_ratio) + ", must be in [0, 1)";
    return false;
  }
  return true;
}

std::vector<SceneCluster> FindClusters(const ClusterOptions& o, const VoxelCloud& cloud, const std::vector<uint8_t>& active,
                                       double cad_extent_mm) {
  std::vector<uint32_t> live;
  std::vector<Eigen::Vector3d> pts;
  for (size_t v = 0; v < cloud.size(); ++v) {
    if (!active[v]) continue;
    live.push_back(static_cast<uint32_t>(v));
    pts.push_back(cloud.points[v]);
  }
  std::vector<SceneCluster> clusters;
  if (live.empty()) return clusters;
  const KnnIndex knn(pts);
  const double tolerance = o.tolerance_voxels * cloud.voxel_mm;
  std::vector<int> label(pts.size(), -1);
  std::vector<uint32_t> near, stack;
  for (size_t seed = 0; seed < pts.size(); ++seed) {
    if (label[seed] >= 0) continue;
    const int id = static_cast<int>(clusters.size());
    clusters.emplace_back();
    SceneCluster& c = clusters.back();
    label[seed] = id;
    stack.assign(1, static_cast<uint32_t>(seed));
    while (!stack.empty()) {
      const uint32_t j = stack.back();
      stack.pop_back();
      c.voxels.push_back(live[j]);
      knn.WithinRadius(pts[j], tolerance, pts.size(), &near);
      for (uint32_t m : near) {
        if (label[m] < 0) {
          label[m] = id;
          stack.push_back(m);
        }
      }
    }
  }
  for (SceneCluster& c : clusters) {
    std::sort(c.voxels.begin(), c.voxels.end());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (uint32_t v : c.voxels) {
      mean += cloud.points[v];
      c.points += cloud.counts[v];
    }
    mean /= static_cast<double>(c.voxels.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (uint32_t v : c.voxels) cov += (cloud.points[v] - mean) * (cloud.points[v] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::AlignedBox3d box;
    for (uint32_t v : c.voxels) box.extend(eig.eigenvectors().transpose() * (cloud.points[v] - mean));
    c.centroid = mean;
    c.extent_mm = (box.sizes().array() + cloud.voxel_mm).matrix().norm();
    c.extent_ratio = cad_extent_mm > 0.0 ? c.extent_mm / cad_extent_mm : 0.0;
    c.kept = !o.enabled || c.extent_ratio >= o.min_extent_ratio;
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const SceneCluster& a, const SceneCluster& b) {
    if (a.kept != b.kept) return a.kept;
    return std::abs(std::log(std::max(a.extent_ratio, 1e-9))) < std::abs(std::log(std::max(b.extent_ratio, 1e-9)));
  });
  return clusters;
}

}  // namespace cadinspect
