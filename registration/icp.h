#pragma once
// Iterative closest point against a SurfaceModel ("Visual system for fast and automated inspection of 3D parts" §4.2; Besl and McKay, "A method for registration of 3-D shapes"), point-to-
// point with Horn's quaternion fit or point-to-plane, with the paper's stopping rule.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "common/rigid_transform.h"

namespace cadinspect {

class SurfaceModel;

enum class IcpMetric {
  kPointToPoint,  // Horn fit of the scan points to their closest surface points (the paper's)
  kPointToPlane,  // linearised point-to-plane step (faster final convergence)
};
const char* ToString(IcpMetric metric);  // "point_to_point", "point_to_plane"
bool FromString(const std::string& text, IcpMetric* metric);

struct IcpOptions {
  // Iteration cap.
  int max_iterations = 60;
  // tau (dimensionless): stop when d_{k-1} - d_k < tau * sigma^2, d_k the mean squared
  // closest-point distance (mm^2), sigma = sqrt(trace(cov)) of the points (mm).
  double convergence_tolerance = 1e-9;
  // Pairs farther apart than this are left out of the fit, mm (infinity: the paper's plain
  // ICP, every point counts).
  double max_correspondence_distance_mm = std::numeric_limits<double>::infinity();
  bool Check(std::string* error) const;
};

struct IcpResult {
  RigidTransform cad_from_scan;  // the pose with the smallest d_k seen
  int iterations = 0;            // correspondence passes done
  bool converged = false;        // the stopping rule was met (false: iteration cap or no pairs)
  // d_k at the pose: mean squared distance, or with a correspondence distance c the
  // truncated mean(min(r^2, c^2)) over all points.
  double mean_squared_distance_mm2 = std::numeric_limits<double>::infinity();
  size_t num_pairs = 0;          // pairs within the correspondence distance at the pose
};

// sigma of the paper's stopping rule: sqrt(trace(covariance of points)), mm.
double SampleScale(const std::vector<Eigen::Vector3d>& points);

// Runs ICP of points_in_scan (#P, mm) from initial_cad_from_scan. Never throws.
IcpResult RunIcp(const IcpOptions& options, IcpMetric metric, const SurfaceModel& surface,
                 const std::vector<Eigen::Vector3d>& points_in_scan,
                 const RigidTransform& initial_cad_from_scan);

}  // namespace cadinspect
