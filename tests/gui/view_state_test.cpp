#include "gui/view_state.h"

#include "tests/gui/synthetic_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(ViewSettings, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ViewSettings{}.Check(&error)) << error;
}

TEST(ViewSettings, RejectsReversedInterval) {
  ViewSettings s;
  s.lower_mm = 0.2;
  s.upper_mm = 0.1;
  std::string error;
  EXPECT_FALSE(s.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("lower_mm"));
}

TEST(ViewState, WholePartCountsAgainstFaceBands) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  EXPECT_EQ(state.counts().shown, r.points.size());
  EXPECT_EQ(state.counts().in_band, 1600u);
  EXPECT_EQ(state.counts().above, 1600u);
  EXPECT_EQ(state.counts().below, 0u);
  EXPECT_EQ(state.counts().no_data, 10u);
}

TEST(ViewState, NarrowingTheIntervalRecountsAndRecolours) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  ViewSettings s = state.settings();
  // [-0.03, +0.03]: of face 1's deviations {-0.05, 0, +0.05} (a third each) only 0 stays in.
  s.lower_mm = -0.03;
  s.upper_mm = 0.03;
  s.use_face_bands = false;
  ASSERT_TRUE(state.SetSettings(s));
  const size_t zeros = std::count_if(r.points.begin(), r.points.end(),
                                     [](const PointRecord& p) { return p.face_id == 1 && p.deviation_mm == 0.0; });
  const size_t below = std::count_if(r.points.begin(), r.points.end(),
                                     [](const PointRecord& p) { return p.face_id == 1 && p.deviation_mm < 0.0; });
  EXPECT_EQ(state.counts().in_band, zeros);
  EXPECT_EQ(state.counts().below, below);
  EXPECT_EQ(state.counts().above, 1600u + (1600u - zeros - below));
  // Every shown point's colour is the scale's colour of its deviation.
  for (size_t k = 0; k < state.shown().size(); ++k) {
    const PointRecord& p = r.points[state.shown()[k]];
    if (p.status != PointStatus::kUnlabelled) ASSERT_EQ(state.colours()[k], state.scale().Colour(p.deviation_mm));
  }
}

TEST(ViewState, ThresholdSplitsAtTheValue) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  ViewSettings s = state.settings();
  s.mode = ColourScaleMode::kThreshold;
  s.threshold_mm = 0.0;
  ASSERT_TRUE(state.SetSettings(s));
  // At or above 0: face 1's 0 and +0.05 points and all of face 2.
  const size_t negative = std::count_if(r.points.begin(), r.points.end(),
                                        [](const PointRecord& p) { return p.face_id == 1 && p.deviation_mm < 0; });
  EXPECT_EQ(state.counts().in_band, negative);
  EXPECT_EQ(state.counts().above, 3200u - negative);
}

TEST(ViewState, SelectingAFaceShowsOnlyItsPoints) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  state.SelectFace(2);
  EXPECT_EQ(state.counts().shown, 1600u);
  for (size_t i : state.shown()) EXPECT_EQ(r.points[i].face_id, 2);
  EXPECT_EQ(state.settings().lower_mm, -0.1);
  EXPECT_EQ(state.settings().upper_mm, 0.1);
}

TEST(ViewState, HideOutliersDropsPointsWithoutDeviation) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  ViewSettings s = state.settings();
  s.hide_outliers = true;
  ASSERT_TRUE(state.SetSettings(s));
  EXPECT_EQ(state.counts().shown, 3200u);
  EXPECT_EQ(state.counts().no_data, 0u);
}

TEST(ViewState, SegmentsOfWorstPointsAreMagnified) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  ViewSettings s = state.settings();
  s.show_segments = true;
  s.segment_worst_n = 50;
  s.segment_magnification = 10.0;
  ASSERT_TRUE(state.SetSettings(s));
  ASSERT_EQ(state.segment_points().size(), 50u);
  // The worst |deviation| is face 2's +0.25 mm: all 50 segments are on face 2, 2.5 mm long.
  for (size_t i : state.segment_points()) {
    EXPECT_EQ(r.points[i].face_id, 2);
    EXPECT_NEAR((state.SegmentEnd(i) - r.points[i].foot_in_cad).norm(), 10.0 * testing::kFace2DeviationMm, 1e-12);
  }
}

TEST(ViewState, ShownDeviationsAreTheHistogramValues) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  // Whole part: the 3200 labelled points' deviations in scan order, not the 10 outliers.
  std::vector<double> expected;
  for (const PointRecord& p : r.points) {
    if (p.face_id > 0) expected.push_back(p.deviation_mm);
  }
  EXPECT_EQ(state.shown_deviations(), expected);
  state.SelectFace(2);
  EXPECT_EQ(state.shown_deviations(), std::vector<double>(1600, testing::kFace2DeviationMm));
}

// Interval edits reuse the shown points and segments; the result must be what a fresh state
// computes for the same settings, on a result large enough for the parallel recolouring to
// split the work (2 x 300 x 300 points).
TEST(ViewState, EditedStateEqualsAFreshOne) {
  const InspectionResult r = testing::MakeSyntheticResult(300);
  ViewState edited(r);
  ViewSettings s = edited.settings();
  s.show_segments = true;
  s.segment_worst_n = 50;
  for (double half_width : {0.2, 0.03, 0.07}) {
    s.lower_mm = -half_width;
    s.upper_mm = half_width;
    s.use_face_bands = false;
    ASSERT_TRUE(edited.SetSettings(s));
  }
  ViewState fresh(r);
  ASSERT_TRUE(fresh.SetSettings(s));
  EXPECT_EQ(edited.shown(), fresh.shown());
  EXPECT_EQ(edited.colours(), fresh.colours());
  EXPECT_EQ(edited.segment_points(), fresh.segment_points());
  // Known truth for [-0.07, +0.07]: face 1's -0.05 / 0 / +0.05 are in, face 2's +0.25 above.
  EXPECT_EQ(edited.counts().in_band, 90000u);
  EXPECT_EQ(edited.counts().above, 90000u);
  EXPECT_EQ(edited.counts().below, 0u);
  EXPECT_EQ(edited.counts().no_data, 10u);
}

TEST(ViewState, ReportsCarryTheFig7Counts) {
  const InspectionResult r = testing::MakeSyntheticResult();
  ViewState state(r);
  const std::string report = state.FaceReport(2);
  EXPECT_THAT(report, ::testing::HasSubstr("FACE 2"));
  EXPECT_THAT(report, ::testing::HasSubstr("Number of points:          1600"));
  EXPECT_THAT(state.PointReport(1), ::testing::HasSubstr("+0.2500"));
}

}  // namespace
}  // namespace cadinspect
