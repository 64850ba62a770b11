#pragma once
// Scan: the measured point cloud of a part, in mm, in the sensor (scan) frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "common/rigid_transform.h"

namespace cadinspect {

struct Scan {
  std::vector<Eigen::Vector3d> points;          // #P, mm
  std::vector<Eigen::Vector3d> normals;         // #P unit vectors, or empty
  std::vector<float> intensity;                 // #P, or empty
  std::vector<Eigen::Vector3d> sensor_origins;  // #P sensor position per point (mm), or empty
  // Organised range image: rows * cols == #P, row-major; invalid cells hold NaN points.
  // 0 x 0 for an unorganised cloud (NaN points are then never present).
  int rows = 0;
  int cols = 0;
  // Extra per-point properties kept from the file (PLY properties, CSV columns), #P each.
  std::map<std::string, std::vector<double>> extra;

  size_t size() const { return points.size(); }
  bool organised() const { return rows > 0 && cols > 0; }
  Eigen::AlignedBox3d BoundingBox() const;  // over finite points
};

// The scan with points, normals and sensor origins mapped by target_from_scan (non-finite
// points stay as they are); every other field copied.
Scan TransformScan(const Scan& scan, const RigidTransform& target_from_scan);

}  // namespace cadinspect
