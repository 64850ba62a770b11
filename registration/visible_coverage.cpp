#include "registration/visible_coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <numbers>

#include "cad/closest_point.h"
#include "common/knn_index.h"

namespace cadinspect {

VisibleCoverage MeasureVisibleCoverage(const OrientedPoints& samples, const MeshIndex& cad,
                                       const RigidTransform& cad_from_scan, const Eigen::Vector3d& eye_in_scan,
                                       const std::vector<Eigen::Vector3d>& scan_points, const KnnIndex& scan_index,
                                       double lateral_mm, double normal_mm, double max_incidence_deg) {
  const Eigen::Vector3d eye = cad_from_scan * eye_in_scan;
  const RigidTransform scan_from_cad = cad_from_scan.Inverse();
  const double cos_max = std::cos(max_incidence_deg * std::numbers::pi / 180.0);
  const double lift = 1e-4 * cad.mesh().BoundingBox().diagonal().norm();
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, samples.size(), 64), VisibleCoverage(),
      [&](const tbb::blocked_range<size_t>& range, VisibleCoverage acc) {
        std::vector<uint32_t> near;
        for (size_t k = range.begin(); k != range.end(); ++k) {
          const Eigen::Vector3d& p = samples.points[k];
          const Eigen::Vector3d& n = samples.normals[k];
          const Eigen::Vector3d v = eye - p;
          const double dist = v.norm();
          if (!(dist > 0.0) || n.dot(v) < cos_max * dist) continue;
          if (cad.Intersect(p + lift * n, v / dist, 0.0, dist).found()) continue;
          ++acc.facing;
          const Eigen::Vector3d q = scan_from_cad * p;
          const Eigen::Vector3d nq = scan_from_cad.Rotate(n);
          // A surface seen obliquely is sampled more sparsely along it, by 1 / cos(incidence).
          const double along = lateral_mm * dist / n.dot(v);
          scan_index.WithinRadius(q, std::hypot(along, normal_mm), 64, &near);
          for (uint32_t i : near) {
            const Eigen::Vector3d d = scan_points[i] - q;
            const double across = nq.dot(d);
            if (std::abs(across) <= normal_mm && (d - across * nq).squaredNorm() <= along * along) {
              ++acc.explained;
              break;
            }
          }
        }
        return acc;
      },
      [](VisibleCoverage a, const VisibleCoverage& b) {
        a.facing += b.facing;
        a.explained += b.explained;
        return a;
      });
}

}  // namespace cadinspect
