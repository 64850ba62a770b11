// Renders the real viewer window under X (Xvfb in ./dev.sh test) and checks its pixels.
#include <QImage>
#include <cstdlib>
#include <set>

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

}  // namespace
}  // namespace cadinspect
