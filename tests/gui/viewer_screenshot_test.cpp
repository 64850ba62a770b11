// Renders the real viewer window under X (Xvfb in ./dev.sh test) and checks its pixels.
#include <QImage>
#include <cstdlib>
#include <set>

#include "cad/mesh_io.h"
#include "reports/result_files.h"
#include "tests/gui/synthetic_result.h"
#include "tests/testing/testing.h"
#include "gui/view_state.h"

namespace cadinspect {
namespace {

std::set<uint32_t> Colours(const QImage& image) {
  std::set<uint32_t> out;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) out.insert(image.pixel(x, y) & 0xffffffu);
  }
  return out;
}

uint32_t Packed(const Rgb& c) { return (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b; }

class ViewerScreenshot : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (./dev.sh test runs this under Xvfb)";
    dir_ = testing::MakeTempDir();
    result_ = testing::MakeSyntheticResult();
    ASSERT_TRUE(WriteResultFiles(dir_ + "/result", result_).ok());
  }
  QImage Shoot(const std::string& flags) {
    const std::string png = dir_ + "/shot.png";
    const auto r = testing::RunCommand(testing::CadinspectBinary() + " view --result " + dir_ + "/result --screenshot " +
                                       png + " --width 1200 --height 800 " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    QImage image(QString::fromStdString(png));
    EXPECT_FALSE(image.isNull());
    return image.convertToFormat(QImage::Format_RGB32);
  }
  std::string dir_;
  InspectionResult result_;
};

TEST_F(ViewerScreenshot, ShowsInBandAndExcessColours) {
  const QImage image = Shoot("");
  ViewState state(result_);
  const std::set<uint32_t> colours = Colours(image);
  EXPECT_TRUE(colours.count(Packed(state.scale().Colour(0.0)))) << "in-band colour missing";
  EXPECT_TRUE(colours.count(Packed(state.scale().Colour(testing::kFace2DeviationMm)))) << "excess colour missing";
}

TEST_F(ViewerScreenshot, SelectedFaceShowsOnlyItsPoints) {
  // Face 1 holds only in-band points: the excess colour must not appear in the 3D view.
  // The legend shows every step's colour, so the screenshot holds the 3D view only.
  const QImage image = Shoot("--face 1 --screenshot-view");
  ViewState state(result_);
  state.SelectFace(1);
  const std::set<uint32_t> colours = Colours(image);
  EXPECT_TRUE(colours.count(Packed(state.scale().Colour(0.0))));
  EXPECT_FALSE(colours.count(Packed(state.scale().Colour(testing::kFace2DeviationMm))));
}

// While the view moves the scene draws a point subset, a decimated CAD mesh and no
// multisampling; at rest it must draw exactly what it drew before any interaction. The
// result is large enough for both interactive levels (2 x 250 x 250 points > 60 000; CAD 2 x
// 125 x 125 x 2 = 62 500 triangles > 30 000), and the CAD planes (200 mm) reach beyond the
// point patches (125 mm) so that the image shows them.
TEST(ViewerScreenshotLarge, StillViewAfterInteractionIsUnchanged) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (./dev.sh test runs this under Xvfb)";
  const std::string dir = testing::MakeTempDir();
  InspectionResult result = testing::MakeSyntheticResult(250);
  result.inputs.cad_path = dir + "/cad.ply";
  ASSERT_TRUE(WriteMesh(result.inputs.cad_path, testing::MakeSyntheticCad(200.0, 125), MeshFormat::kPlyBinary).ok());
  ASSERT_TRUE(WriteResultFiles(dir + "/result", result).ok());
  const std::string view = testing::CadinspectBinary() + " view --result " + dir +
                           "/result --width 1200 --height 800 --screenshot-view --screenshot ";
  const auto before = testing::RunCommand(view + dir + "/before.png");
  ASSERT_EQ(before.exit_code, 0) << before.err;
  // --measure-frames rotates and edits the interval, then restores camera and settings.
  const auto after = testing::RunCommand(view + dir + "/after.png --measure-frames 4");
  ASSERT_EQ(after.exit_code, 0) << after.err;
  EXPECT_THAT(after.err, ::testing::HasSubstr("interaction: "));
  const QImage a(QString::fromStdString(dir + "/before.png")), b(QString::fromStdString(dir + "/after.png"));
  ASSERT_FALSE(a.isNull());
  ASSERT_EQ(a.size(), b.size());
  // Software rendering is deterministic: the same scene gives the same pixels.
  int differing = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) differing += a.pixel(x, y) != b.pixel(x, y);
  }
  EXPECT_EQ(differing, 0);
  // The view shows the CAD and both faces' colours (it is not an empty frame).
  ViewState state(result);
  const std::set<uint32_t> colours = Colours(a.convertToFormat(QImage::Format_RGB32));
  EXPECT_TRUE(colours.count(Packed(state.scale().Colour(0.0))));
  EXPECT_TRUE(colours.count(Packed(state.scale().Colour(testing::kFace2DeviationMm))));
}

}  // namespace
}  // namespace cadinspect
