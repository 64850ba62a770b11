#include "acquisition/scan.h"

namespace cadinspect {

Eigen::AlignedBox3d Scan::BoundingBox() const {
  Eigen::AlignedBox3d box;
  for (const auto& p : points) {
    if (p.allFinite()) box.extend(p);
  }
  return box;
}

}  // namespace cadinspect
