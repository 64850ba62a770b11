#include "reports/render.h"

#include <cmath>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// A 100 x 100 x 20 mm box [0,100]^2 x [-20, 0], outward-wound triangles, face ids: 1 top
// (z = 0), 2 bottom, 3..6 sides.
Mesh Box() {
  Mesh m;
  m.vertices = {{0, 0, -20}, {100, 0, -20}, {100, 100, -20}, {0, 100, -20},
                {0, 0, 0},   {100, 0, 0},   {100, 100, 0},   {0, 100, 0}};
  auto quad = [&m](int a, int b, int c, int d, int face) {
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
    m.triangle_face_id.push_back(face);
    m.triangle_face_id.push_back(face);
  };
  quad(4, 5, 6, 7, 1);  // top, +z
  quad(0, 3, 2, 1, 2);  // bottom, -z
  quad(0, 1, 5, 4, 3);  // -y
  quad(1, 2, 6, 5, 4);  // +x
  quad(2, 3, 7, 6, 5);  // +y
  quad(3, 0, 4, 7, 6);  // -x
  return m;
}

struct Fixture {
  Mesh mesh = Box();
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> feet;
  std::vector<double> deviation;
  std::vector<int> face;
  ColourMapScene Scene() const {
    ColourMapScene s;
    s.mesh = &mesh;
    s.points = points;
    s.deviation_mm = deviation;
    s.foot_points = feet;
    s.point_face_id = face;
    return s;
  }
  void Add(const Eigen::Vector3d& foot, const Eigen::Vector3d& normal, double dev, int f) {
    feet.push_back(foot);
    points.push_back(foot + dev * normal);
    deviation.push_back(dev);
    face.push_back(f);
  }
};

ColourScale Band() {
  ColourScaleOptions o;
  o.lower_mm = -0.1;
  o.upper_mm = 0.1;
  o.display_min_mm = -0.4;
  o.display_max_mm = 0.4;
  return ColourScale(o);
}

TEST(RenderOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(RenderOptions().Check(&error)) << error;
  RenderOptions o;
  o.legend_width_px = 5000;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("legend_width_px"));
}

TEST(StandardView, StringRoundTrip) {
  for (StandardView v : {StandardView::kIso, StandardView::kTop, StandardView::kFront, StandardView::kCloseUp}) {
    StandardView back;
    ASSERT_TRUE(FromString(ToString(v), &back));
    EXPECT_EQ(back, v);
  }
}

TEST(RenderColourMap, PixelUnderPointHasTheScaleColour) {
  Fixture f;
  // Deviations across every step, including material missing (points inside the box, which
  // must still be visible above the CAD surface drawn behind them).
  const std::vector<double> devs = {-0.5, -0.3, -0.15, -0.05, 0.0, 0.05, 0.15, 0.3, 0.5};
  for (size_t i = 0; i < devs.size(); ++i) f.Add({10.0 + 10.0 * i, 50, 0}, Eigen::Vector3d::UnitZ(), devs[i], 1);
  const ColourScale scale = Band();
  for (StandardView view : {StandardView::kTop, StandardView::kIso}) {
    ViewSpec spec;
    spec.view = view;
    RenderOptions options;
    options.draw_axes = false;
    RenderedView out;
    ASSERT_TRUE(RenderColourMap(f.Scene(), scale, spec, options, &out).ok());
    EXPECT_EQ(out.points_drawn, devs.size());
    for (size_t i = 0; i < devs.size(); ++i) {
      const Eigen::Vector3d s = out.camera.Project(f.points[i]);
      EXPECT_EQ(out.image.At(static_cast<int>(s.x()), static_cast<int>(s.y())), scale.Colour(devs[i]))
          << ToString(view) << " deviation " << devs[i];
    }
  }
}

TEST(RenderColourMap, PointsOnTheHiddenSideAreNotDrawn) {
  Fixture f;
  f.Add({50, 50, -20}, -Eigen::Vector3d::UnitZ(), 0.0, 2);  // on the bottom, seen from the top
  RenderedView out;
  ViewSpec spec;
  spec.view = StandardView::kTop;
  ASSERT_TRUE(RenderColourMap(f.Scene(), Band(), spec, RenderOptions(), &out).ok());
  EXPECT_EQ(out.points_drawn, 0u);
  const Eigen::Vector3d s = out.camera.Project(f.points[0]);
  const Rgb c = out.image.At(static_cast<int>(s.x()), static_cast<int>(s.y()));
  EXPECT_TRUE(c.r == c.g && c.g == c.b) << "expected the grey CAD top face, got " << ToHex(c);
}

TEST(RenderColourMap, CloseUpContainsTheWorstPointAndItsWhisker) {
  Fixture f;
  for (int i = 0; i < 20; ++i) f.Add({5.0 * i, 100, -10}, Eigen::Vector3d::UnitY(), 0.01, 5);
  f.Add({70, 100, -10}, Eigen::Vector3d::UnitY(), 0.35, 5);  // worst point of face 5
  const size_t worst = f.points.size() - 1;
  ViewSpec spec;
  spec.view = StandardView::kCloseUp;
  spec.centre_in_cad = f.points[worst];
  spec.half_width_mm = 15.0;
  spec.view_direction = -LocalFaceNormal(f.mesh, 5, f.points[worst], 20.0);
  spec.only_face_id = 5;
  spec.whisker_points = {worst};
  spec.whisker_factor = 20.0;
  spec.marked_points = {worst};
  RenderOptions options;
  RenderedView out;
  ASSERT_TRUE(RenderColourMap(f.Scene(), Band(), spec, options, &out).ok());
  const Eigen::Vector3d s = out.camera.Project(f.points[worst]);
  EXPECT_GE(s.x(), 0);
  EXPECT_LT(s.x(), options.width_px - options.legend_width_px);
  EXPECT_GE(s.y(), 0);
  EXPECT_LT(s.y(), options.height_px);
  // Looking straight at the face, the worst point sits at the image centre.
  EXPECT_NEAR(s.x(), out.camera.centre_x_px, 1e-9);
  EXPECT_NEAR(s.y(), out.camera.centre_y_px, 1e-9);
  EXPECT_EQ(out.image.At(static_cast<int>(s.x()), static_cast<int>(s.y())), Band().Colour(0.35));
}

TEST(RenderColourMap, WhiskerIsDrawnMagnified) {
  Fixture f;
  f.Add({50, 50, 0}, Eigen::Vector3d::UnitZ(), 0.3, 1);
  ViewSpec spec;
  spec.view = StandardView::kFront;  // sees the +z deviation side-on
  spec.whisker_points = {0};
  spec.whisker_factor = 50.0;  // 0.3 mm drawn as 15 mm
  RenderOptions options;
  options.draw_axes = false;
  RenderedView out;
  ASSERT_TRUE(RenderColourMap(f.Scene(), Band(), spec, options, &out).ok());
  const Eigen::Vector3d mid = out.camera.Project(Eigen::Vector3d(50, 50, 7.5));
  const Rgb c = out.image.At(static_cast<int>(std::lround(mid.x() - 0.5)), static_cast<int>(mid.y()));
  EXPECT_LT(static_cast<int>(c.r) + c.g + c.b, 3 * 160) << "no dark whisker at the midpoint: " << ToHex(c);
}

TEST(RenderColourMap, LegendShowsEveryStepColour) {
  Fixture f;
  const ColourScale scale = Band();
  RenderOptions options;
  RenderedView out;
  ASSERT_TRUE(RenderColourMap(f.Scene(), scale, ViewSpec(), options, &out).ok());
  for (const ColourStep& step : scale.steps()) {
    bool found = false;
    for (int y = 0; y < out.image.height && !found; ++y) {
      for (int x = options.width_px - options.legend_width_px; x < options.width_px && !found; ++x)
        found = out.image.At(x, y) == step.colour;
    }
    EXPECT_TRUE(found) << step.role << " " << ToHex(step.colour);
  }
}

TEST(RenderColourMap, DeterministicBytesAndStrideSubsampling) {
  Fixture f;
  for (int i = 0; i < 1000; ++i) f.Add({0.1 * i, 0.1 * i, 0}, Eigen::Vector3d::UnitZ(), 0.001 * (i % 300), 1);
  RenderOptions options;
  options.max_points = 100;
  RenderedView a, b;
  ASSERT_TRUE(RenderColourMap(f.Scene(), Band(), ViewSpec(), options, &a).ok());
  ASSERT_TRUE(RenderColourMap(f.Scene(), Band(), ViewSpec(), options, &b).ok());
  EXPECT_EQ(a.points_considered, 100u);  // every 10th point
  EXPECT_EQ(a.image.pixels, b.image.pixels);
  std::vector<uint8_t> pa, pb;
  ASSERT_TRUE(EncodePng(a.image, &pa).ok());
  ASSERT_TRUE(EncodePng(b.image, &pb).ok());
  EXPECT_EQ(pa, pb);
  const std::string dir = testing::MakeTempDir();
  ASSERT_TRUE(WritePng(a.image, dir + "/iso.png").ok());
  EXPECT_EQ(testing::ReadFile(dir + "/iso.png"), std::string(pa.begin(), pa.end()));
}

TEST(RenderColourMap, RejectsMismatchedArrays) {
  Fixture f;
  f.Add({50, 50, 0}, Eigen::Vector3d::UnitZ(), 0.0, 1);
  f.deviation.clear();
  RenderedView out;
  EXPECT_EQ(RenderColourMap(f.Scene(), Band(), ViewSpec(), RenderOptions(), &out).code(), StatusCode::kInvalidArgument);
}

TEST(LocalFaceNormal, IsTheOutwardNormal) {
  const Mesh m = Box();
  EXPECT_THAT(LocalFaceNormal(m, 1, {50, 50, 0}, 10.0), EigenNear(Eigen::Vector3d(0, 0, 1), 1e-12));
  EXPECT_THAT(LocalFaceNormal(m, 4, {100, 50, -10}, 10.0), EigenNear(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_EQ(LocalFaceNormal(m, 99, {0, 0, 0}, 10.0), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace cadinspect
