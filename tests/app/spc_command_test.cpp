// `cadinspect spc` on 20 simulated parts whose boss top (face 18) is offset by a designed
// amount: parts 1-8 alternate 0 and A = 0.06 mm (a stable process whose part-to-part
// variation dominates the sensor's: the mean of ~400 points with sigma 0.025 mm varies by
// ~0.0013 mm), then the offset grows by A/2 per part (tool wear). With the limits from the
// first 8 parts (--baseline 8), by hand:
//   centre = A/2 = 0.03, MR-bar = A = 0.06, sigma = MR-bar / 1.128 = 0.0532 mm
//   1 sigma line 0.0832, 2 sigma 0.1364, 3 sigma (UCL) 0.1896 mm
//   offsets from part 9: 0.09, 0.12, 0.15, 0.18, 0.21, 0.24, ... mm
//   trend (6 rising): parts 7 (0) < 8 (0.06) < 9 < 10 < 11 < 12          -> first at part 12
//   2 of 3 beyond 2 sigma: parts 11 (0.15) and 12 (0.18)                 -> first at part 12
//   4 of 5 beyond 1 sigma: parts 9 (0.09), 10, 11, 12 (part 8 at 0.06 is not) -> part 12
//   beyond 3 sigma: part 13 (0.21; part 12 is 0.18 < 0.1896)             -> first at part 13
//   8 on one side of the centre: parts 8..15 (part 7 is 0 < 0.03)        -> first at part 15
// The smallest margin to a line is 0.0068 mm (part 9 over the 1 sigma line), five times the
// measurement noise of a value; a registration shift of the whole series is common to all
// values and moves neither the moving ranges nor the run rules.
#include <filesystem>
#include <map>
#include <sstream>

#include "tests/app/small_scans.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The first part (1-based) whose alarms column names rule; 0 when none.
int FirstPart(const std::string& csv, const std::string& rule) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const size_t last_comma = line.rfind(',');
    if (line.substr(last_comma + 1).find(rule) != std::string::npos) return std::stoi(line.substr(0, line.find(',')));
  }
  return 0;
}

TEST(SpcCommand, GrowingDefectIsFlaggedAtThePartTheRulesSay) {
  const std::string dir = testing::MakeTempDir() + "_spc";
  fs::remove_all(dir);
  fs::create_directories(dir);
  constexpr double kA = 0.06;
  std::vector<DefectSpec> defects;
  for (int k = 1; k <= 20; ++k) {
    const double offset = k <= 8 ? (k % 2 == 0 ? kA : 0.0) : kA + (k - 8) * kA / 2;
    defects.push_back(testing::FaceOffset(18, offset));
  }
  // Serials sort in production order: p01 .. p20.
  std::vector<std::string> scans = testing::SimulateDemoScans(dir, "p", defects, 500);
  ASSERT_EQ(scans.size(), 20u);
  for (size_t k = 0; k < scans.size(); ++k) {
    char name[16];
    std::snprintf(name, sizeof(name), "/p%02zu.ply", k + 1);
    fs::rename(scans[k], dir + name);
    scans[k] = dir + name;
  }
  const std::string manifest = testing::WriteDemoManifest(dir + "/manifest.csv", scans);
  const auto batch = testing::RunCommand(testing::CadinspectBinary() + " batch " + manifest + " --out " + dir +
                                         "/out --report csv,json");
  ASSERT_THAT(batch.out, HasSubstr("batch: 20 parts: ")) << batch.err;
  ASSERT_THAT(batch.out, HasSubstr(" 0 not inspected")) << batch.out << batch.err;

  const auto spc = testing::RunCommand(testing::CadinspectBinary() + " spc --db " + dir +
                                       "/out/history.sqlite --characteristic face:18 --baseline 8 --out " + dir + "/spc");
  ASSERT_EQ(spc.exit_code, 0) << spc.out << spc.err;
  const std::string csv = testing::ReadFile(dir + "/spc/face18_mean_mm.csv");
  ASSERT_FALSE(csv.empty()) << spc.out;
  EXPECT_EQ(FirstPart(csv, "trend"), 12) << csv;
  EXPECT_EQ(FirstPart(csv, "2_of_3_beyond_2_sigma"), 12) << csv;
  EXPECT_EQ(FirstPart(csv, "4_of_5_beyond_1_sigma"), 12) << csv;
  EXPECT_EQ(FirstPart(csv, "beyond_3_sigma"), 13) << csv;
  EXPECT_EQ(FirstPart(csv, "8_on_one_side"), 15) << csv;
  EXPECT_THAT(spc.out, HasSubstr("limits from the first 8 points"));
  // The charts and the report exist; the PDF names the characteristic.
  for (const char* f : {"face18_mean_mm_imr.png", "face18_mean_mm_xbar_r.png", "face18_mean_mm.pdf"}) {
    EXPECT_GT(fs::file_size(dir + "/spc/" + f), 1000u) << f;
  }
  const auto text = testing::RunCommand("pdftotext " + dir + "/spc/face18_mean_mm.pdf -");
  EXPECT_THAT(text.out, HasSubstr("face:18 mean_mm"));
  // --last keeps the newest parts only.
  const auto last = testing::RunCommand(testing::CadinspectBinary() + " spc --db " + dir +
                                        "/out/history.sqlite --characteristic face:18 --last 5 --out " + dir + "/spc5");
  EXPECT_THAT(last.out, HasSubstr("over 5 parts (p16 .. p20)")) << last.err;
}

TEST(SpcCommand, UsageAndInputErrors) {
  const std::string dir = testing::MakeTempDir();
  auto r = testing::RunCommand(testing::CadinspectBinary() + " spc --db " + dir + "/h.sqlite --characteristic edge:3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("must be face:ID or gdt:ID"));
  r = testing::RunCommand(testing::CadinspectBinary() + " spc --db " + dir + "/h.sqlite --characteristic face:3");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("no inspection has a mean_mm for face 3"));
  r = testing::RunCommand(testing::CadinspectBinary() + " spc --db " + dir + "/h.sqlite --characteristic gdt:3");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("stores no GD&T results yet"));
}

}  // namespace
}  // namespace cadinspect
