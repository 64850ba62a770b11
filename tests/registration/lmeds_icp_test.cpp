#include "registration/lmeds_icp.h"

#include <cmath>
#include <map>
#include <set>

#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(LmedsOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(LmedsOptions().Check(&error)) << error;
  LmedsOptions bad;
  bad.score_quantile = 1.0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_EQ(error, "LmedsOptions::score_quantile = 1, must be in (0, 1)");
}

TEST(Lmeds, RobustScaleIsRousseeuwsFormula) {
  EXPECT_DOUBLE_EQ(RobustScale(4.0, 106), 1.4826 * (1.0 + 5.0 / 100.0) * 2.0);
  // Gaussian residuals: median r^2 of N(0, s) is (0.6745 s)^2, so the scale returns s.
  EXPECT_NEAR(RobustScale(std::pow(0.67449 * 0.3, 2), 1000000), 0.3, 1e-4);
}

TEST(Lmeds, OutlierFreeProbabilities) {
  EXPECT_DOUBLE_EQ(OutlierFreeSampleProbability(0.5, 3), 0.125);
  EXPECT_NEAR(OutlierFreeTrialProbability(0.5, 3, 2), 1.0 - 0.875 * 0.875, 1e-15);
  EXPECT_DOUBLE_EQ(OutlierFreeTrialProbability(1.0, 60, 16), 1.0);
  EXPECT_DOUBLE_EQ(OutlierFreeTrialProbability(0.0, 60, 16), 0.0);
}

TEST(Lmeds, SampleIndicesAreDistinctAndInRange) {
  Rng& rng = testing::TestRng();
  const std::vector<size_t> idx = SampleIndices(1000000, 500, &rng);
  const std::set<size_t> unique(idx.begin(), idx.end());
  EXPECT_EQ(unique.size(), 500u);
  EXPECT_LT(*unique.rbegin(), 1000000u);
  EXPECT_EQ(SampleIndices(5, 10, &rng).size(), 5u);
}

// Large samples walk the permutation itself, small ones a hashed virtual one: the same swaps,
// so the same sample from the same seed (a registration does not depend on which is used).
TEST(Lmeds, SampleIndicesDenseAndSparseAgree) {
  for (size_t k : {size_t{1000}, size_t{200000}, size_t{1000000}}) {
    Rng a(11), b(11);
    const size_t n = 1000000;
    const std::vector<size_t> idx = SampleIndices(n, k, &a);
    std::vector<size_t> reference(k);  // the virtual permutation, by hand
    std::map<size_t, size_t> swapped;
    auto at = [&](size_t i) { return swapped.count(i) ? swapped[i] : i; };
    for (size_t i = 0; i < k; ++i) {
      const size_t j = i + b.UniformIndex(n - i);
      const size_t vi = at(i), vj = at(j);
      reference[i] = vj;
      swapped[j] = vi;
    }
    EXPECT_EQ(idx, reference) << "k " << k;
  }
}

// Half the points lie at known distances 1 .. 50 from the surface, half on it: the median of
// r^2 is the 50th order statistic; pruned at a smaller bound it is reported as infinite.
TEST(Lmeds, QuantileSquaredDistance) {
  const testing::AnalyticSurface plane = testing::MakePlaneOnly();  // z = 20, |x| <= 60, |y| <= 40
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 50; ++i) points.emplace_back(0, 0, 20);
  for (int i = 1; i <= 50; ++i) points.emplace_back(0, 0, 20 + 0.1 * i);
  EXPECT_NEAR(QuantileSquaredDistance(plane, points, RigidTransform(), 0.5), 0.01, 1e-12);
  EXPECT_NEAR(QuantileSquaredDistance(plane, points, RigidTransform(), 0.75), std::pow(0.1 * 26, 2), 1e-12);
  EXPECT_TRUE(std::isinf(QuantileSquaredDistance(plane, points, RigidTransform(), 0.75, 1.0)));
}

// The paper's claim (§4.1): LMedS-ICP is robust where plain least-squares ICP is not. 40 %
// clutter, 3 deg / 2 mm start: plain ICP ends > 0.5 mm off, the LMedS stage within 0.1 mm
// (it only has to hand a pose to the least-squares refinement inside ~2.5 s).
TEST(Lmeds, BeatsPlainIcpUnderClutter) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  testing::ScanSpec spec;
  spec.surface_points = 12000;
  spec.outlier_fraction = 0.4;
  Rng& rng = testing::TestRng();
  const Scan scan = MakeScan(part, spec, &rng);
  const RigidTransform start = testing::RandomPerturbation(3.0, 2.0, &rng);
  IcpOptions plain;
  plain.max_iterations = 100;
  const IcpResult icp = RunIcp(plain, IcpMetric::kPointToPlane, part, scan.points, start);
  EXPECT_GT(ComparePoses(icp.cad_from_scan, RigidTransform(), Eigen::Vector3d::Zero()).translation_mm, 0.5);
  const LmedsResult lmeds = RunLmedsIcp(LmedsOptions(), part, scan.points, scan.points, start, &rng);
  EXPECT_EQ(lmeds.trials, LmedsOptions().num_trials);
  EXPECT_GT(lmeds.improvements, 0);
  EXPECT_LT(lmeds.score_mm2, lmeds.initial_score_mm2);
  const PoseError e = ComparePoses(lmeds.cad_from_scan, RigidTransform(), Eigen::Vector3d::Zero());
  EXPECT_LT(e.translation_mm, 0.1);
  EXPECT_LT(e.rotation_deg, 0.1);
}

}  // namespace
}  // namespace cadinspect
