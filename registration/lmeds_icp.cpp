#include "registration/lmeds_icp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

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


bool LmedsOptions::Check(std::string* error) const {
  if (sample_size < 6) {
    *error = "LmedsOptions::sample_size = " + std::to_string(sample_size) + ", must be >= 6";
    return false;
  }
  if (num_trials < 1) {
    *error = "LmedsOptions::num_trials = " + std::to_string(num_trials) + ", must be >= 1";
    return false;
  }
  if (!(score_quantile > 0.0 && score_quantile < 1.0)) {
    *error = "LmedsOptions::score_quantile = " + Num(score_quantile) + ", must be in (0, 1)";
    return false;
  }
  if (!(inlier_factor > 0.0) || !std::isfinite(inlier_factor)) {
    *error = "LmedsOptions::inlier_factor = " + Num(inlier_factor) + ", must be > 0";
    return false;
  }
  std::string icp_error;
  if (!icp.Check(&icp_error)) {
    *error = "LmedsOptions::icp: " + icp_error;
    return false;
  }
  return true;
}

double QuantileSquaredDistance(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                               const RigidTransform& cad_from_scan, double quantile,
                               double max_distance_mm) {
  if (points.empty()) return std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> moved(points.size());
  for (size_t i = 0; i < points.size(); ++i) moved[i] = cad_from_scan * points[i];
  std::vector<SurfacePoint> hits;
  surface.Closest(moved, max_distance_mm, &hits);
  std::vector<double> d2(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    d2[i] = hits[i].found ? hits[i].distance_mm * hits[i].distance_mm
                          : std::numeric_limits<double>::infinity();
  }
  const size_t k = std::min(points.size() - 1,
                            static_cast<size_t>(quantile * static_cast<double>(points.size())));
  std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k), d2.end());
  return d2[k];
}

double OutlierFreeSampleProbability(double inlier_fraction, int sample_size) {
  return std::pow(std::clamp(inlier_fraction, 0.0, 1.0), sample_size);
}

double OutlierFreeTrialProbability(double inlier_fraction, int sample_size, int num_trials) {
  const double p = OutlierFreeSampleProbability(inlier_fraction, sample_size);
  // 1 - (1 - p)^N via log1p for small p.
  return -std::expm1(static_cast<double>(num_trials) * std::log1p(-std::min(p, 1.0 - 1e-300)));
}

std::vector<size_t> SampleIndices(size_t n, size_t k, Rng* rng) {
  k = std::min(k, n);
  std::vector<size_t> out(k);
  if (k >= n / 16 && n <= UINT32_MAX) {
    // A large share of n: the permutation itself, cheaper than hashing k entries, with the
    // same swaps and so the same sample as the sparse one below.
    std::vector<uint32_t> perm(n);
    for (size_t i = 0; i < n; ++i) perm[i] = static_cast<uint32_t>(i);
    for (size_t i = 0; i < k; ++i) {
      const size_t j = i + rng->UniformIndex(n - i);
      out[i] = perm[j];
      perm[j] = perm[i];
    }
    return out;
  }
  std::unordered_map<size_t, size_t> swapped;  // virtual permutation of [0, n)
  auto at = [&](size_t i) {
    const auto it = swapped.find(i);
    return it == swapped.end() ? i : it->second;
  };
  for (size_t i = 0; i < k; ++i) {
    const size_t j = i + rng->UniformIndex(n - i);
    const size_t vi = at(i), vj = at(j);
    out[i] = vj;
    swapped[j] = vi;
  }
  return out;
}

LmedsResult RunLmedsIcp(const LmedsOptions& options, const SurfaceModel& surface,
                        const std::vector<Eigen::Vector3d>& points,
                        const std::vector<Eigen::Vector3d>& score_points,
                        const RigidTransform& initial_cad_from_scan, Rng* rng, Progress* progress) {
  LmedsResult result;
  result.cad_from_scan = initial_cad_from_scan;
  result.score_mm2 = QuantileSquaredDistance(surface, score_points, initial_cad_from_scan,
                                             options.score_quantile);
  result.initial_score_mm2 = result.score_mm2;
  std::vector<Eigen::Vector3d> sample(static_cast<size_t>(options.sample_size));
  for (int trial = 0; trial < options.num_trials; ++trial) {
    if (progress && progress->IsCancelled()) {
      result.cancelled = true;
      break;
    }
    const std::vector<size_t> idx = SampleIndices(points.size(), sample.size(), rng);
    sample.resize(idx.size());
    for (size_t i = 0; i < idx.size(); ++i) sample[i] = points[idx[i]];
    IcpOptions icp = options.icp;
    if (options.trim && std::isfinite(result.score_mm2)) {
      const double s = RobustScale(result.score_mm2, score_points.size());
      icp.max_correspondence_distance_mm = std::max(options.inlier_factor * s, 1e-9);
    }
    // Paper §4.1 step 2: T_ICP,n <- ICP(P_RS, T_LMS, R^II), from the best estimate so far.
    const IcpResult fit = RunIcp(icp, IcpMetric::kPointToPoint, surface, sample, result.cad_from_scan);
    ++result.trials;
    // Step 3-4: keep it when its median over the scoring set is smaller. Points beyond the
    // current best's quantile distance cannot make a candidate better, so they are pruned.
    const double bound = std::isfinite(result.score_mm2) ? std::sqrt(result.score_mm2) : result.score_mm2;
    const double score = QuantileSquaredDistance(surface, score_points, fit.cad_from_scan,
                                                 options.score_quantile, bound);
    if (score < result.score_mm2) {
      result.score_mm2 = score;
      result.cad_from_scan = fit.cad_from_scan;
      ++result.improvements;
    }
    if (progress) progress->Update("registration", static_cast<double>(trial + 1) / options.num_trials);
  }
  return result;
}

}  // namespace cadinspect
