#include "common/knn_index.h"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

#include "common/spatial_order.h"

namespace cadinspect {
namespace {

// nanoflann dataset adaptor over a packed float cloud.
struct FloatCloud {
  std::vector<Eigen::Vector3f> points;
  size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<int>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FloatCloud>,
                                                 FloatCloud, 3, uint32_t>;

// nanoflann's k-NN result set, starting from a known bound on the k-th squared distance
// instead of infinity: the k best so far, ascending; the last slot holds the bound until k
// points have been found.
class BoundedResult {
 public:
  using DistanceType = float;
  using IndexType = uint32_t;
  BoundedResult(size_t k, uint32_t* indices, float* d2, float bound2) : k_(k), indices_(indices), d2_(d2) {
    d2_[k_ - 1] = bound2;
  }
  size_t size() const { return count_; }
  bool full() const { return count_ == k_; }
  bool addPoint(float d2, uint32_t index) {
    size_t i = count_;
    for (; i > 0 && d2_[i - 1] > d2; --i) {
      if (i < k_) {
        d2_[i] = d2_[i - 1];
        indices_[i] = indices_[i - 1];
      }
    }
    if (i < k_) {
      d2_[i] = d2;
      indices_[i] = index;
    }
    if (count_ < k_) ++count_;
    return true;
  }
  float worstDist() const { return d2_[k_ - 1]; }

 private:
  size_t k_, count_ = 0;
  uint32_t* indices_;
  float* d2_;
};

// Leaf size 10 is nanoflann's default; bench_segmentation measured 10-20 as equivalent for
// k = 20 queries and a larger leaf as slower.
constexpr size_t kLeafSize = 10;

}  // namespace

struct KnnIndex::Impl {
  FloatCloud cloud;
  std::vector<uint32_t> original;  // cloud index -> input index
  std::unique_ptr<Tree> tree;
};

KnnIndex::KnnIndex(const std::vector<Eigen::Vector3d>& points) : KnnIndex(points, SpatialOrder(points)) {}

KnnIndex::KnnIndex(const std::vector<Eigen::Vector3d>& points, const std::vector<uint32_t>& spatial_order)
    : impl_(std::make_unique<Impl>()) {
  impl_->cloud.points.reserve(points.size());
  impl_->original.reserve(points.size());
  // Stored in Morton order (non-finite points come last and are left out): neighbours in space
  // are neighbours in memory, so a query touches few cache lines whatever the input's order.
  for (uint32_t i : spatial_order) {
    if (!points[i].allFinite()) break;
    impl_->cloud.points.push_back(points[i].cast<float>());
    impl_->original.push_back(i);
  }
  impl_->tree = std::make_unique<Tree>(3, impl_->cloud,
                                       nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
}

KnnIndex::~KnnIndex() = default;

size_t KnnIndex::size() const { return impl_->cloud.points.size(); }

size_t KnnIndex::Nearest(const Eigen::Vector3d& query, size_t k, std::vector<uint32_t>* indices,
                         std::vector<float>* sq_distances, double upper_bound_mm) const {
  indices->resize(k);
  sq_distances->resize(k);
  if (k == 0 || size() == 0 || !query.allFinite()) {
    indices->clear();
    sq_distances->clear();
    return 0;
  }
  const Eigen::Vector3f q = query.cast<float>();
  size_t found = 0;
  if (std::isfinite(upper_bound_mm) && k <= size()) {
    // The k nearest lie within the bound: the search starts with it as its k-th distance
    // (and 1e-5 relative slack for float rounding), so it prunes from the first leaf on.
    BoundedResult result(k, indices->data(), sq_distances->data(),
                         static_cast<float>(upper_bound_mm * upper_bound_mm * (1.0 + 1e-5)));
    impl_->tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
    found = result.size();
  }
  if (found < k) found = impl_->tree->knnSearch(q.data(), k, indices->data(), sq_distances->data());
  indices->resize(found);
  sq_distances->resize(found);
  for (uint32_t& i : *indices) i = impl_->original[i];
  return found;
}

size_t KnnIndex::WithinRadius(const Eigen::Vector3d& query, double radius_mm, size_t max_count,
                              std::vector<uint32_t>* indices) const {
  indices->clear();
  if (size() == 0 || !query.allFinite() || !(radius_mm > 0.0)) return 0;
  const Eigen::Vector3f q = query.cast<float>();
  std::vector<std::pair<uint32_t, float>> found;
  const float r2 = static_cast<float>(radius_mm * radius_mm);  // L2_Simple works on squares
  impl_->tree->radiusSearch(q.data(), r2, found, nanoflann::SearchParams(32, 0.0f, true));
  const size_t n = std::min(found.size(), max_count);
  indices->reserve(n);
  for (size_t i = 0; i < n; ++i) indices->push_back(impl_->original[found[i].first]);
  return n;
}

void GridNeighbours(const std::vector<Eigen::Vector3d>& points, int rows, int cols, int row,
                    int col, int window, double jump_factor, std::vector<uint32_t>* indices) {
  indices->clear();
  const size_t centre = static_cast<size_t>(row) * cols + col;
  if (row < 0 || col < 0 || row >= rows || col >= cols || !points[centre].allFinite()) return;
  const Eigen::Vector3d& p = points[centre];
  const int half = window / 2;
  indices->push_back(static_cast<uint32_t>(centre));
  // Distance per ring (Chebyshev grid distance) is about the grid spacing on one surface and
  // much larger across a depth jump; its median over the window estimates the spacing.
  thread_local std::vector<double> per_ring;
  thread_local std::vector<uint32_t> candidates;
  per_ring.clear();
  candidates.clear();
  for (int r = std::max(0, row - half); r <= std::min(rows - 1, row + half); ++r) {
    for (int c = std::max(0, col - half); c <= std::min(cols - 1, col + half); ++c) {
      const size_t i = static_cast<size_t>(r) * cols + c;
      if (i == centre || !points[i].allFinite()) continue;
      const double ring = std::max(std::abs(r - row), std::abs(c - col));
      candidates.push_back(static_cast<uint32_t>(i));
      per_ring.push_back((points[i] - p).norm() / ring);
    }
  }
  if (candidates.empty()) return;
  thread_local std::vector<double> sorted;
  sorted = per_ring;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double spacing = sorted[sorted.size() / 2];
  for (size_t j = 0; j < candidates.size(); ++j) {
    if (per_ring[j] <= jump_factor * spacing) indices->push_back(candidates[j]);
  }
}

}  // namespace cadinspect
