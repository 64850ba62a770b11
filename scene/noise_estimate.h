#pragma once
// The scan's own noise and point spacing, from its local geometry alone (no CAD, no pose):
// the thresholds of the scene stage and of registration's reliability follow from them.
//
// sigma: at sample points, a quadric height field h = a u^2 + b uv + c v^2 + d u + e v + f
// is fitted by least squares to the k nearest neighbours in the frame of their principal
// axes; the residual variance RSS / (k - 6) estimates the noise along the surface normal
// plus whatever the quadric cannot follow (edges, spikes). The median over the samples,
// divided by the median of chi^2_nu / nu (nu = k - 6), is the noise variance of the smooth
// majority: edges and outliers sit in the upper half.
// When the noise is not below a sixth of the neighbourhood's radius (noise near the point spacing:
// the neighbourhood is a slab thicker than it is wide), k grows fourfold, up to 16x.
// spacing: sqrt of the scan area per point, from the radius r the k + 1 points cover in their
// tangent plane (area per point = pi r^2 / (k + 1)), median over the samples; for a regular
// grid this is about the pitch.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace cadinspect {

struct NoiseEstimateOptions {
  // Points whose neighbourhoods are fitted (a seeded random sample of the finite points).
  int sample_size = 2000;
  // Neighbours per fit, >= 10 (the quadric has 6 unknowns).
  int neighbours = 16;
  // The neighbour search runs on at most this many points (a random subset; the spacing is
  // corrected for the subset's lower density, the fits then span a larger neighbourhood).
  int max_index_points = 200000;
  // Seed of the random samples.
  uint64_t seed = 1;
  bool Check(std::string* error) const;
};

struct NoiseEstimate {
  bool ok = false;          // enough fits to estimate (false: too few finite points)
  double sigma_mm = 0.0;    // 1-sigma noise along the surface normal, mm
  double spacing_mm = 0.0;  // sqrt of the scan area per point, mm
  int fits = 0;             // neighbourhood fits the medians were taken over
  std::string message;      // why not ok, or a one-line summary
};

// points: the scan points (non-finite ones are skipped), mm.
NoiseEstimate EstimateScanNoise(const NoiseEstimateOptions& options, const std::vector<Eigen::Vector3d>& points);

}  // namespace cadinspect
