#pragma once
// The LMedS stage of the paper (§4.1, after Masuda and Yokoya 1995): ICP on N_T random
// subsamples of N_S points, each from the best estimate so far, scored by the median squared
// point-to-CAD distance; plus the robust scale and inlier selection that follow it.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"
#include "common/rng.h"
#include "registration/icp.h"
#include "registration/robust_scale.h"

namespace cadinspect {

class SurfaceModel;

struct LmedsOptions {
  // N_S: points per subsample.
  int sample_size = 60;
  // N_T: subsamples (ICP runs).
  int num_trials = 16;
  // ICP run on each subsample (its max_correspondence_distance_mm is overridden when trim).
  IcpOptions icp;
  // Order statistic of r^2 used as the score (0.5: the paper's median).
  double score_quantile = 0.5;
  // Inlier threshold factor on the robust scale.
  double inlier_factor = 2.5;
  // Beyond the paper: each subsample ICP ignores pairs farther than inlier_factor * s of the
  // best estimate so far, so outliers in a subsample cannot drag its fit (the paper's plain
  // ICP needs an outlier-free subsample, improbable at 50 % outliers).
  bool trim = true;
  bool Check(std::string* error) const;
};

struct LmedsResult {
  RigidTransform cad_from_scan;     // best candidate
  double score_mm2 = std::numeric_limits<double>::infinity();  // its quantile of r^2
  double initial_score_mm2 = std::numeric_limits<double>::infinity();  // the starting pose's
  int trials = 0;
  int improvements = 0;             // trials that replaced the best
  bool cancelled = false;
};

// Quantile q of the squared distances of (cad_from_scan * points) to the surface, mm^2.
// Points with no surface point within max_distance_mm count as +inf, so a result above
// max_distance_mm^2 is returned as +inf (callers pass the best score so far to prune).
double QuantileSquaredDistance(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                               const RigidTransform& cad_from_scan, double quantile,
                               double max_distance_mm = std::numeric_limits<double>::infinity());

// w^N_S, the probability that a subsample of N_S points holds no outlier at inlier fraction w,
// and 1 - (1 - w^N_S)^N_T, that at least one of N_T does.
double OutlierFreeSampleProbability(double inlier_fraction, int sample_size);
double OutlierFreeTrialProbability(double inlier_fraction, int sample_size, int num_trials);

// Runs the LMedS stage on points (finite, #P >= N_S); score_points is the fixed subset the
// candidates are scored on. Subsamples are drawn without replacement from points with rng.
LmedsResult RunLmedsIcp(const LmedsOptions& options, const SurfaceModel& surface,
                        const std::vector<Eigen::Vector3d>& points,
                        const std::vector<Eigen::Vector3d>& score_points,
                        const RigidTransform& initial_cad_from_scan, Rng* rng,
                        Progress* progress = nullptr);

// k distinct indices in [0, n), uniformly (partial Fisher-Yates on a sparse map when k << n).
std::vector<size_t> SampleIndices(size_t n, size_t k, Rng* rng);

}  // namespace cadinspect
