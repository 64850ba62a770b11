#include "scene/point_index.h"

#include <algorithm>
#include <nanoflann.hpp>

namespace cadinspect {
namespace {

struct FloatCloud {
  std::vector<Eigen::Vector3f> points;
  size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<int>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FloatCloud>, FloatCloud, 3, uint32_t>;

// nanoflann's default leaf size.
constexpr size_t kLeafSize = 10;

}  // namespace

struct PointIndex::Impl {
  FloatCloud cloud;
  std::vector<uint32_t> original;  // cloud index -> input index
  std::unique_ptr<Tree> tree;
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3d>& points) : impl_(std::make_unique<Impl>()) {
  impl_->cloud.points.reserve(points.size());
  impl_->original.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    impl_->cloud.points.push_back(points[i].cast<float>());
    impl_->original.push_back(static_cast<uint32_t>(i));
  }
  impl_->tree = std::make_unique<Tree>(3, impl_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
}

PointIndex::~PointIndex() = default;

size_t PointIndex::size() const { return impl_->cloud.points.size(); }

size_t PointIndex::Nearest(const Eigen::Vector3d& query, size_t k, std::vector<uint32_t>* indices,
                           std::vector<float>* sq_distances) const {
  indices->resize(k);
  sq_distances->resize(k);
  size_t found = 0;
  if (k > 0 && size() > 0 && query.allFinite()) {
    const Eigen::Vector3f q = query.cast<float>();
    found = impl_->tree->knnSearch(q.data(), k, indices->data(), sq_distances->data());
  }
  indices->resize(found);
  sq_distances->resize(found);
  for (uint32_t& i : *indices) i = impl_->original[i];
  return found;
}

size_t PointIndex::WithinRadius(const Eigen::Vector3d& query, double radius_mm, size_t max_count,
                                std::vector<uint32_t>* indices) const {
  indices->clear();
  if (size() == 0 || !query.allFinite() || !(radius_mm > 0.0)) return 0;
  const Eigen::Vector3f q = query.cast<float>();
  std::vector<std::pair<uint32_t, float>> found;
  // L2_Simple works on squared distances; sorted, nearest first.
  impl_->tree->radiusSearch(q.data(), static_cast<float>(radius_mm * radius_mm), found, nanoflann::SearchParams(32, 0.0f, true));
  const size_t n = std::min(found.size(), max_count);
  indices->reserve(n);
  for (size_t i = 0; i < n; ++i) indices->push_back(impl_->original[found[i].first]);
  return n;
}

}  // namespace cadinspect
