#pragma once
// Internal to the PDF report (pdf_report.cpp, pdf_summary_pages.cpp, pdf_face_pages.cpp):
// the page layouts and the formatting they share. Not for other modules.

#include <map>
#include <string>
#include <vector>

#include "inspect/inspection_result.h"
#include "reports/pdf_canvas.h"
#include "reports/pdf_report.h"
#include "reports/report_images.h"

namespace cadinspect::pdf_layout {

constexpr double kMargin = 40.0;     // pt, all four sides
constexpr double kContentTop = 58.0;  // pt from the top: first baseline after the header
constexpr double kFooterSpace = 44.0;  // pt kept free at the bottom for the footer
const Rgb kInk{20, 20, 20};
const Rgb kMuted{95, 95, 95};
const Rgb kRule{170, 170, 170};
const Rgb kShade{238, 240, 243};

struct Context {
  PdfCanvas& canvas;
  const InspectionResult& result;
  const ReportImages& images;
  const PdfReportOptions& options;
  std::map<int, int> face_page;  // face id -> 1-based page of its section
  double width() const { return canvas.page_width(); }
  double height() const { return canvas.page_height(); }
  double content_width() const { return canvas.page_width() - 2 * kMargin; }
  double bottom() const { return canvas.page_height() - kFooterSpace; }
};

// Verdict colours: PASS green, REWORK amber, FAIL red, INCONCLUSIVE slate, not inspected grey.
Rgb VerdictColour(Verdict verdict);
Rgb FaceVerdictColour(const FaceResult& face);
// "PASS", ..., or "NOT INSPECTED".
std::string FaceVerdictLabel(const FaceResult& face);

// Numbers for the report: "n/a" for NaN; Fixed(0.1234, 3) = "0.123"; Signed adds "+".
std::string Fixed(double value, int decimals);
std::string Signed(double value, int decimals);
std::string Count(int64_t value);  // thousands separated by thin spaces: "1 000 000"
std::string BaseName(const std::string& path);
std::string Band(const FaceTolerance& t);  // "−0.100 / +0.100"
// "Face <id> — <name>", or "Face <id>" when it has no name.
std::string FaceTitle(const FaceResult& face);

// Adds a page with the running header; bookmark (when not empty) points to it.
void StartPage(Context& ctx, const std::string& bookmark);
// Section heading with a rule under it at baseline y; returns the next baseline.
double Heading(Context& ctx, double y, const std::string& text);
// "key  value" with the value starting at x + key_width; returns the next baseline.
double KeyValue(Context& ctx, double x, double y, double key_width, const std::string& key, const std::string& value,
                double size = 8.5, Rgb value_colour = kInk);
// Writes "page i of n" and the footer line on every page (after all pages exist).
void DrawFooters(Context& ctx);

void DrawSummaryPage(Context& ctx);
void DrawOverviewPage(Context& ctx);
// Rows of the face table that fit one page; the table pages needed for n faces.
int FaceTableRowsPerPage(const Context& ctx);
int FaceTablePages(const Context& ctx);
void DrawFaceTable(Context& ctx);
void DrawFacePage(Context& ctx, const FaceImages& images);
// Histogram of a face as vector graphics in the box (x, y) – (x + w, y + h).
void DrawHistogram(Context& ctx, double x, double y, double w, double h, const Histogram& histogram,
                   const ColourScale& scale, double mean_mm);

}  // namespace cadinspect::pdf_layout
