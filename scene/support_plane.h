#pragma once
// Support-plane (table) detection by RANSAC (Fischler and Bolles, "Random sample consensus")
// on the search cloud, and the classification of every scan point against the plane found.
// A plane is a support only when its inliers span more than the CAD's bounding-box diagonal
// in both in-plane directions: no face of the part can, so the part's own faces are never
// taken for the table.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/voxel_grid.h"

namespace cadinspect {

struct SupportPlaneOptions {
  // Find and remove support planes.
  bool enabled = true;
  // Planes removed at most (a table, then a floor or a wall beside it), >= 1.
  int max_planes = 3;
  // A point within this many noise sigmas of the plane lies on it (the sigma of the plane's
  // own residuals once fitted; the scan's noise estimate for the search), > 0.
  double distance_sigmas = 3.0;
  // Points on the far side of the first plane (the support, seen past the table's edge: the
  // floor) go too. Later planes (walls, a large box's side) remove only the points on them
  // whose local normal agrees with theirs, so that a plane's infinite extension cannot cut
  // through the part.
  bool remove_behind = true;
  // RANSAC: stop when a better plane is this unlikely to have been missed, in (0, 1).
  double confidence = 0.999;
  // RANSAC: at most this many 3-point samples.
  int max_iterations = 2000;
  // Search-cloud normals more than this far from the plane's normal do not count as its
  // inliers (a wall crossing the table's line), degrees, in (0, 90].
  double max_normal_angle_deg = 30.0;
  // The inliers' span in both in-plane directions (2nd to 98th percentile) must exceed this
  // multiple of the CAD's bounding-box diagonal, > 0.
  double min_span_ratio = 1.0;
  // Seed of the samples.
  uint64_t seed = 1;
  bool Check(std::string* error) const;
};

struct SupportPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, towards the side the objects stand on
  double offset_mm = 0.0;                             // plane: normal . p = offset_mm
  double threshold_mm = 0.0;                          // |distance| below this: on the plane
  double residual_sigma_mm = 0.0;                     // robust sigma of the inliers' distances
  double span_mm[2] = {0.0, 0.0};                     // in-plane spans of the inliers, mm
  size_t search_inliers = 0;                          // search-cloud points on it
  bool support = false;             // the first plane: removes on-plane and (remove_behind) far-side points
  double min_normal_cos = 0.0;      // later planes: a point's local normal must be this close to theirs
  double SignedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) - offset_mm; }
};

// Finds up to options.max_planes support planes in cloud (noise sigma_mm of the scan, CAD
// diagonal cad_extent_mm); each found plane's search-cloud inliers are cleared from
// active (#V, non-zero = still in play) before the next search.
std::vector<SupportPlane> FindSupportPlanes(const SupportPlaneOptions& options, const VoxelCloud& cloud,
                                            double sigma_mm, double cad_extent_mm, std::vector<uint8_t>* active);

// True when the plane removes point p whose local (search-cloud) normal is n: within the
// threshold of the support plane or (remove_behind) beyond it; within the threshold of a later
// plane with n agreeing.
bool RemovedByPlane(const SupportPlane& plane, const Eigen::Vector3d& p, const Eigen::Vector3d& n, bool remove_behind);

}  // namespace cadinspect
