#include "registration/icp.h"

#include <cmath>
#include <sstream>

#include "registration/horn_fit.h"
#include "registration/point_to_plane.h"
#include "registration/surface_model.h"

namespace cadinspect {
namespace {

// Shortest form of an option value for messages (1.2, not 1.200000).
std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace


const char* ToString(IcpMetric metric) {
  return metric == IcpMetric::kPointToPoint ? "point_to_point" : "point_to_plane";
}

bool FromString(const std::string& text, IcpMetric* metric) {
  if (text == "point_to_point") {
    *metric = IcpMetric::kPointToPoint;
  } else if (text == "point_to_plane") {
    *metric = IcpMetric::kPointToPlane;
  } else {
    return false;
  }
  return true;
}

bool IcpOptions::Check(std::string* error) const {
  if (max_iterations < 1) {
    *error = "IcpOptions::max_iterations = " + std::to_string(max_iterations) + ", must be >= 1";
    return false;
  }
  if (!(convergence_tolerance >= 0.0) || !std::isfinite(convergence_tolerance)) {
    *error = "IcpOptions::convergence_tolerance = " + Num(convergence_tolerance) +
             ", must be finite and >= 0";
    return false;
  }
  if (!(max_correspondence_distance_mm > 0.0)) {
    *error = "IcpOptions::max_correspondence_distance_mm = " +
             Num(max_correspondence_distance_mm) + ", must be > 0";
    return false;
  }
  return true;
}

double SampleScale(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double trace = 0.0;
  for (const auto& p : points) trace += (p - mean).squaredNorm();
  return std::sqrt(trace / static_cast<double>(points.size()));
}

IcpResult RunIcp(const IcpOptions& options, IcpMetric metric, const SurfaceModel& surface,
                 const std::vector<Eigen::Vector3d>& points_in_scan,
                 const RigidTransform& initial_cad_from_scan) {
  IcpResult best;
  best.cad_from_scan = initial_cad_from_scan;
  const double sigma = SampleScale(points_in_scan);
  const double stop_drop_mm2 = options.convergence_tolerance * sigma * sigma;
  std::vector<Eigen::Vector3d> moved(points_in_scan.size());
  std::vector<SurfacePoint> matches;
  RigidTransform pose = initial_cad_from_scan;
  double d_prev = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= options.max_iterations; ++k) {
    for (size_t i = 0; i < moved.size(); ++i) moved[i] = pose * points_in_scan[i];
    surface.Closest(moved, options.max_correspondence_distance_mm, &matches);
    HornSums horn;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    size_t pairs = 0;
    double sum_d2 = 0.0;
    // With a correspondence distance c the objective is the truncated quadratic
    // mean(min(r^2, c^2)) over all points, so that d_k stays comparable when pairs enter or
    // leave the fit; without one it is the paper's mean squared distance.
    const double c = options.max_correspondence_distance_mm;
    const double cap2 = std::isfinite(c) ? c * c : 0.0;
    for (size_t i = 0; i < moved.size(); ++i) {
      if (!matches[i].found) {
        sum_d2 += cap2;
        continue;
      }
      sum_d2 += matches[i].distance_mm * matches[i].distance_mm;
      centre += moved[i];
      ++pairs;
    }
    best.iterations = k;
    if (pairs < 6) break;  // nothing to fit: keep the best pose so far, not converged
    centre /= static_cast<double>(pairs);
    const double d_k = sum_d2 / static_cast<double>(std::isfinite(c) ? moved.size() : pairs);
    if (d_k < best.mean_squared_distance_mm2) {
      best.mean_squared_distance_mm2 = d_k;
      best.cad_from_scan = pose;
      best.num_pairs = pairs;
    }
    // Paper §4.2 step 6 (with a rise counting as converged: a trimmed pair set can change).
    if (d_prev - d_k < stop_drop_mm2) {
      best.converged = true;
      break;
    }
    d_prev = d_k;
    if (metric == IcpMetric::kPointToPoint) {
      // Centre the source about its own centroid (scan frame) so sums keep their digits.
      for (size_t i = 0; i < moved.size(); ++i) {
        if (matches[i].found) horn.Add(points_in_scan[i] - points_in_scan.front(), matches[i].point - centre);
      }
      RigidTransform fit;
      if (!FitRigidHorn(horn, &fit)) break;
      const Eigen::Vector3d o = points_in_scan.front();
      pose = RigidTransform(fit.rotation(), fit.translation() - fit.rotation() * o + centre);
    } else {
      PointToPlaneSystem system(centre);
      for (size_t i = 0; i < moved.size(); ++i) {
        if (matches[i].found) system.Add(moved[i], matches[i].point, matches[i].normal);
      }
      RigidTransform delta;
      if (!SolvePointToPlane(system, &delta)) break;
      pose = delta * pose;
    }
  }
  return best;
}

}  // namespace cadinspect
