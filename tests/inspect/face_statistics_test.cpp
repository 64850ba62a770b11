#include "inspect/face_statistics.h"

#include <algorithm>
#include <cmath>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::TestRng;

TEST(SortedPercentile, Type7Interpolation) {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(SortedPercentile(v, 0.5), 50.0);
  EXPECT_DOUBLE_EQ(SortedPercentile(v, 0.01), 1.0);
  EXPECT_NEAR(SortedPercentile(v, 0.001), 0.1, 1e-12);
  EXPECT_NEAR(SortedPercentile(v, 0.999), 99.9, 1e-12);
  EXPECT_DOUBLE_EQ(SortedPercentile({3.0, 1.0 + 3.0}, 0.5), 3.5);
  EXPECT_TRUE(std::isnan(SortedPercentile({}, 0.5)));
}

TEST(SelectForPercentiles, GivesTheSortedOrderStatistics) {
  // Selection must give every percentile bit for bit what a full sort gives, at sizes where
  // h = (n - 1) q falls on and between ranks, with ties.
  Rng& rng = TestRng();
  const std::vector<double> qs = {0.0, 0.001, 0.01, 0.05, 0.5, 0.95, 0.99, 0.999, 1.0};
  for (size_t n : {size_t{1}, size_t{2}, size_t{3}, size_t{10}, size_t{1001}, size_t{54321}}) {
    std::vector<double> values(n);
    for (double& v : values) v = std::round(rng.Normal(0.0, 1.0) * 50.0) / 10.0;  // many ties
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    SelectForPercentiles(&values, qs);
    for (double q : qs) EXPECT_EQ(SortedPercentile(values, q), SortedPercentile(sorted, q)) << "n " << n << " q " << q;
  }
}

TEST(ComputeDeviationStatistics, PaperFigure7CountsAndMoments) {
  // 0..100 um in steps of 1 um (101 points) plus three outliers beyond 0.5 mm and a NaN.
  std::vector<double> d;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= 100; ++i) {
    d.push_back(0.001 * i);
    p.emplace_back(i, 0, 0);
  }
  for (double o : {0.8, -0.7, 2.0, std::nan("")}) {
    d.push_back(o);
    p.emplace_back(-1, -1, -1);
  }
  const DeviationStatistics s = ComputeDeviationStatistics(d, p, {}, -0.01, 0.09, 0.5, 200.0, 0.75);
  EXPECT_EQ(s.points, 105);
  EXPECT_EQ(s.outliers, 4);
  EXPECT_EQ(s.non_outliers, 101);
  // Closed forms for 0, 1, ..., 100 um: mean 50 um, unbiased variance 101*102/12 um^2 = 858.5 um^2.
  EXPECT_NEAR(s.mean_mm, 0.050, 1e-15);
  EXPECT_NEAR(s.variance_mm2, 858.5e-6, 1e-15);
  EXPECT_NEAR(s.sigma_mm, std::sqrt(858.5e-6), 1e-15);
  EXPECT_DOUBLE_EQ(s.min_mm, 0.0);
  EXPECT_DOUBLE_EQ(s.max_mm, 0.1);
  EXPECT_NEAR(s.median_mm, 0.05, 1e-15);
  EXPECT_NEAR(s.p1_mm, 0.001, 1e-15);
  EXPECT_NEAR(s.p5_mm, 0.005, 1e-15);
  EXPECT_NEAR(s.p95_mm, 0.095, 1e-15);
  EXPECT_NEAR(s.p99_9_mm, 0.0999, 1e-15);
  // RMS^2 = sum i^2 / 101 um^2 = 100*101*201/6/101 = 3350 um^2.
  EXPECT_NEAR(s.rms_mm, std::sqrt(3350e-6), 1e-15);
  // Band [-0.01, 0.09]: 10 points (91..100 um) above, none below.
  EXPECT_EQ(s.above_band, 10);
  EXPECT_EQ(s.below_band, 0);
  EXPECT_NEAR(s.percent_in_band, 100.0 * 91 / 101, 1e-12);
  EXPECT_NEAR(s.cp, 0.1 / (6 * s.sigma_mm), 1e-12);
  EXPECT_NEAR(s.cpk, 0.04 / (3 * s.sigma_mm), 1e-12);
  // Worst excess is the 100 um point at x = 100; worst deficit the 0 um point at x = 0.
  ASSERT_TRUE(s.worst_excess.valid);
  EXPECT_EQ(s.worst_excess.point_index, 100u);
  EXPECT_THAT(s.worst_excess.point_in_cad, EigenNear(Eigen::Vector3d(100, 0, 0), 0.0));
  EXPECT_EQ(s.worst_deficit.point_index, 0u);
  // Excess 1..10 um over the band: mean 5.5 um; volume = 200 mm^2 * 10/101 * 0.0055 mm.
  EXPECT_NEAR(s.mean_excess_mm, 0.0055, 1e-15);
  EXPECT_NEAR(s.excess_volume_mm3, 200.0 * 10.0 / 101.0 * 0.0055, 1e-12);
  EXPECT_EQ(s.area_mm2, 200.0);
  EXPECT_EQ(s.coverage, 0.75);
}

TEST(ComputeDeviationStatistics, IndicesLocateExtremes) {
  const DeviationStatistics s =
      ComputeDeviationStatistics({0.01, -0.2, 0.3}, {}, {7, 8, 9}, -0.1, 0.1, 1.0, 1.0, 1.0);
  EXPECT_EQ(s.worst_excess.point_index, 9u);
  EXPECT_EQ(s.worst_deficit.point_index, 8u);
  EXPECT_EQ(s.below_band, 1);
  EXPECT_EQ(s.above_band, 1);
}

TEST(ComputeDeviationStatistics, GaussianSampleMatchesItsLaw) {
  // 200 000 draws of N(0.01, 0.025^2): standard errors are sigma/sqrt(n) = 5.6e-5 mm for the
  // mean and sigma/sqrt(2n) = 4e-5 mm for sigma; 5 standard errors bound each check.
  std::vector<double> d;
  for (int i = 0; i < 200000; ++i) d.push_back(TestRng().Normal(0.01, 0.025));
  const DeviationStatistics s = ComputeDeviationStatistics(d, {}, {}, -0.1, 0.1, 1.0, 1.0, 1.0);
  EXPECT_NEAR(s.mean_mm, 0.01, 5 * 5.6e-5);
  EXPECT_NEAR(s.sigma_mm, 0.025, 5 * 4e-5);
  // Median and quantiles of the normal law: p95 = mean + 1.645 sigma; the sample quantile's
  // standard error is sqrt(p(1-p)/n)/phi(z) sigma = 1.1e-4 mm.
  EXPECT_NEAR(s.median_mm, 0.01, 5 * 7e-5);
  EXPECT_NEAR(s.p95_mm, 0.01 + 1.6449 * 0.025, 5 * 1.1e-4);
  // Cp = 0.2 / (6 sigma): 5 standard errors of sigma (0.8 %) move it by 0.011.
  EXPECT_NEAR(s.cp, 0.2 / (6 * 0.025), 0.012);
}

TEST(ComputeDeviationStatistics, EmptyAndAllOutliers) {
  const DeviationStatistics e = ComputeDeviationStatistics({}, {}, {}, -0.1, 0.1, 1.0, 5.0, 0.0);
  EXPECT_EQ(e.points, 0);
  EXPECT_TRUE(std::isnan(e.mean_mm));
  EXPECT_FALSE(e.worst_excess.valid);
  const DeviationStatistics o = ComputeDeviationStatistics({3.0, -3.0}, {}, {}, -0.1, 0.1, 1.0, 5.0, 0.0);
  EXPECT_EQ(o.outliers, 2);
  EXPECT_EQ(o.non_outliers, 0);
  EXPECT_TRUE(std::isnan(o.percent_in_band));
}

TEST(ComputeDeviationStatistics, SinglePointHasZeroVarianceAndNoCp) {
  const DeviationStatistics s = ComputeDeviationStatistics({0.02}, {}, {}, -0.1, 0.1, 1.0, 1.0, 1.0);
  EXPECT_EQ(s.variance_mm2, 0.0);
  EXPECT_TRUE(std::isnan(s.cp));
  EXPECT_DOUBLE_EQ(s.median_mm, 0.02);
}

}  // namespace
}  // namespace cadinspect
