#include "scene/support_plane.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/rng.h"

namespace cadinspect {
namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<size_t>(k)];
}

struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
};

// Least-squares plane through pts.
Plane FitPlane(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Plane plane;
  plane.n = eig.eigenvectors().col(0);
  plane.d = plane.n.dot(c);
  return plane;
}

}  // namespace

bool SupportPlaneOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "SupportPlaneOptions::" + m;
    return false;
  };
  if (max_planes < 1) return fail("max_planes = " + std::to_string(max_planes) + ", must be >= 1");
  if (!(distance_sigmas > 0.0)) return fail("distance_sigmas = " + std::to_string(distance_sigmas) + ", must be > 0");
  if (!(confidence > 0.0 && confidence < 1.0)) return fail("confidence = " + std::to_string(confidence) + ", must be in (0, 1)");
  if (max_iterations < 1) return fail("max_iterations = " + std::to_string(max_iterations) + ", must be >= 1");
  if (!(max_normal_angle_deg > 0.0 && max_normal_angle_deg <= 90.0)) {
    return fail("max_normal_angle_deg = " + std::to_string(max_normal_angle_deg) + ", must be in (0, 90]");
  }
  if (!(min_span_ratio > 0.0)) return fail("min_span_ratio = " + std::to_string(min_span_ratio) + ", must be > 0");
  return true;
}

bool RemovedByPlane(const SupportPlane& plane, const Eigen::Vector3d& p, const Eigen::Vector3d& n, bool remove_behind) {
  const double d = plane.SignedDistance(p);
  if (plane.support) return std::abs(d) <= plane.threshold_mm || (remove_behind && d < -plane.threshold_mm);
  return std::abs(d) <= plane.threshold_mm && std::abs(plane.normal.dot(n)) >= plane.min_normal_cos;
}

std::vector<SupportPlane> FindSupportPlanes(const SupportPlaneOptions& o, const VoxelCloud& cloud, double sigma_mm,
                                            double cad_extent_mm, std::vector<uint8_t>* active) {
  std::vector<SupportPlane> planes;
  Rng rng(o.seed);
  const double cos_max = std::cos(o.max_normal_angle_deg * std::numbers::pi / 180.0);
  // A voxel centroid averages its points: it lies within the scan's noise of the surface,
  // and within half a voxel's tilt error for the normal test; the search threshold is
  // therefore the larger of the noise band and a tenth of a voxel.
  const double search_threshold = std::max(o.distance_sigmas * sigma_mm, 0.1 * cloud.voxel_mm);
  for (int round = 0; round < o.max_planes; ++round) {
    std::vector<uint32_t> live;
    for (size_t v = 0; v < cloud.size(); ++v) {
      if ((*active)[v]) live.push_back(static_cast<uint32_t>(v));
    }
    if (live.size() < 3) break;
    auto count = [&](const Plane& pl) {
      return tbb::parallel_reduce(
          tbb::blocked_range<size_t>(0, live.size(), 4096), size_t{0},
          [&](const tbb::blocked_range<size_t>& r, size_t acc) {
            for (size_t j = r.begin(); j != r.end(); ++j) {
              const uint32_t v = live[j];
              acc += std::abs(pl.n.dot(cloud.points[v]) - pl.d) <= search_threshold &&
                     std::abs(pl.n.dot(cloud.normals[v])) >= cos_max;
            }
            return acc;
          },
          [](size_t a, size_t b) { return a + b; });
    };
    Plane best;
    size_t best_count = 0;
    double needed = static_cast<double>(o.max_iterations);
    for (int it = 0; it < o.max_iterations && it < needed; ++it) {
      const Eigen::Vector3d& a = cloud.points[live[rng.UniformIndex(live.size())]];
      const Eigen::Vector3d& b = cloud.points[live[rng.UniformIndex(live.size())]];
      const Eigen::Vector3d& c = cloud.points[live[rng.UniformIndex(live.size())]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (!(n.norm() > 1e-12)) continue;
      Plane pl{n.normalized(), 0.0};
      pl.d = pl.n.dot(a);
      const size_t k = count(pl);
      if (k > best_count) {
        best_count = k;
        best = pl;
        const double w = static_cast<double>(k) / static_cast<double>(live.size());
        const double miss = 1.0 - w * w * w;
        needed = miss <= 0.0 ? 0.0 : std::log(1.0 - o.confidence) / std::log(std::max(miss, 1e-12));
      }
    }
    if (best_count < 3) break;
    // Refit on the inliers, then the threshold from their own residuals.
    std::vector<Eigen::Vector3d> in;
    for (uint32_t v : live) {
      if (std::abs(best.n.dot(cloud.points[v]) - best.d) <= search_threshold &&
          std::abs(best.n.dot(cloud.normals[v])) >= cos_max) {
        in.push_back(cloud.points[v]);
      }
    }
    const Plane fit = FitPlane(in);
    std::vector<double> abs_res;
    abs_res.reserve(in.size());
    for (const auto& p : in) abs_res.push_back(std::abs(fit.n.dot(p) - fit.d));
    SupportPlane sp;
    sp.normal = fit.n;
    sp.offset_mm = fit.d;
    // 1.4826 MAD about the (zero) median of the signed residuals, from |r|.
    sp.residual_sigma_mm = 1.4826 * Quantile(abs_res, 0.5);
    sp.search_inliers = in.size();
    // In-plane spans of the inliers along their principal directions.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : in) c += p;
    c /= static_cast<double>(in.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : in) cov += (p - c) * (p - c).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d dir = eig.eigenvectors().col(2 - axis);
      std::vector<double> t;
      t.reserve(in.size());
      for (const auto& p : in) t.push_back(dir.dot(p - c));
      sp.span_mm[axis] = Quantile(t, 0.98) - Quantile(t, 0.02);
    }
    if (std::min(sp.span_mm[0], sp.span_mm[1]) <= o.min_span_ratio * cad_extent_mm) break;
    // The full-resolution threshold: the plane's own noise band (a warped or rough table is
    // wider than the scan's median noise), never narrower than the scan's.
    sp.threshold_mm = o.distance_sigmas * std::max(sp.residual_sigma_mm, sigma_mm);
    // The objects stand on the side where most off-plane points over the plane's inliers
    // are: the sensor cannot see under a table within its footprint.
    const Eigen::Vector3d u = eig.eigenvectors().col(2), w = eig.eigenvectors().col(1);
    const double hu = 0.5 * sp.span_mm[0], hw = 0.5 * sp.span_mm[1];
    double front = 0.0, back = 0.0;
    for (uint32_t v : live) {
      const Eigen::Vector3d q = cloud.points[v] - c;
      if (std::abs(q.dot(u)) > hu || std::abs(q.dot(w)) > hw) continue;
      const double d = sp.normal.dot(cloud.points[v]) - sp.offset_mm;
      if (d > sp.threshold_mm) front += cloud.counts[v];
      if (d < -sp.threshold_mm) back += cloud.counts[v];
    }
    if (back > front) {
      sp.normal = -sp.normal;
      sp.offset_mm = -sp.offset_mm;
    }
    sp.support = planes.empty();
    sp.min_normal_cos = cos_max;
    for (uint32_t v : live) {
      if (RemovedByPlane(sp, cloud.points[v], cloud.normals[v], o.remove_behind)) (*active)[v] = 0;
    }
    planes.push_back(sp);
  }
  return planes;
}

}  // namespace cadinspect
