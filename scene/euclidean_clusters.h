#pragma once
// Euclidean clustering of the search cloud (connected components of points closer than a
// tolerance, Rusu 2009 §6.2), ranked by how well each cluster's extent matches the CAD's.
// A cluster far smaller than the part cannot hold a view of it and is left out; larger
// ones stay (the part merged with the clamps that hold it is larger than the part).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/voxel_grid.h"

namespace cadinspect {

struct ClusterOptions {
  bool enabled = true;
  // Points closer than this many voxel edges are connected, >= 1.8 (so that points of face-,
  // edge- and corner-adjacent voxels always are).
  double tolerance_voxels = 2.0;
  // A cluster whose extent is below this fraction of the CAD's bounding-box diagonal is left
  // out, in [0, 1).
  double min_extent_ratio = 0.2;
  bool Check(std::string* error) const;
};

struct SceneCluster {
  std::vector<uint32_t> voxels;  // search-cloud indices
  size_t points = 0;             // full-resolution points in its voxels
  // Diagonal of the box around its voxels along their principal axes, mm (a voxel added).
  double extent_mm = 0.0;
  double extent_ratio = 0.0;     // extent_mm / the CAD's diagonal
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  bool kept = false;             // extent_ratio >= min_extent_ratio
};

// Clusters of the active search-cloud points (active: #V, non-zero = in play), kept ones
// first, each group ordered by |log extent_ratio| (best match first).
std::vector<SceneCluster> FindClusters(const ClusterOptions& options, const VoxelCloud& cloud,
                                       const std::vector<uint8_t>& active, double cad_extent_mm);

}  // namespace cadinspect
