#include "common/spatial_order.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <memory>
#include <utility>

namespace cadinspect {
namespace {

// Spreads the low 10 bits of x to every third bit (Morton encoding).
uint32_t SpreadBits(uint32_t x) {
  x &= 0x3ff;
  x = (x | x << 16) & 0x30000ff;
  x = (x | x << 8) & 0x300f00f;
  x = (x | x << 4) & 0x30c30c3;
  x = (x | x << 2) & 0x9249249;
  return x;
}

}  // namespace

std::vector<uint32_t> SpatialOrder(const std::vector<Eigen::Vector3d>& points) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points)
    if (p.allFinite()) box.extend(p);
  // 2^10 cells per axis (a 30-bit code): for a million points on a part's surface, about one
  // point per occupied cell. Non-finite points get code 2^30, after every finite one.
  const Eigen::Vector3d lo = box.isEmpty() ? Eigen::Vector3d::Zero() : box.min();
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();
  if (!box.isEmpty()) scale = (1023.0 / box.sizes().array().max(1e-300)).matrix();
  // key = code << 32 | index, sorted by code with a stable LSD radix sort (3 passes of 11
  // bits), so equal codes keep their index order. The buffers are left uninitialised (no
  // zeroing pass): the parallel fill below writes every key.
  const size_t n = points.size();
  std::unique_ptr<uint64_t[]> keys(new uint64_t[n]), sorted(new uint64_t[n]);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      uint32_t code = 1u << 30;
      if (points[k].allFinite()) {
        const Eigen::Vector3d q = ((points[k] - lo).cwiseProduct(scale)).cwiseMin(1023.0).cwiseMax(0.0);
        code = SpreadBits(static_cast<uint32_t>(q.x())) | SpreadBits(static_cast<uint32_t>(q.y())) << 1 |
               SpreadBits(static_cast<uint32_t>(q.z())) << 2;
      }
      keys[k] = uint64_t{code} << 32 | k;
    }
  });
  constexpr int kDigitBits = 11, kPasses = 3;
  constexpr uint32_t kDigits = 1u << kDigitBits;
  std::vector<size_t> start(kPasses * kDigits, 0);  // histograms of the three digits, one pass
  for (size_t k = 0; k < n; ++k)
    for (int pass = 0; pass < kPasses; ++pass) ++start[pass * kDigits + ((keys[k] >> (32 + kDigitBits * pass)) & (kDigits - 1))];
  for (int pass = 0; pass < kPasses; ++pass) {
    size_t* first = start.data() + pass * kDigits;
    size_t offset = 0;
    for (uint32_t d = 0; d < kDigits; ++d) offset += std::exchange(first[d], offset);
    const int shift = 32 + kDigitBits * pass;
    for (size_t k = 0; k < n; ++k) sorted[first[(keys[k] >> shift) & (kDigits - 1)]++] = keys[k];
    keys.swap(sorted);
  }
  std::vector<uint32_t> order;
  order.resize(n);
  for (size_t k = 0; k < n; ++k) order[k] = static_cast<uint32_t>(keys[k]);
  return order;
}

}  // namespace cadinspect
