#pragma once
// Statistical and radius outlier removal on the full-resolution points (the filters of
// Rusu et al., "Towards 3D point cloud based object maps for household environments", with
// robust statistics): a point is an outlier when its mean distance to its k nearest
// neighbours lies far above the scan's typical mean distance (statistical), or when fewer
// than a minimum of neighbours lie within a radius (radius).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace cadinspect {

struct StatisticalOutlierOptions {
  bool enabled = false;
  // Neighbours whose mean distance is taken, >= 1.
  int neighbours = 8;
  // Outlier: mean distance > median + this many robust sigmas (1.4826 MAD) of all points'
  // mean distances, > 0.
  double sigmas = 3.0;
  bool Check(std::string* error) const;
};

struct RadiusOutlierOptions {
  bool enabled = false;
  // Search radius in units of the scan's point spacing (scene/noise_estimate.h), > 0.
  double radius_spacings = 3.0;
  // Outlier: fewer than this many other points within the radius, >= 1.
  int min_neighbours = 3;
  bool Check(std::string* error) const;
};

// Marks in *outlier (#P, set to 1; others untouched) the points among active (#P, non-zero)
// that each filter finds. Returns the count marked.
size_t MarkStatisticalOutliers(const StatisticalOutlierOptions& options, const std::vector<Eigen::Vector3d>& points,
                               const std::vector<uint8_t>& active, std::vector<uint8_t>* outlier);
size_t MarkRadiusOutliers(const RadiusOutlierOptions& options, double spacing_mm,
                          const std::vector<Eigen::Vector3d>& points, const std::vector<uint8_t>& active,
                          std::vector<uint8_t>* outlier);

}  // namespace cadinspect
