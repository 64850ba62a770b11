#include "common/knn_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

std::vector<Eigen::Vector3d> RandomCloud(size_t n) {
  std::vector<Eigen::Vector3d> points;
  for (size_t i = 0; i < n; ++i) {
    Rng& rng = testing::TestRng();
    points.emplace_back(rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(-5, 5));
  }
  return points;
}

std::vector<uint32_t> BruteForce(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& q,
                                 size_t k) {
  std::vector<uint32_t> order;
  for (uint32_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return (points[a] - q).squaredNorm() < (points[b] - q).squaredNorm();
  });
  order.resize(std::min(k, order.size()));
  return order;
}

TEST(KnnIndex, NearestMatchesBruteForce) {
  const auto points = RandomCloud(5000);
  const KnnIndex index(points);
  EXPECT_EQ(index.size(), 5000u);
  std::vector<uint32_t> found;
  std::vector<float> d2;
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d q = points[t * 7] + Eigen::Vector3d(0.1, -0.2, 0.05);
    ASSERT_EQ(index.Nearest(q, 20, &found, &d2), 20u);
    const auto expected = BruteForce(points, q, 20);
    // Same set; the order may differ only between (float-)equidistant points.
    EXPECT_EQ(std::set<uint32_t>(found.begin(), found.end()),
              std::set<uint32_t>(expected.begin(), expected.end()));
    EXPECT_TRUE(std::is_sorted(d2.begin(), d2.end()));
  }
}

TEST(KnnIndex, QueryPointItselfComesFirst) {
  const auto points = RandomCloud(1000);
  const KnnIndex index(points);
  std::vector<uint32_t> found;
  std::vector<float> d2;
  index.Nearest(points[123], 5, &found, &d2);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found[0], 123u);
  EXPECT_EQ(d2[0], 0.0f);
}

TEST(KnnIndex, NonFinitePointsAreNeverReturned) {
  auto points = RandomCloud(100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 100; i += 3) points[i].x() = nan;
  points[1].z() = std::numeric_limits<double>::infinity();
  const KnnIndex index(points);
  EXPECT_EQ(index.size(), 100u - 34u - 1u);
  std::vector<uint32_t> found;
  std::vector<float> d2;
  EXPECT_EQ(index.Nearest(Eigen::Vector3d::Zero(), 200, &found, &d2), index.size());
  for (uint32_t i : found) EXPECT_TRUE(points[i].allFinite());
  // A non-finite query finds nothing instead of garbage.
  EXPECT_EQ(index.Nearest(Eigen::Vector3d(nan, 0, 0), 5, &found, &d2), 0u);
}

TEST(KnnIndex, WithinRadiusMatchesBruteForceAndCaps) {
  const auto points = RandomCloud(5000);
  const KnnIndex index(points);
  std::vector<uint32_t> found;
  const Eigen::Vector3d q(1.0, 2.0, 0.0);
  index.WithinRadius(q, 5.0, 100000, &found);
  size_t expected = 0;
  for (const auto& p : points) expected += (p - q).norm() <= 5.0;
  EXPECT_EQ(found.size(), expected);
  for (uint32_t i : found) EXPECT_LE((points[i] - q).norm(), 5.0 + 1e-5);
  index.WithinRadius(q, 5.0, 3, &found);
  ASSERT_EQ(found.size(), 3u);
  const auto nearest = BruteForce(points, q, 3);
  EXPECT_EQ(std::set<uint32_t>(found.begin(), found.end()),
            std::set<uint32_t>(nearest.begin(), nearest.end()));
}

// A scan-like cloud (a 200 x 200 mm sheet, dense, plus a few far points and duplicates):
// queries on and off the sheet, beyond the cloud's bounding box and with k above the point
// count match brute force.
TEST(KnnIndex, SheetAndFarQueriesMatchBruteForce) {
  std::vector<Eigen::Vector3d> points;
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 40000; ++i) {
    points.emplace_back(rng.Uniform(-100, 100), rng.Uniform(-100, 100), rng.Normal(0.0, 0.025));
  }
  for (int i = 0; i < 20; ++i) points.emplace_back(rng.Uniform(-100, 100), rng.Uniform(-100, 100), 300.0);
  for (int i = 0; i < 5; ++i) points.push_back(points[17]);  // duplicates
  const KnnIndex index(points);
  std::vector<uint32_t> found;
  std::vector<float> d2;
  const std::vector<Eigen::Vector3d> queries = {points[17], points[40005], Eigen::Vector3d(0, 0, 150),
                                                Eigen::Vector3d(500, -800, 40), Eigen::Vector3d(-100, 100, 0)};
  for (const Eigen::Vector3d& q : queries) {
    for (size_t k : {1u, 20u, 64u}) {
      ASSERT_EQ(index.Nearest(q, k, &found, &d2), k);
      const auto expected = BruteForce(points, q, k);
      // Same k-th distance; ties at the k-th may pick either point. Coordinates are stored as
      // float: at <= 1000 mm from the origin a distance moves by < 1e-4 mm.
      EXPECT_NEAR(std::sqrt(d2.back()), (points[expected.back()] - q).norm(), 1e-4) << q.transpose();
      EXPECT_TRUE(std::is_sorted(d2.begin(), d2.end()));
    }
  }
  std::vector<Eigen::Vector3d> few(points.begin(), points.begin() + 10);
  const KnnIndex small(few);
  EXPECT_EQ(small.Nearest(Eigen::Vector3d(1e4, 0, 0), 20, &found, &d2), 10u);
}

// A bound from the previous query (its k-th distance plus the step) changes nothing.
TEST(KnnIndex, UpperBoundGivesTheSameAnswer) {
  const auto points = RandomCloud(5000);
  const KnnIndex index(points);
  std::vector<uint32_t> plain, bounded;
  std::vector<float> d2_plain, d2_bounded;
  for (int t = 1; t < 300; ++t) {
    const Eigen::Vector3d& previous = points[t - 1];
    index.Nearest(previous, 20, &plain, &d2_plain);
    const double bound = std::sqrt(d2_plain.back()) + (points[t] - previous).norm();
    index.Nearest(points[t], 20, &plain, &d2_plain);
    index.Nearest(points[t], 20, &bounded, &d2_bounded, bound);
    EXPECT_EQ(bounded, plain);
    EXPECT_EQ(d2_bounded, d2_plain);
  }
  // A bound too small to hold k points falls back to the unbounded search.
  index.Nearest(points[7], 20, &bounded, &d2_bounded, 1e-6);
  index.Nearest(points[7], 20, &plain, &d2_plain);
  EXPECT_EQ(bounded, plain);
}

TEST(KnnIndex, EmptyCloud) {
  const KnnIndex index(std::vector<Eigen::Vector3d>{});
  std::vector<uint32_t> found;
  std::vector<float> d2;
  EXPECT_EQ(index.Nearest(Eigen::Vector3d::Zero(), 3, &found, &d2), 0u);
  EXPECT_EQ(index.WithinRadius(Eigen::Vector3d::Zero(), 1.0, 3, &found), 0u);
}

TEST(GridNeighbours, WindowSkipsInvalidCellsAndDepthJumps) {
  // 7 x 7 grid of 0.5 mm on z = 0; one NaN cell; the right two columns 10 mm lower (a jump).
  const int rows = 7, cols = 7;
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) points.emplace_back(0.5 * c, 0.5 * r, c >= 5 ? -10.0 : 0.0);
  }
  points[2 * cols + 3] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<uint32_t> found;
  GridNeighbours(points, rows, cols, 3, 3, 5, 3.0, &found);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found[0], 3u * cols + 3);
  // Window rows 1..5, cols 1..5 = 25 cells; minus the NaN cell, minus column 5 (5 cells).
  EXPECT_EQ(found.size(), 25u - 1u - 5u);
  for (uint32_t i : found) {
    EXPECT_TRUE(points[i].allFinite());
    EXPECT_EQ(points[i].z(), 0.0);
  }
  // At a corner the window is clipped to the grid.
  GridNeighbours(points, rows, cols, 0, 0, 5, 3.0, &found);
  EXPECT_EQ(found.size(), 9u);
  // An invalid centre has no neighbourhood.
  GridNeighbours(points, rows, cols, 2, 3, 5, 3.0, &found);
  EXPECT_TRUE(found.empty());
}

}  // namespace
}  // namespace cadinspect
