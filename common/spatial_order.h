#pragma once
// Morton (Z-curve) order of a point set: the order in which batch queries run.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace cadinspect {

// Indices of points in Morton (Z-curve) order of their position in the points' bounding box
// (non-finite points last): batch queries run in this order so that consecutive queries touch
// the same part of the acceleration structure and surfaces (cache locality).
std::vector<uint32_t> SpatialOrder(const std::vector<Eigen::Vector3d>& points);

}  // namespace cadinspect
