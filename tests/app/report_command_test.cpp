// End to end: `cadinspect report --result DIR --out report.pdf` on a result directory
// written by reports/result_files.h; the PDF's text carries result.json's statistics.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "common/number_format.h"
#include "reports/colour_scale.h"
#include "reports/result_files.h"
#include "tests/reports/synthetic_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// Own directory: testing::RunCommand() empties the test's MakeTempDir().
std::string OwnDir(const std::string& name) {
  const std::string dir = testing::MakeTempDir() + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

TEST(ReportCommand, RerendersThePdfFromAResultDirectory) {
  if (testing::RunCommand("command -v pdftotext").exit_code != 0) GTEST_SKIP() << "pdftotext not installed";
  const testing::SyntheticPart part = testing::MakeSyntheticPart(3, 2, 20000);
  const std::string dir = OwnDir("result");
  ASSERT_TRUE(WriteResultFiles(dir, part.result).ok());
  const std::string pdf = OwnDir("out") + "/report.pdf", images = OwnDir("images");
  // The synthetic CAD file does not exist: the report warns and draws the points alone.
  const testing::CommandResult run = testing::RunCommand(testing::CadinspectBinary() + " report --result " + Quote(dir) +
                                                         " --out " + Quote(pdf) + " --paper letter --images " +
                                                         Quote(images));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("warning"), std::string::npos) << run.err;
  EXPECT_TRUE(std::filesystem::exists(images + "/histograms.csv"));
  EXPECT_TRUE(std::filesystem::exists(images + "/iso.png"));

  const testing::CommandResult text_run = testing::RunCommand("pdftotext -enc UTF-8 " + Quote(pdf) + " -");
  ASSERT_EQ(text_run.exit_code, 0) << text_run.err;
  const std::string text = std::regex_replace(text_run.out, std::regex("([0-9]) (?=[0-9]{3})"), "$1");
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(dir + "/result.json"));
  EXPECT_NE(text.find(j.at("verdict").get<std::string>()), std::string::npos);
  for (const nlohmann::json& f : j.at("faces")) {
    if (!f.at("inspected").get<bool>()) continue;
    const std::string head = "Tolerance report — face " + std::to_string(f.at("id").get<int>()) + "\n";
    const size_t at = text.find(head);
    ASSERT_NE(at, std::string::npos) << head;
    const size_t begin = text.rfind('\f', at), end = text.find('\f', at);
    const std::string page = text.substr(begin == std::string::npos ? 0 : begin, end - begin);
    char sigma[32];
    std::snprintf(sigma, sizeof(sigma), "%.4f mm", f.at("sigma_mm").get<double>());
    for (const std::string& expected :
         {std::to_string(f.at("points").get<int64_t>()), std::to_string(f.at("outliers").get<int64_t>()),
          FormatSignedMm(f.at("mean_mm").get<double>(), 4) + " mm", std::string(sigma),
          FormatSignedMm(f.at("min_mm").get<double>(), 4) + " mm", FormatSignedMm(f.at("max_mm").get<double>(), 4) + " mm",
          f.at("verdict").get<std::string>()}) {
      EXPECT_NE(page.find(expected), std::string::npos) << head << "missing '" << expected << "'";
    }
  }
}

TEST(ReportCommand, UsageAndInputErrorsHaveTheirExitCodes) {
  const std::string bin = testing::CadinspectBinary();
  EXPECT_EQ(testing::RunCommand(bin + " report --out x.pdf").exit_code, 2);  // --result missing
  const std::string empty = OwnDir("empty");
  const testing::CommandResult r =
      testing::RunCommand(bin + " report --result " + Quote(empty) + " --out " + Quote(empty + "/r.pdf"));
  EXPECT_EQ(r.exit_code, 3) << r.err;  // no result.json
  EXPECT_FALSE(std::filesystem::exists(empty + "/r.pdf"));
  EXPECT_EQ(testing::RunCommand(bin + " report --result " + Quote(empty) + " --out x.pdf --paper a5").exit_code, 2);
}

}  // namespace
}  // namespace cadinspect
