#include "scene/outlier_filter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "common/knn_index.h"

namespace cadinspect {
namespace {

// The active points and their indices into points.
void Gather(const std::vector<Eigen::Vector3d>& points, const std::vector<uint8_t>& active,
            std::vector<Eigen::Vector3d>* pts, std::vector<size_t>* index) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (active[i] && points[i].allFinite()) {
      pts->push_back(points[i]);
      index->push_back(i);
    }
  }
}

double Median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

bool StatisticalOutlierOptions::Check(std::string* error) const {
  if (neighbours < 1) {
    if (error) *error = "StatisticalOutlierOptions::neighbours = " + std::to_string(neighbours) + ", must be >= 1";
    return false;
  }
  if (!(sigmas > 0.0)) {
    if (error) *error = "StatisticalOutlierOptions::sigmas = " + std::to_string(sigmas) + ", must be > 0";
    return false;
  }
  return true;
}

bool RadiusOutlierOptions::Check(std::string* error) const {
  if (!(radius_spacings > 0.0)) {
    if (error) *error = "RadiusOutlierOptions::radius_spacings = " + std::to_string(radius_spacings) + ", must be > 0";
    return false;
  }
  if (min_neighbours < 1) {
    if (error) *error = "RadiusOutlierOptions::min_neighbours = " + std::to_string(min_neighbours) + ", must be >= 1";
    return false;
  }
  return true;
}

size_t MarkStatisticalOutliers(const StatisticalOutlierOptions& o, const std::vector<Eigen::Vector3d>& points,
                               const std::vector<uint8_t>& active, std::vector<uint8_t>* outlier) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<size_t> index;
  Gather(points, active, &pts, &index);
  const size_t k = static_cast<size_t>(o.neighbours) + 1;  // the point itself comes first
  if (pts.size() <= k) return 0;
  const KnnIndex knn(pts);
  std::vector<double> mean(pts.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pts.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    for (size_t j = r.begin(); j != r.end(); ++j) {
      knn.Nearest(pts[j], k, &idx, &d2);
      double s = 0.0;
      for (size_t m = 1; m < d2.size(); ++m) s += std::sqrt(static_cast<double>(d2[m]));
      mean[j] = s / static_cast<double>(d2.size() - 1);
    }
  });
  const double med = Median(mean);
  std::vector<double> dev(mean.size());
  for (size_t j = 0; j < mean.size(); ++j) dev[j] = std::abs(mean[j] - med);
  const double limit = med + o.sigmas * 1.4826 * Median(dev);
  size_t marked = 0;
  for (size_t j = 0; j < pts.size(); ++j) {
    if (mean[j] > limit) {
      (*outlier)[index[j]] = 1;
      ++marked;
    }
  }
  return marked;
}

size_t MarkRadiusOutliers(const RadiusOutlierOptions& o, double spacing_mm, const std::vector<Eigen::Vector3d>& points,
                          const std::vector<uint8_t>& active, std::vector<uint8_t>* outlier) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<size_t> index;
  Gather(points, active, &pts, &index);
  if (pts.empty() || !(spacing_mm > 0.0)) return 0;
  const KnnIndex knn(pts);
  const double radius = o.radius_spacings * spacing_mm;
  const size_t want = static_cast<size_t>(o.min_neighbours) + 1;
  std::vector<uint8_t> out(pts.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pts.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<uint32_t> idx;
    for (size_t j = r.begin(); j != r.end(); ++j) out[j] = knn.WithinRadius(pts[j], radius, want, &idx) < want;
  });
  size_t marked = 0;
  for (size_t j = 0; j < pts.size(); ++j) {
    if (out[j]) {
      (*outlier)[index[j]] = 1;
      ++marked;
    }
  }
  return marked;
}

}  // namespace cadinspect
