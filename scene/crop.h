#pragma once
// Crop regions: keep the points inside a box, sphere or cylinder given in the scan frame, or
// in the CAD frame (applied once a pose is known: an initial pose, or the global
// registration's).

#include <Eigen/Core>
#include <string>

#include "common/rigid_transform.h"

namespace cadinspect {

enum class CropShape { kNone, kBox, kSphere, kCylinder };
const char* ToString(CropShape shape);  // "none", "box", "sphere", "cylinder"
bool FromString(const std::string& text, CropShape* shape);

enum class CropFrame { kScan, kCad };
const char* ToString(CropFrame frame);  // "scan", "cad"
bool FromString(const std::string& text, CropFrame* frame);

struct CropOptions {
  CropShape shape = CropShape::kNone;
  // The frame the region is given in.
  CropFrame frame = CropFrame::kScan;
  // Box: opposite corners, mm (min <= max per axis).
  Eigen::Vector3d min_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_mm = Eigen::Vector3d::Zero();
  // Sphere: centre and radius; cylinder: centre of its axis segment, radius, and the axis
  // (any length: normalised), with length_mm the segment's length (0: unbounded), mm.
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();
  double radius_mm = 0.0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double length_mm = 0.0;
  bool Check(std::string* error) const;
};

// True when p (in the region's frame) lies inside the region (always for kNone).
bool InsideCrop(const CropOptions& crop, const Eigen::Vector3d& p);

// A one-line description: "box [x0, y0, z0]..[x1, y1, z1] mm in the scan frame".
std::string Describe(const CropOptions& crop);

}  // namespace cadinspect
