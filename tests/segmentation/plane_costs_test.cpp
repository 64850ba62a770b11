#include "segmentation/plane_costs.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "common/rng.h"

namespace cadinspect::local_fit {
namespace {

// The costs must equal, to the bit, the scalar sum term by term in neighbour order (the
// labels of FitLocalSurface depend on which hypothesis is cheapest, ties included).
TEST(PlaneHypothesisCosts, EqualTheScalarSumsToTheBit) {
  Rng rng(7);
  for (size_t hypotheses : {size_t{1}, size_t{2}, size_t{5}, size_t{67}}) {
    const size_t padded = (hypotheses + kPlaneCostBlock - 1) / kPlaneCostBlock * kPlaneCostBlock;
    std::vector<double> nx(padded, 0.0), ny(padded, 0.0), nz(padded, 0.0), cost(padded, -1.0);
    for (size_t h = 0; h < hypotheses; ++h) {
      const Eigen::Vector3d n = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
      nx[h] = n.x();
      ny[h] = n.y();
      nz[h] = n.z();
    }
    // Offsets of ~1 mm and band limits of ~0.06-0.2 mm: some terms saturate at 1, some not.
    const size_t m = 23;
    std::vector<double> x(m), y(m), z(m), inv_limit(m);
    for (size_t i = 0; i < m; ++i) {
      x[i] = rng.Uniform(-1.0, 1.0);
      y[i] = rng.Uniform(-1.0, 1.0);
      z[i] = rng.Normal(0.0, 0.05);
      inv_limit[i] = 1.0 / rng.Uniform(0.06, 0.2);
    }
    PlaneHypothesisCosts(nx.data(), ny.data(), nz.data(), hypotheses, x.data(), y.data(), z.data(),
                         inv_limit.data(), m, cost.data());
    int saturated = 0;
    for (size_t h = 0; h < hypotheses; ++h) {
      double expected = 0.0;
      for (size_t i = 0; i < m; ++i) {
        const double t = (x[i] * nx[h] + y[i] * ny[h] + z[i] * nz[h]) * inv_limit[i];
        saturated += t * t >= 1.0;
        expected += std::min(t * t, 1.0);
      }
      EXPECT_EQ(cost[h], expected) << "hypothesis " << h << " of " << hypotheses;
    }
    EXPECT_GT(saturated, 0);  // the clamp is exercised
  }
}

TEST(PlaneHypothesisCosts, NoNeighboursCostNothing) {
  std::vector<double> n(kPlaneCostBlock, 0.5), cost(kPlaneCostBlock, -1.0);
  PlaneHypothesisCosts(n.data(), n.data(), n.data(), 1, nullptr, nullptr, nullptr, nullptr, 0, cost.data());
  EXPECT_EQ(cost[0], 0.0);
}

}  // namespace
}  // namespace cadinspect::local_fit
