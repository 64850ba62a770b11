#include "acquisition/scan.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace cadinspect {

Eigen::AlignedBox3d Scan::BoundingBox() const {
  Eigen::AlignedBox3d box;
  for (const auto& p : points) {
    if (p.allFinite()) box.extend(p);
  }
  return box;
}

Scan TransformScan(const Scan& scan, const RigidTransform& target_from_scan) {
  Scan out;  // every field of Scan: the three point arrays transformed, the rest copied
  out.intensity = scan.intensity;
  out.rows = scan.rows;
  out.cols = scan.cols;
  out.extra = scan.extra;
  // Written once each, in parallel: a copy then a transform would be two passes on one core
  // between registration and segmentation.
  auto moved = [](const std::vector<Eigen::Vector3d>& in, std::vector<Eigen::Vector3d>* to, auto&& map) {
    to->resize(in.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, in.size(), 16384), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) (*to)[i] = map(in[i]);
    });
  };
  auto place = [&](const Eigen::Vector3d& p) { return p.allFinite() ? Eigen::Vector3d(target_from_scan * p) : p; };
  moved(scan.points, &out.points, place);
  moved(scan.normals, &out.normals, [&](const Eigen::Vector3d& n) { return target_from_scan.Rotate(n); });
  moved(scan.sensor_origins, &out.sensor_origins, place);
  return out;
}

}  // namespace cadinspect
