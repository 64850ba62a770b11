#include "reports/histogram.h"

#include <cmath>
#include <numeric>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(HistogramOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(HistogramOptions().Check(&error)) << error;
  HistogramOptions o;
  o.target_bins = 1;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("target_bins"));
}

// Index of the bin whose left edge is v (within rounding), or -1.
long EdgeIndex(const Histogram& h, double v) {
  const double u = (v - h.lower_edge_mm) / h.bin_width_mm;
  return std::fabs(u - std::round(u)) < 1e-9 ? std::lround(u) : -1;
}

TEST(Histogram, BandLimitsAreBinEdgesAndCountsAddUp) {
  std::vector<double> values;
  for (int i = 0; i <= 400; ++i) values.push_back(-0.25 + 0.5 * i / 400.0);  // -0.25 .. +0.25
  values.push_back(std::nan(""));
  const Histogram h = ComputeHistogram(values, -0.2, 0.3);
  EXPECT_GE(EdgeIndex(h, -0.2), 0);
  EXPECT_GE(EdgeIndex(h, 0.3), 0);
  const uint64_t sum = std::accumulate(h.counts.begin(), h.counts.end(), uint64_t{0});
  EXPECT_EQ(h.total, 401u);
  EXPECT_EQ(sum + h.below + h.above, 401u);
  EXPECT_EQ(h.below + h.above, 0u);  // the range covers all values (within 5 band widths)
  EXPECT_LE(h.lower_edge_mm, -0.25);
  EXPECT_GE(h.upper_edge_mm(), 0.25);
}

TEST(Histogram, EdgeValuesFollowTheToleranceConvention) {
  // Values exactly on the band limits are in tolerance: they land in the in-band bins.
  const std::vector<double> values = {-0.1, 0.1};
  const Histogram h = ComputeHistogram(values, -0.1, 0.1);
  const long lower = EdgeIndex(h, -0.1), upper = EdgeIndex(h, 0.1);
  ASSERT_GE(lower, 0);
  ASSERT_GT(upper, lower);
  EXPECT_EQ(h.counts[static_cast<size_t>(lower)], 1u);
  EXPECT_EQ(h.counts[static_cast<size_t>(upper - 1)], 1u);
}

TEST(Histogram, KnownCountsPerBin) {
  // Band [-0.1, 0.1]: 10 values in the middle of the band and 3 far beyond +5 band widths.
  std::vector<double> values(10, 0.0005);
  values.push_back(5.0);
  values.push_back(6.0);
  values.push_back(-7.0);
  const Histogram h = ComputeHistogram(values, -0.1, 0.1);
  EXPECT_EQ(h.above, 2u);
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.MaxCount(), 10u);
  // Range clipped at five band widths (0.2 mm each) beyond the band.
  EXPECT_NEAR(h.lower_edge_mm, -1.1, 1e-9);
  EXPECT_NEAR(h.upper_edge_mm(), 1.1, 1e-9);
}

TEST(Histogram, CsvIsDeterministicAndComplete) {
  const std::vector<double> values = {-0.3, 0.0, 0.05, 0.2};
  const Histogram h = ComputeHistogram(values, -0.1, 0.1);
  const std::string csv = FormatHistogramsCsv({7}, {h});
  EXPECT_EQ(csv, FormatHistogramsCsv({7}, {h}));
  EXPECT_EQ(csv.rfind("face_id,bin_lower_mm,bin_upper_mm,count,in_band\n", 0), 0u);
  size_t rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows, 1 + h.counts.size());  // header + one per bin (nothing outside the range)
  const std::string dir = testing::MakeTempDir();
  ASSERT_TRUE(WriteHistogramsCsv(dir + "/histograms.csv", {7}, {h}).ok());
  EXPECT_EQ(testing::ReadFile(dir + "/histograms.csv"), csv);
}

TEST(Histogram, RenderedBarsUseTheScaleColours) {
  std::vector<double> values(50, 0.0);
  values.insert(values.end(), 50, 0.25);
  const Histogram h = ComputeHistogram(values, -0.1, 0.1);
  ColourScaleOptions o;
  const ColourScale scale(o);
  const RgbImage img = RenderHistogram(h, scale, 400, 200, "face 1");
  ASSERT_EQ(img.width, 400);
  // Count pixels of the in-band colour of 0 and of the excess colour of 0.25: both bars show.
  size_t in_band = 0, excess = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      in_band += img.At(x, y) == scale.Colour(0.0);
      excess += img.At(x, y) == scale.Colour(0.25);
    }
  }
  EXPECT_GT(in_band, 100u);
  EXPECT_GT(excess, 100u);
}

}  // namespace
}  // namespace cadinspect
