#include "cad/trim_region.h"

#include <cmath>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::TestRng;
using Loop = std::vector<Eigen::Vector2d>;
constexpr double kPi = 3.14159265358979323846;

// Reference even-odd test over every edge (crossing number of a ray towards +u).
bool BruteContains(const std::vector<Loop>& loops, const Eigen::Vector2d& q) {
  bool inside = false;
  for (const Loop& loop : loops) {
    for (size_t k = 0; k < loop.size(); ++k) {
      const Eigen::Vector2d& a = loop[k];
      const Eigen::Vector2d& b = loop[(k + 1) % loop.size()];
      if ((a.y() > q.y()) != (b.y() > q.y()) &&
          q.x() < a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        inside = !inside;
    }
  }
  return inside;
}

double BruteBoundaryDistance(const std::vector<Loop>& loops, const Eigen::Vector2d& q,
                             const Eigen::Vector2d& scale = Eigen::Vector2d::Ones()) {
  double best = std::numeric_limits<double>::infinity();
  for (const Loop& loop : loops) {
    for (size_t k = 0; k < loop.size(); ++k) {
      const Eigen::Vector2d a = loop[k].cwiseProduct(scale), b = loop[(k + 1) % loop.size()].cwiseProduct(scale);
      const Eigen::Vector2d x = q.cwiseProduct(scale);
      const double t = std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (x - a - t * (b - a)).norm());
    }
  }
  return best;
}

// A star with n spikes around c, radii alternating in [r0, r1] (random), as a closed loop.
Loop Star(const Eigen::Vector2d& c, int n, double r0, double r1, bool clockwise) {
  Loop loop;
  for (int k = 0; k < n; ++k) {
    const double a = (clockwise ? -1.0 : 1.0) * 2 * kPi * k / n;
    const double r = (k % 2 ? r1 : r0) * TestRng().Uniform(0.8, 1.0);
    loop.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return loop;
}

void ExpectAgreesWithBruteForce(const std::vector<Loop>& loops, int samples) {
  const TrimRegion region(loops);
  Eigen::AlignedBox2d box;
  for (const Loop& l : loops)
    for (const auto& p : l) box.extend(p);
  const Eigen::Vector2d lo = box.min() - 0.1 * box.sizes(), hi = box.max() + 0.1 * box.sizes();
  int checked = 0;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector2d q(TestRng().Uniform(lo.x(), hi.x()), TestRng().Uniform(lo.y(), hi.y()));
    const double d = BruteBoundaryDistance(loops, q);
    // Closer than 1e-9 to the boundary the two tests may round differently: not a contract.
    if (d < 1e-9) continue;
    ++checked;
    ASSERT_EQ(region.Contains(q), BruteContains(loops, q)) << "q = " << q.transpose();
    const TrimRegion::BoundaryPoint bp = region.ClosestBoundaryPoint(q);
    // Same segment formula on the same doubles: equal up to rounding.
    ASSERT_NEAR(bp.distance, d, 1e-12 * (1.0 + d)) << "q = " << q.transpose();
    ASSERT_NEAR((bp.uv - q).norm(), d, 1e-12 * (1.0 + d));
  }
  EXPECT_GT(checked, samples * 9 / 10);
}

TEST(TrimRegionTest, RectangleIsABoxTest) {
  const TrimRegion r(std::vector<Loop>{{{0, 0}, {2, 0}, {2, 1}, {0, 1}}});
  EXPECT_TRUE(r.is_rectangle());
  EXPECT_TRUE(r.Contains({1, 0.5}));
  EXPECT_TRUE(r.Contains({2, 1}));  // on the boundary: inside (closed region)
  EXPECT_FALSE(r.Contains({2.1, 0.5}));
  EXPECT_TRUE(r.Contains({2.05, 0.5}, 0.1));
  const TrimRegion::BoundaryPoint bp = r.ClosestBoundaryPoint({1.5, 0.4});
  EXPECT_THAT(bp.uv, EigenNear(Eigen::Vector2d(1.5, 0.0), 1e-15));
  EXPECT_NEAR(bp.distance, 0.4, 1e-15);
}

TEST(TrimRegionTest, FaceWithoutLoopsIsItsDomain) {
  Face face;
  face.uv_domain = Eigen::AlignedBox2d(Eigen::Vector2d(-1, 3), Eigen::Vector2d(4, 5));
  const TrimRegion r(face);
  EXPECT_TRUE(r.is_rectangle());
  EXPECT_TRUE(r.Contains({0, 4}));
  EXPECT_FALSE(r.Contains({0, 2.9}));
  EXPECT_TRUE(TrimRegion().empty());
  EXPECT_FALSE(TrimRegion().Contains({0, 0}));
}

TEST(TrimRegionTest, SquareWithHoleAgreesWithBruteForce) {
  ExpectAgreesWithBruteForce({{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{3, 3}, {3, 6}, {7, 6}, {7, 3}}}, 20000);
}

TEST(TrimRegionTest, ManyEdgedStarsWithHolesAgreeWithBruteForce) {
  // Outer star of 600 edges, two holes of opposite orientations, in an anisotropic box
  // (u in radians, v in mm, as on a cylinder).
  std::vector<Loop> loops = {Star({3, 50}, 600, 2.0, 3.0, false), Star({2.5, 50}, 40, 0.3, 0.6, true),
                             Star({4.2, 52}, 30, 0.2, 0.4, false)};
  for (Loop& l : loops)
    for (auto& p : l) p.y() = 50 + 20 * (p.y() - 50);  // stretch v by 20
  ExpectAgreesWithBruteForce(loops, 20000);
}

TEST(TrimRegionTest, RepeatedClosingPointAndOrientationDoNotMatter) {
  const Loop ccw = {{0, 0}, {4, 0}, {5, 3}, {1, 4}, {0, 0}};
  Loop cw(ccw.rbegin(), ccw.rend());
  const TrimRegion a(std::vector<Loop>{ccw}), b(std::vector<Loop>{cw});
  EXPECT_EQ(a.edges().size(), 4u);
  EXPECT_EQ(b.edges().size(), 4u);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector2d q(TestRng().Uniform(-1, 6), TestRng().Uniform(-1, 5));
    EXPECT_EQ(a.Contains(q), b.Contains(q));
  }
  EXPECT_EQ(a.NextEdge(3), 0);
  EXPECT_EQ(a.PreviousEdge(0), 3);
  EXPECT_EQ(a.NextEdge(1), 2);
}

TEST(TrimRegionTest, ScaledClosestBoundaryPointAgreesWithBruteForce) {
  const std::vector<Loop> loops = {Star({0, 0}, 120, 1.0, 2.0, false)};
  const TrimRegion region(loops);
  const Eigen::Vector2d scale(3.0, 0.25);
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector2d q(TestRng().Uniform(-4, 4), TestRng().Uniform(-4, 4));
    const TrimRegion::BoundaryPoint bp = region.ClosestBoundaryPoint(q, scale);
    const double d = BruteBoundaryDistance(loops, q, scale);
    ASSERT_NEAR(bp.distance, d, 1e-12 * (1.0 + d)) << "q = " << q.transpose();
    ASSERT_NEAR((bp.uv - q).cwiseProduct(scale).norm(), d, 1e-12 * (1.0 + d));
  }
}

TEST(TrimRegionTest, DegenerateLoopsAreIgnored) {
  const TrimRegion r(std::vector<Loop>{{{0, 0}, {1, 1}}, {{0, 0}, {0, 0}, {0, 0}}});
  EXPECT_TRUE(r.empty());
  EXPECT_FALSE(r.Contains({0.5, 0.5}, 1.0));
  EXPECT_EQ(r.ClosestBoundaryPoint({0, 0}).edge, -1);
}

}  // namespace
}  // namespace cadinspect
