#pragma once
// k-nearest-neighbour and radius queries on the scene stage's point sets (a nanoflann k-d
// tree over float coordinates). A small interface of its own: the project's PointIndex lives
// in segmentation/, above this module; once it moves below, this gives way to it.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace cadinspect {

class PointIndex {
 public:
  // Indexes the finite points (NaN/Inf points are left out and never returned).
  explicit PointIndex(const std::vector<Eigen::Vector3d>& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Indices (into the input vector) of the k nearest finite points to query, nearest first,
  // and their squared distances (mm^2); a point coinciding with query is included. Returns
  // the count (< k only when fewer finite points are indexed); both vectors are resized to it.
  size_t Nearest(const Eigen::Vector3d& query, size_t k, std::vector<uint32_t>* indices,
                 std::vector<float>* sq_distances) const;
  // Indices of the finite points within radius_mm of query, nearest first, at most max_count
  // (the nearest ones).
  size_t WithinRadius(const Eigen::Vector3d& query, double radius_mm, size_t max_count,
                      std::vector<uint32_t>* indices) const;
  size_t size() const;  // finite points indexed

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cadinspect
