#include "scene/crop.h"

#include <cmath>
#include <sstream>

namespace cadinspect {

const char* ToString(CropShape shape) {
  switch (shape) {
    case CropShape::kNone: return "none";
    case CropShape::kBox: return "box";
    case CropShape::kSphere: return "sphere";
    case CropShape::kCylinder: return "cylinder";
  }
  return "none";
}

bool FromString(const std::string& text, CropShape* shape) {
  for (CropShape s : {CropShape::kNone, CropShape::kBox, CropShape::kSphere, CropShape::kCylinder}) {
    if (text == ToString(s)) {
      *shape = s;
      return true;
    }
  }
  return false;
}

const char* ToString(CropFrame frame) { return frame == CropFrame::kCad ? "cad" : "scan"; }

bool FromString(const std::string& text, CropFrame* frame) {
  if (text == "scan") *frame = CropFrame::kScan;
  else if (text == "cad") *frame = CropFrame::kCad;
  else return false;
  return true;
}

bool CropOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "CropOptions::" + m;
    return false;
  };
  switch (shape) {
    case CropShape::kNone: return true;
    case CropShape::kBox:
      if (!min_mm.allFinite() || !max_mm.allFinite() || (min_mm.array() > max_mm.array()).any()) {
        return fail("min_mm / max_mm must be finite with min <= max on every axis");
      }
      return true;
    case CropShape::kCylinder:
      if (!axis.allFinite() || !(axis.norm() > 0.0)) return fail("axis must be a non-zero vector");
      if (!(length_mm >= 0.0)) return fail("length_mm = " + std::to_string(length_mm) + ", must be >= 0");
      [[fallthrough]];
    case CropShape::kSphere:
      if (!center_mm.allFinite()) return fail("center_mm must be finite");
      if (!(radius_mm > 0.0) || !std::isfinite(radius_mm)) return fail("radius_mm = " + std::to_string(radius_mm) + ", must be > 0");
      return true;
  }
  return true;
}

bool InsideCrop(const CropOptions& c, const Eigen::Vector3d& p) {
  switch (c.shape) {
    case CropShape::kNone: return true;
    case CropShape::kBox: return (p.array() >= c.min_mm.array()).all() && (p.array() <= c.max_mm.array()).all();
    case CropShape::kSphere: return (p - c.center_mm).squaredNorm() <= c.radius_mm * c.radius_mm;
    case CropShape::kCylinder: {
      const Eigen::Vector3d a = c.axis.normalized();
      const Eigen::Vector3d d = p - c.center_mm;
      const double along = d.dot(a);
      if (c.length_mm > 0.0 && std::abs(along) > 0.5 * c.length_mm) return false;
      return (d - along * a).squaredNorm() <= c.radius_mm * c.radius_mm;
    }
  }
  return true;
}

std::string Describe(const CropOptions& c) {
  std::ostringstream s;
  auto v = [&](const Eigen::Vector3d& x) { s << "[" << x.x() << ", " << x.y() << ", " << x.z() << "]"; };
  s << ToString(c.shape);
  switch (c.shape) {
    case CropShape::kNone: return s.str();
    case CropShape::kBox:
      s << " ";
      v(c.min_mm);
      s << "..";
      v(c.max_mm);
      s << " mm";
      break;
    case CropShape::kSphere:
      s << " centre ";
      v(c.center_mm);
      s << " radius " << c.radius_mm << " mm";
      break;
    case CropShape::kCylinder:
      s << " centre ";
      v(c.center_mm);
      s << " axis ";
      v(c.axis);
      s << " radius " << c.radius_mm << " mm length " << c.length_mm << " mm";
      break;
  }
  s << " in the " << ToString(c.frame) << " frame";
  return s.str();
}

}  // namespace cadinspect
