#include "scene/voxel_grid.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace cadinspect {
namespace {

// Voxel coordinates packed 21 bits each (2 M voxels per axis).
constexpr int kBits = 21;
constexpr int64_t kMaxCell = (int64_t{1} << kBits) - 1;

uint64_t Pack(int64_t x, int64_t y, int64_t z) {
  return (static_cast<uint64_t>(x) << (2 * kBits)) | (static_cast<uint64_t>(y) << kBits) | static_cast<uint64_t>(z);
}

// First and second moments of the points of a voxel, about the grid origin.
struct Moments {
  double n = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
};

}  // namespace

VoxelCloud VoxelDownsample(const std::vector<Eigen::Vector3d>& points, const std::vector<uint8_t>& use,
                           double voxel_mm) {
  VoxelCloud out;
  out.voxel_mm = voxel_mm;
  out.voxel_of_point.assign(points.size(), VoxelCloud::kNoVoxel);
  if (!(voxel_mm > 0.0)) return out;
  Eigen::AlignedBox3d box;
  for (size_t i = 0; i < points.size(); ++i) {
    if ((use.empty() || use[i]) && points[i].allFinite()) box.extend(points[i]);
  }
  if (box.isEmpty()) return out;
  const Eigen::Vector3d origin = box.min();
  // A grid too fine for 21 bits per axis is coarsened (a scan 2 M voxels wide is no search
  // cloud anyway).
  const double span = box.sizes().maxCoeff();
  if (span / voxel_mm > static_cast<double>(kMaxCell - 1)) out.voxel_mm = voxel_mm = span / static_cast<double>(kMaxCell - 1);
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  keyed.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!(use.empty() || use[i]) || !points[i].allFinite()) continue;
    const Eigen::Vector3d c = ((points[i] - origin) / voxel_mm).array().floor();
    keyed.emplace_back(Pack(static_cast<int64_t>(c.x()), static_cast<int64_t>(c.y()), static_cast<int64_t>(c.z())),
                       static_cast<uint32_t>(i));
  }
  tbb::parallel_sort(keyed.begin(), keyed.end());
  std::vector<size_t> begin;  // first keyed entry of each voxel, plus the end
  std::vector<uint64_t> keys;
  for (size_t j = 0; j < keyed.size(); ++j) {
    if (j == 0 || keyed[j].first != keyed[j - 1].first) {
      begin.push_back(j);
      keys.push_back(keyed[j].first);
    }
  }
  begin.push_back(keyed.size());
  const size_t nv = keys.size();
  std::vector<Moments> moments(nv);
  out.points.resize(nv);
  out.counts.resize(nv);
  tbb::parallel_for(size_t{0}, nv, [&](size_t v) {
    Moments& m = moments[v];
    for (size_t j = begin[v]; j < begin[v + 1]; ++j) {
      const Eigen::Vector3d p = points[keyed[j].second] - origin;
      m.n += 1.0;
      m.sum += p;
      m.sum_outer += p * p.transpose();
      out.voxel_of_point[keyed[j].second] = static_cast<uint32_t>(v);
    }
    out.points[v] = origin + m.sum / m.n;
    out.counts[v] = static_cast<uint32_t>(begin[v + 1] - begin[v]);
  });
  out.normals.resize(nv);
  out.surface_variation.resize(nv);
  const uint64_t mask = (uint64_t{1} << kBits) - 1;
  tbb::parallel_for(size_t{0}, nv, [&](size_t v) {
    const int64_t x = static_cast<int64_t>(keys[v] >> (2 * kBits)), y = static_cast<int64_t>((keys[v] >> kBits) & mask),
                  z = static_cast<int64_t>(keys[v] & mask);
    Moments m;
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dz = -1; dz <= 1; ++dz) {
          if (x + dx < 0 || y + dy < 0 || z + dz < 0 || x + dx > kMaxCell || y + dy > kMaxCell || z + dz > kMaxCell) continue;
          const uint64_t key = Pack(x + dx, y + dy, z + dz);
          const auto it = std::lower_bound(keys.begin(), keys.end(), key);
          if (it == keys.end() || *it != key) continue;
          const Moments& o = moments[static_cast<size_t>(it - keys.begin())];
          m.n += o.n;
          m.sum += o.sum;
          m.sum_outer += o.sum_outer;
        }
      }
    }
    const Eigen::Vector3d mean = m.sum / m.n;
    const Eigen::Matrix3d cov = m.sum_outer / m.n - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    out.normals[v] = eig.eigenvectors().col(0);
    const double total = eig.eigenvalues().sum();
    out.surface_variation[v] = total > 0.0 ? static_cast<float>(std::max(0.0, eig.eigenvalues()(0)) / total) : 0.0f;
  });
  return out;
}

void OrientNormals(const std::vector<Eigen::Vector3d>& viewpoints, VoxelCloud* cloud) {
  if (viewpoints.empty()) return;
  tbb::parallel_for(size_t{0}, cloud->size(), [&](size_t v) {
    const Eigen::Vector3d& eye = viewpoints.size() == 1 ? viewpoints[0] : viewpoints[v];
    if (cloud->normals[v].dot(eye - cloud->points[v]) < 0.0) cloud->normals[v] = -cloud->normals[v];
  });
}

}  // namespace cadinspect
