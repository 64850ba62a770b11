#include "reports/pdf_report.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "common/logging.h"
#include "common/number_format.h"
#include "common/version.h"
#include "reports/pdf_report_layout.h"

namespace cadinspect {

bool PdfReportOptions::Check(std::string* error) const {
  if (regular_font_path.empty() || bold_font_path.empty()) {
    if (error) *error = "PdfReportOptions::regular_font_path / bold_font_path must not be empty";
    return false;
  }
  return images.Check(error);
}

const char* ToString(PdfReportTermination t) {
  switch (t) {
    case PdfReportTermination::kNotRun: return "not_run";
    case PdfReportTermination::kWritten: return "written";
    case PdfReportTermination::kInvalidOptions: return "invalid_options";
    case PdfReportTermination::kFailed: return "failed";
  }
  return "not_run";
}

bool FromString(const std::string& text, PdfReportTermination* t) {
  for (PdfReportTermination v : {PdfReportTermination::kNotRun, PdfReportTermination::kWritten,
                                 PdfReportTermination::kInvalidOptions, PdfReportTermination::kFailed}) {
    if (text == ToString(v)) {
      *t = v;
      return true;
    }
  }
  return false;
}

std::string PdfReportSummary::BriefReport() const {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "PDF report %s: %d pages, %d face sections, %.2f s", ToString(termination), pages,
                face_sections, total_seconds);
  return std::string(buf) + (message.empty() ? "" : " (" + message + ")");
}

std::string PdfReportSummary::FullReport() const {
  std::ostringstream s;
  s << "termination: " << ToString(termination) << "\n"
    << "message: " << message << "\n"
    << "path: " << path << "\n"
    << "pages: " << pages << "\n"
    << "face sections: " << face_sections << "\n"
    << "points: " << points << "\n"
    << "overview points drawn: " << overview_points_drawn << "\n"
    << "render seconds: " << render_seconds << "\n"
    << "pdf seconds: " << pdf_seconds << "\n"
    << "total seconds: " << total_seconds << "\n";
  return s.str();
}

namespace pdf_layout {

Rgb VerdictColour(Verdict v) {
  switch (v) {
    case Verdict::kPass: return {25, 135, 60};
    case Verdict::kRework: return {225, 130, 0};
    case Verdict::kFail: return {195, 25, 30};
    case Verdict::kInconclusive: return {90, 100, 125};
  }
  return {90, 100, 125};
}

Rgb FaceVerdictColour(const FaceResult& face) { return face.inspected ? VerdictColour(face.verdict) : Rgb{175, 175, 175}; }

std::string FaceVerdictLabel(const FaceResult& face) { return face.inspected ? ToString(face.verdict) : "NOT INSPECTED"; }

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  if (std::fabs(value) * std::pow(10.0, decimals) < 0.5) value = 0.0;  // no "-0.000"
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

std::string Signed(double value, int decimals) { return std::isfinite(value) ? FormatSignedMm(value, decimals) : "n/a"; }

std::string Count(int64_t value) {
  std::string digits = std::to_string(value < 0 ? -value : value), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += "\u2009";  // thin space
    out += digits[i];
  }
  return value < 0 ? "-" + out : out;
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string Band(const FaceTolerance& t) { return Signed(t.lower_mm, 3) + " / " + Signed(t.upper_mm, 3); }

std::string FaceTitle(const FaceResult& face) {
  const std::string id = "Face " + std::to_string(face.id);
  return face.name.empty() ? id : id + " — " + face.name;
}

void StartPage(Context& ctx, const std::string& bookmark) {
  PdfCanvas& c = ctx.canvas;
  c.AddPage();
  if (!bookmark.empty()) c.AddBookmark(bookmark);
  const double right = ctx.width() - kMargin;
  c.Text(kMargin, 30, "CADInspect", PdfFont::kBold, 9, {30, 60, 120});
  c.Text(kMargin + c.TextWidth("CADInspect ", PdfFont::kBold, 9), 30, "Dimensional conformance report", PdfFont::kRegular,
         9, kMuted);
  std::string right_text = BaseName(ctx.result.inputs.cad_path);
  if (!ctx.options.organisation.empty()) right_text = ctx.options.organisation + "  ·  " + right_text;
  c.TextRight(right, 30, c.Fit(right_text, PdfFont::kRegular, 9, 0.5 * ctx.content_width()), PdfFont::kRegular, 9,
              kMuted);
  c.Line(kMargin, 36, right, 36, 0.6, kRule);
}

double Heading(Context& ctx, double y, const std::string& text) {
  ctx.canvas.Text(kMargin, y, text, PdfFont::kBold, 11, {30, 60, 120});
  ctx.canvas.Line(kMargin, y + 4, ctx.width() - kMargin, y + 4, 0.5, kRule);
  return y + 18;
}

double KeyValue(Context& ctx, double x, double y, double key_width, const std::string& key, const std::string& value,
                double size, Rgb value_colour) {
  ctx.canvas.Text(x, y, key, PdfFont::kRegular, size, kMuted);
  ctx.canvas.Text(x + key_width, y, value, PdfFont::kRegular, size, value_colour);
  return y + size * 1.45;
}

void DrawFooters(Context& ctx) {
  PdfCanvas& c = ctx.canvas;
  const int n = c.page_count();
  const InspectionResult& r = ctx.result;
  const std::string left = "Inspection " + r.inputs.date_utc + "  ·  " + BaseName(r.inputs.scan_path) +
                           "  ·  verdict " + ToString(r.verdict) + "  ·  cadinspect " + CADINSPECT_VERSION;
  for (int i = 0; i < n; ++i) {
    c.SelectPage(i);
    const double y = ctx.height() - 24;
    c.Line(kMargin, y - 10, ctx.width() - kMargin, y - 10, 0.6, kRule);
    c.Text(kMargin, y, c.Fit(left, PdfFont::kRegular, 7.5, ctx.content_width() - 80), PdfFont::kRegular, 7.5, kMuted);
    c.TextRight(ctx.width() - kMargin, y, "Page " + std::to_string(i + 1) + " of " + std::to_string(n),
                PdfFont::kRegular, 8, kInk);
  }
}

}  // namespace pdf_layout

PdfReportSummary WritePdfReport(const InspectionResult& result, const Mesh* cad_mesh, const PdfReportOptions& options,
                                const std::string& path, ReportImages* images_out) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PdfReportSummary summary;
  summary.path = path;
  summary.points = result.points.size();
  std::string error;
  if (!options.Check(&error)) {
    summary.termination = PdfReportTermination::kInvalidOptions;
    summary.message = error;
    return summary;
  }
  PdfCanvasOptions canvas_options;
  canvas_options.paper = options.paper;
  canvas_options.regular_font_path = options.regular_font_path;
  canvas_options.bold_font_path = options.bold_font_path;
  canvas_options.title = "Conformance report: " + pdf_layout::BaseName(result.inputs.cad_path);
  canvas_options.subject = std::string("Inspection verdict ") + ToString(result.verdict);
  canvas_options.creator = std::string("cadinspect ") + CADINSPECT_VERSION;
  canvas_options.creation_time_utc =
      options.creation_time_utc >= 0 ? static_cast<std::time_t>(options.creation_time_utc) : std::time(nullptr);
  std::unique_ptr<PdfCanvas> canvas;
  Status status = PdfCanvas::Create(canvas_options, &canvas);
  if (!status.ok()) {
    summary.termination = PdfReportTermination::kInvalidOptions;
    summary.message = status.message();
    return summary;
  }
  ReportImages local_images;
  ReportImages& images = images_out ? *images_out : local_images;
  ReportImageOptions image_options = options.images;
  image_options.render_closeups = image_options.render_closeups && options.face_sections;
  status = RenderReportImages(result, cad_mesh, image_options, &images);
  const auto t1 = Clock::now();
  summary.render_seconds = std::chrono::duration<double>(t1 - t0).count();
  if (!status.ok()) {
    summary.termination = PdfReportTermination::kFailed;
    summary.message = status.message();
    return summary;
  }
  summary.overview_points_drawn = images.iso.points_drawn;

  pdf_layout::Context ctx{*canvas, result, images, options, {}};
  // Section pages are known before drawing: summary, overview, the table, then the faces.
  int page = 2 + pdf_layout::FaceTablePages(ctx);
  if (options.face_sections) {
    for (const FaceImages& f : images.faces) ctx.face_page[f.face_id] = ++page;
  }
  pdf_layout::DrawSummaryPage(ctx);
  pdf_layout::DrawOverviewPage(ctx);
  pdf_layout::DrawFaceTable(ctx);
  if (options.face_sections) {
    for (const FaceImages& f : images.faces) {
      pdf_layout::DrawFacePage(ctx, f);
      ++summary.face_sections;
    }
  }
  pdf_layout::DrawFooters(ctx);
  summary.pages = canvas->page_count();
  status = canvas->Save(path);
  const auto t2 = Clock::now();
  summary.pdf_seconds = std::chrono::duration<double>(t2 - t1).count();
  summary.total_seconds = std::chrono::duration<double>(t2 - t0).count();
  if (!status.ok()) {
    summary.termination = PdfReportTermination::kFailed;
    summary.message = status.message();
    return summary;
  }
  summary.termination = PdfReportTermination::kWritten;
  summary.message = path;
  CI_LOG(kInfo) << summary.BriefReport();
  return summary;
}

}  // namespace cadinspect
