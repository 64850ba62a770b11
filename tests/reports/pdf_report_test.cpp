#include "reports/pdf_report.h"

#include <filesystem>
#include <regex>

#include "common/number_format.h"
#include "reports/colour_scale.h"
#include "tests/reports/synthetic_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// testing::RunCommand() re-creates (empties) the test's MakeTempDir() for its captured
// output, so PDFs that are inspected with poppler live in a directory of their own.
std::string PdfDir() {
  const std::string dir = testing::MakeTempDir() + "_pdf";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

bool HavePoppler() { return testing::RunCommand("(command -v pdftotext && command -v pdfinfo)").exit_code == 0; }

// pdftotext output of a file (pages separated by form feeds), with the digit-grouping
// spaces of counts ("1 000 000", a thin space in the PDF) removed.
std::string PdfText(const std::string& path) {
  const testing::CommandResult r = testing::RunCommand("pdftotext -enc UTF-8 '" + path + "' -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return std::regex_replace(r.out, std::regex("([0-9]) (?=[0-9]{3})"), "$1");
}

const testing::SyntheticPart& Part() {
  static const testing::SyntheticPart part = testing::MakeSyntheticPart(3, 2, 20000);
  return part;
}

PdfReportOptions FastOptions() {
  PdfReportOptions o;
  o.creation_time_utc = 1765530000;  // fixed so that two runs can be compared byte for byte
  return o;
}

TEST(PdfReportOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(PdfReportOptions().Check(&error)) << error;
  EXPECT_TRUE(ReportImageOptions().Check(&error)) << error;
}

TEST(PdfReportTermination, StringRoundTrip) {
  for (PdfReportTermination t : {PdfReportTermination::kNotRun, PdfReportTermination::kWritten,
                                 PdfReportTermination::kInvalidOptions, PdfReportTermination::kFailed}) {
    PdfReportTermination back;
    ASSERT_TRUE(FromString(ToString(t), &back));
    EXPECT_EQ(back, t);
  }
}

TEST(PdfReport, TextCarriesVerdictAndEveryFacesFig7Statistics) {
  if (!HavePoppler()) GTEST_SKIP() << "poppler-utils (pdftotext) not installed";
  const testing::SyntheticPart& part = Part();
  const InspectionResult& r = part.result;
  ASSERT_EQ(r.faces.size(), 11u);
  ASSERT_EQ(r.verdict, Verdict::kFail);  // the dent
  const std::string path = PdfDir() + "/report.pdf";
  const PdfReportSummary s = WritePdfReport(r, &part.model.mesh, FastOptions(), path);
  ASSERT_TRUE(s.ok()) << s.message;
  const std::string text = PdfText(path);
  EXPECT_NE(text.find("FAIL"), std::string::npos);
  EXPECT_NE(text.find("Page 1 of " + std::to_string(s.pages)), std::string::npos);
  EXPECT_NE(text.find(part.model.path.substr(part.model.path.rfind('/') + 1)), std::string::npos);
  EXPECT_NE(text.find("20000"), std::string::npos);  // scan point count
  EXPECT_NE(text.find("cadinspect 0.1.0"), std::string::npos);
  EXPECT_NE(text.find("synthetic plate spec rev A"), std::string::npos);
  int sections = 0;
  for (const FaceResult& f : r.faces) {
    const std::string head = "Tolerance report — face " + std::to_string(f.id) + "\n";
    const size_t at = text.find(head);
    if (!f.inspected) {
      EXPECT_EQ(at, std::string::npos) << "not-inspected face " << f.id << " has a section";
      continue;
    }
    ASSERT_NE(at, std::string::npos) << "no section for face " << f.id;
    ++sections;
    // The face's page: from the form feed before its heading to the next one.
    const size_t begin = text.rfind('\f', at);
    const size_t end = text.find('\f', at);
    const std::string section = text.substr(begin == std::string::npos ? 0 : begin, end - begin);
    const DeviationStatistics& st = f.stats;
    // The Fig. 7 block at the report's precision (4 decimals = 0.1 um; variance 6).
    char variance[32], sigma[32];
    std::snprintf(variance, sizeof(variance), "%.6f mm²", st.variance_mm2);
    std::snprintf(sigma, sizeof(sigma), "%.4f mm", st.sigma_mm);
    for (const std::string& expected :
         {std::to_string(st.points), std::to_string(st.outliers), std::to_string(st.non_outliers),
          FormatSignedMm(st.mean_mm, 4) + " mm", std::string(variance), std::string(sigma),
          FormatSignedMm(st.min_mm, 4) + " mm", FormatSignedMm(st.max_mm, 4) + " mm"}) {
      EXPECT_NE(section.find(expected), std::string::npos) << "face " << f.id << ": missing '" << expected << "'";
    }
    EXPECT_NE(section.find(ToString(f.verdict)), std::string::npos) << "face " << f.id;
  }
  EXPECT_EQ(sections, s.face_sections);
}

TEST(PdfReport, A4AndLetterPageSizesWithEmbeddedFont) {
  if (!HavePoppler()) GTEST_SKIP() << "poppler-utils (pdfinfo) not installed";
  const std::string dir = PdfDir();
  for (PaperSize paper : {PaperSize::kA4, PaperSize::kLetter}) {
    PdfReportOptions o = FastOptions();
    o.paper = paper;
    const std::string path = dir + "/" + ToString(paper) + ".pdf";
    ASSERT_TRUE(WritePdfReport(Part().result, &Part().model.mesh, o, path).ok());
    const testing::CommandResult info = testing::RunCommand("pdfinfo '" + path + "'");
    ASSERT_EQ(info.exit_code, 0) << info.err;
    // pdfinfo prints the page size in points: A4 595.276 x 841.89, Letter 612 x 792.
    EXPECT_NE(info.out.find(paper == PaperSize::kA4 ? "595.276 x 841.89 pts (A4)" : "612 x 792 pts (letter)"),
              std::string::npos)
        << info.out;
    const testing::CommandResult fonts = testing::RunCommand("pdffonts '" + path + "'");
    EXPECT_NE(fonts.out.find("DejaVuSans"), std::string::npos) << fonts.out;
    EXPECT_EQ(fonts.out.find(" no  "), std::string::npos) << "a font is not embedded:\n" << fonts.out;
  }
}

TEST(PdfReport, BytesIdenticalExceptCreationDate) {
  const std::string dir = testing::MakeTempDir();
  PdfReportOptions a = FastOptions(), b = FastOptions();
  b.creation_time_utc = a.creation_time_utc + 86400 + 3661;
  ASSERT_TRUE(WritePdfReport(Part().result, &Part().model.mesh, a, dir + "/a.pdf").ok());
  ASSERT_TRUE(WritePdfReport(Part().result, &Part().model.mesh, b, dir + "/b.pdf").ok());
  std::string ta = testing::ReadFile(dir + "/a.pdf"), tb = testing::ReadFile(dir + "/b.pdf");
  ASSERT_FALSE(ta.empty());
  EXPECT_NE(ta, tb);  // the dates differ ...
  const std::regex date("/CreationDate \\(D:[0-9]{14}Z[^)]*\\)");
  EXPECT_TRUE(std::regex_search(ta, date));
  ta = std::regex_replace(ta, date, "/CreationDate ()");
  tb = std::regex_replace(tb, date, "/CreationDate ()");
  EXPECT_TRUE(ta == tb) << "PDFs differ beyond the creation date";  // ... and nothing else
}

TEST(PdfReport, MissingFontIsInvalidOptionsAndWritesNothing) {
  const std::string path = testing::MakeTempDir() + "/report.pdf";
  PdfReportOptions o = FastOptions();
  o.regular_font_path = "/nonexistent/DejaVuSans.ttf";
  const PdfReportSummary s = WritePdfReport(Part().result, &Part().model.mesh, o, path);
  EXPECT_EQ(s.termination, PdfReportTermination::kInvalidOptions);
  EXPECT_NE(s.message.find("/nonexistent/DejaVuSans.ttf"), std::string::npos) << s.message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(PdfReport, UnwritableDirectoryFailsWithoutLeftovers) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/missing/report.pdf";
  const PdfReportSummary s = WritePdfReport(Part().result, &Part().model.mesh, FastOptions(), path);
  EXPECT_EQ(s.termination, PdfReportTermination::kFailed);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(PdfReport, WithoutMeshStillWritesAReport) {
  const std::string path = testing::MakeTempDir() + "/report.pdf";
  const PdfReportSummary s = WritePdfReport(Part().result, nullptr, FastOptions(), path);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_GT(s.overview_points_drawn, 0u);
}

}  // namespace
}  // namespace cadinspect
