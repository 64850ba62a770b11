#pragma once
// k-nearest-neighbour and radius queries on a point cloud (nanoflann kd-tree; chosen over
// FLANN by bench/bench_segmentation.cpp: see bench/README.md).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace cadinspect {

class KnnIndex {
 public:
  // Builds a kd-tree over the finite points (NaN/Inf points are left out and never returned).
  // Coordinates are stored as float: neighbour selection, not geometry, depends on them
  // (float resolves 0.1 um at 1 m from the origin).
  explicit KnnIndex(const std::vector<Eigen::Vector3d>& points);
  // The same index, given SpatialOrder(points) (common/spatial_order.h) already computed.
  KnnIndex(const std::vector<Eigen::Vector3d>& points, const std::vector<uint32_t>& spatial_order);
  ~KnnIndex();
  KnnIndex(const KnnIndex&) = delete;
  KnnIndex& operator=(const KnnIndex&) = delete;

  // Indices (into the input vector) of the k nearest finite points to query, nearest first,
  // and their squared distances (mm^2); a point coinciding with query is included. Returns
  // the count (< k only when the cloud holds fewer finite points). indices/sq_distances are
  // resized to the count.
  // upper_bound_mm: when finite, a distance within which at least k finite points are known
  // to lie (e.g. the previous query's k-th distance plus the step to this query): the search
  // prunes by it from the start. The answer is the same.
  size_t Nearest(const Eigen::Vector3d& query, size_t k, std::vector<uint32_t>* indices,
                 std::vector<float>* sq_distances,
                 double upper_bound_mm = std::numeric_limits<double>::infinity()) const;
  // Indices of the finite points within radius_mm of query, nearest first, at most
  // max_count (the nearest ones).
  size_t WithinRadius(const Eigen::Vector3d& query, double radius_mm, size_t max_count,
                      std::vector<uint32_t>* indices) const;

  size_t size() const;  // finite points indexed

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Neighbours of cell (row, col) of an organised rows x cols grid (row-major, NaN = invalid):
// the finite cells of the window x window block centred on it, the cell itself first.
// A cell whose 3D distance per grid ring (Chebyshev distance in cells) exceeds jump_factor
// times the window's median of that ratio is dropped (depth discontinuities, occlusion edges).
void GridNeighbours(const std::vector<Eigen::Vector3d>& points, int rows, int cols, int row,
                    int col, int window, double jump_factor, std::vector<uint32_t>* indices);

}  // namespace cadinspect
