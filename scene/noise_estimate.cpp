#include "scene/noise_estimate.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/rng.h"
#include "common/knn_index.h"

namespace cadinspect {
namespace {

// One neighbourhood's fit: the residual variance of the quadric height field in the frame of
// the points' principal axes (mm^2; NaN when degenerate), and the largest distance of a point
// from the centroid within the tangent plane (mm).
struct LocalFit {
  double variance = std::numeric_limits<double>::quiet_NaN();
  double radius_mm = std::numeric_limits<double>::quiet_NaN();
};

LocalFit FitQuadric(const std::vector<Eigen::Vector3d>& pts) {
  LocalFit fit;
  const size_t k = pts.size();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(k);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Matrix3d axes = eig.eigenvectors();  // ascending: column 0 is the normal
  Eigen::MatrixXd a(k, 6);
  Eigen::VectorXd h(k);
  double r2 = 0.0;
  for (size_t i = 0; i < k; ++i) {
    const Eigen::Vector3d q = axes.transpose() * (pts[i] - c);
    const double u = q(1), v = q(2);
    a.row(static_cast<Eigen::Index>(i)) << u * u, u * v, v * v, u, v, 1.0;
    h(static_cast<Eigen::Index>(i)) = q(0);
    r2 = std::max(r2, u * u + v * v);
  }
  fit.radius_mm = std::sqrt(r2);
  // Columns scaled to unit norm so that the solve does not depend on the units.
  const Eigen::VectorXd scale = a.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd as = a * scale.cwiseInverse().asDiagonal();
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(as);
  if (qr.rank() < 6) return fit;
  const Eigen::VectorXd x = qr.solve(h);
  fit.variance = (as * x - h).squaredNorm() / static_cast<double>(k - 6);
  return fit;
}

double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Median of chi^2_nu / nu (Wilson-Hilferty).
double ChiSquareMedianOverNu(double nu) { return std::pow(1.0 - 2.0 / (9.0 * nu), 3.0); }

}  // namespace

bool NoiseEstimateOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "NoiseEstimateOptions::" + m;
    return false;
  };
  if (sample_size < 10) return fail("sample_size = " + std::to_string(sample_size) + ", must be >= 10");
  if (neighbours < 10) return fail("neighbours = " + std::to_string(neighbours) + ", must be >= 10");
  if (max_index_points < 1000) return fail("max_index_points = " + std::to_string(max_index_points) + ", must be >= 1000");
  return true;
}

NoiseEstimate EstimateScanNoise(const NoiseEstimateOptions& options, const std::vector<Eigen::Vector3d>& points) {
  NoiseEstimate out;
  std::string error;
  if (!options.Check(&error)) {
    out.message = error;
    return out;
  }
  std::vector<uint32_t> finite;
  finite.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) finite.push_back(static_cast<uint32_t>(i));
  }
  const size_t k = static_cast<size_t>(options.neighbours);
  if (finite.size() < 4 * k) {
    out.message = "noise estimate: " + std::to_string(finite.size()) + " finite points, fewer than the " +
                  std::to_string(4 * k) + " needed";
    return out;
  }
  Rng rng(options.seed);
  // Partial Fisher-Yates: the first m entries become a uniform random subset.
  const size_t m = std::min(finite.size(), static_cast<size_t>(options.max_index_points));
  for (size_t i = 0; i < m && m < finite.size(); ++i) {
    std::swap(finite[i], finite[i + rng.UniformIndex(finite.size() - i)]);
  }
  std::vector<Eigen::Vector3d> subset(m);
  for (size_t i = 0; i < m; ++i) subset[i] = points[finite[i]];
  const double density_fraction = static_cast<double>(m) / static_cast<double>(finite.size());
  const KnnIndex index(subset);
  const size_t s = std::min(m, static_cast<size_t>(options.sample_size));
  // Neighbourhoods several noise sigmas wide: with noise near the point spacing a small one
  // is a slab thicker than it is wide, its principal axes meaningless; k grows fourfold until
  // the noise is below a sixth of the neighbourhood's radius.
  double var = std::numeric_limits<double>::quiet_NaN(), area_per_point = 0.0;
  for (size_t kk = k; kk <= 16 * k; kk *= 4) {
    std::vector<double> variance(s, std::numeric_limits<double>::quiet_NaN());
    std::vector<double> radius(s, std::numeric_limits<double>::quiet_NaN());
    tbb::parallel_for(size_t{0}, s, [&](size_t j) {
      // Subset entries are in random order: the first s are a random sample.
      std::vector<uint32_t> idx;
      std::vector<float> d2;
      if (index.Nearest(subset[j], kk + 1, &idx, &d2) < kk + 1) return;
      std::vector<Eigen::Vector3d> pts;
      pts.reserve(kk + 1);
      for (uint32_t i : idx) pts.push_back(subset[i]);
      const LocalFit fit = FitQuadric(pts);
      variance[j] = fit.variance;
      radius[j] = fit.radius_mm;
    });
    out.fits = static_cast<int>(std::count_if(variance.begin(), variance.end(), [](double x) { return std::isfinite(x); }));
    var = Median(variance) / ChiSquareMedianOverNu(static_cast<double>(kk + 1 - 6));
    const double r = Median(radius);
    // kk + 1 points within the radius in the tangent plane: pi r^2 / (kk + 1) per point.
    area_per_point = std::numbers::pi * r * r / static_cast<double>(kk + 1) * density_fraction;
    if (!(std::sqrt(var) > r / 6.0) || kk * 4 > m / 4) break;
  }
  if (out.fits < 10 || !std::isfinite(var) || !(area_per_point > 0.0)) {
    out.message = "noise estimate: too few usable neighbourhood fits (" + std::to_string(out.fits) + ")";
    return out;
  }
  out.ok = true;
  out.sigma_mm = std::sqrt(std::max(var, 0.0));
  out.spacing_mm = std::sqrt(area_per_point);
  std::ostringstream msg;
  msg << "noise sigma " << out.sigma_mm << " mm, spacing " << out.spacing_mm << " mm (" << out.fits << " fits)";
  out.message = msg.str();
  return out;
}

}  // namespace cadinspect
