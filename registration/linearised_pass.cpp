#include "registration/linearised_pass.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cadinspect {

double LinearisedPass::Distance(size_t i, const Vector6d& x) const {
  if (!found[i]) return std::numeric_limits<double>::infinity();
  const double along = r0[i] + jacobian[i].dot(x);
  return std::sqrt(along * along + across2[i]);
}

LinearisedPass Linearise(const std::vector<Eigen::Vector3d>& points, const RigidTransform& pose,
                         const std::vector<SurfacePoint>& hits) {
  LinearisedPass lp;
  const size_t n = points.size();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    if (hits[i].found) sum += hits[i].point, ++count;
  }
  lp.centre = count ? Eigen::Vector3d(sum / static_cast<double>(count)) : Eigen::Vector3d::Zero();
  lp.jacobian.resize(n);
  lp.r0.assign(n, std::numeric_limits<double>::infinity());
  lp.across2.assign(n, 0.0);
  lp.found.assign(n, 0);
  lp.in_fit.assign(n, 0);
  lp.face_id.assign(n, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const SurfacePoint& h = hits[i];
      if (!h.found) continue;
      const Eigen::Vector3d x = pose * points[i];
      lp.jacobian[i].head<3>() = (x - lp.centre).cross(h.normal);
      lp.jacobian[i].tail<3>() = h.normal;
      lp.r0[i] = h.normal.dot(x - h.point);
      lp.across2[i] = std::max(0.0, h.distance_mm * h.distance_mm - lp.r0[i] * lp.r0[i]);
      lp.found[i] = 1;
      lp.in_fit[i] = h.on_boundary ? 0 : 1;
      lp.face_id[i] = h.face_id;
    }
  });
  return lp;
}

}  // namespace cadinspect
