#include "reports/report_images.h"

#include <filesystem>

#include "tests/reports/synthetic_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

const testing::SyntheticPart& Part() {
  static const testing::SyntheticPart part = testing::MakeSyntheticPart(3, 2, 20000);
  return part;
}

TEST(ReportImageOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ReportImageOptions().Check(&error)) << error;
  ReportImageOptions o;
  o.closeup.width_px = 10;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("width_px"));
}

TEST(MapBetweenScales, KeepsTheStepOfEveryValue) {
  ColourScaleOptions a, b;
  a.lower_mm = -0.05, a.upper_mm = 0.08, a.display_min_mm = -0.3, a.display_max_mm = 0.4;
  b.lower_mm = -0.1, b.upper_mm = 0.1, b.display_min_mm = -0.5, b.display_max_mm = 0.5;
  const ColourScale from(a), to(b);
  for (double d = -0.6; d <= 0.6; d += 0.0025) {
    EXPECT_EQ(to.StepIndex(MapBetweenScales(d, from, to)), from.StepIndex(d)) << d;
  }
  for (double edge : from.Edges()) EXPECT_EQ(to.StepIndex(MapBetweenScales(edge, from, to)), from.StepIndex(edge)) << edge;
}

TEST(RenderReportImages, OverviewPixelHasTheColourOfThePointAgainstItsOwnBand) {
  const testing::SyntheticPart& part = Part();
  const InspectionResult& r = part.result;
  ReportImages images;
  ASSERT_TRUE(RenderReportImages(r, &part.model.mesh, ReportImageOptions(), &images).ok());
  // Face 1 has its own band (-0.05 / +0.08): its points must show the colour of their
  // deviation on face 1's scale, whatever the legend's reference band. The points are drawn
  // in scan order with a depth test, so check the visible winner of each pixel: a point whose
  // pixel no later nearer point overwrote. Use the top view, where every top point is at z ~ 0.
  const FaceResult& face = r.faces[0];
  ASSERT_NE(face.tolerance.upper_mm, images.overview_scale.options().upper_mm);
  const ColourScale own = FaceColourScale(face, 3, 2);
  ColourScaleOptions fixed = own.options();
  fixed.display_min_mm = fixed.lower_mm - 2 * (fixed.upper_mm - fixed.lower_mm);
  fixed.display_max_mm = fixed.upper_mm + 2 * (fixed.upper_mm - fixed.lower_mm);
  const ColourScale face_scale(fixed);
  size_t checked = 0, agree = 0;
  for (size_t i = 0; i < r.points.size(); ++i) {
    const PointRecord& p = r.points[i];
    if (p.face_id != 1 || p.status == PointStatus::kOutlier) continue;
    const Eigen::Vector3d s = images.top.camera.Project(p.p_in_cad);
    ++checked;
    agree += images.top.image.At(static_cast<int>(s.x()), static_cast<int>(s.y())) == face_scale.Colour(p.deviation_mm);
  }
  ASSERT_GT(checked, 500u);
  // Splats of neighbouring points overlap (3 x 3 px at ~4 px/mm, ~7 points/mm^2), so a pixel
  // may show a neighbour's colour; neighbours share the step unless near a step edge. With
  // sigma 0.02 mm and steps 0.065 mm wide, the large majority agree.
  EXPECT_GT(static_cast<double>(agree) / checked, 0.8);
}

TEST(RenderReportImages, WorstPointOfEveryFaceIsInsideItsCloseUp) {
  const testing::SyntheticPart& part = Part();
  ReportImages images;
  ReportImageOptions options;
  ASSERT_TRUE(RenderReportImages(part.result, &part.model.mesh, options, &images).ok());
  size_t with_closeup = 0;
  for (const FaceImages& f : images.faces) {
    if (!f.has_closeup) continue;
    ++with_closeup;
    const Eigen::Vector3d s = f.closeup.camera.Project(part.result.points[f.worst_point].p_in_cad);
    EXPECT_GE(s.x(), 0) << f.face_id;
    EXPECT_LT(s.x(), options.closeup.width_px - options.closeup.legend_width_px) << f.face_id;
    EXPECT_GE(s.y(), 0) << f.face_id;
    EXPECT_LT(s.y(), options.closeup.height_px) << f.face_id;
    EXPECT_GT(f.whisker_factor, 0.0);
  }
  EXPECT_EQ(with_closeup, 10u);  // 6 tiles + 4 sides; the bottom is not inspected
  // The dent face's worst point is the bottom of the dent: about -0.3 mm.
  for (const FaceImages& f : images.faces) {
    if (f.face_id == part.dent_face) EXPECT_LT(f.worst_deviation_mm, -0.25);
    if (f.face_id == part.bump_face) EXPECT_GT(f.worst_deviation_mm, 0.25);
  }
}

TEST(WriteReportImages, WritesPngsAndHistogramsCsvDeterministically) {
  const testing::SyntheticPart& part = Part();
  ReportImages a, b;
  ASSERT_TRUE(RenderReportImages(part.result, &part.model.mesh, ReportImageOptions(), &a).ok());
  ASSERT_TRUE(RenderReportImages(part.result, &part.model.mesh, ReportImageOptions(), &b).ok());
  const std::string da = testing::MakeTempDir() + "/a", db = testing::MakeTempDir() + "/b";
  ASSERT_TRUE(WriteReportImages(a, da).ok());
  ASSERT_TRUE(WriteReportImages(b, db).ok());
  for (const char* name : {"iso.png", "top.png", "front.png", "face_1.png", "face_1_histogram.png", "histograms.csv"}) {
    ASSERT_TRUE(std::filesystem::exists(da + "/" + name)) << name;
    EXPECT_EQ(testing::ReadFile(da + "/" + name), testing::ReadFile(db + "/" + name)) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(da + "/face_11.png"));  // the bottom is not inspected
}

}  // namespace
}  // namespace cadinspect
