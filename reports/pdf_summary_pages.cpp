// Page 1 (summary), page 2 (overview views) and the face table of the PDF report.

#include <algorithm>
#include <cmath>
#include <iterator>

#include "common/version.h"
#include "reports/pdf_report_layout.h"

namespace cadinspect::pdf_layout {
namespace {

// Draws image scaled to fit (x, y, w, h) keeping its aspect ratio, centred; returns the
// height used.
double FitImage(PdfCanvas& c, const RgbImage& image, double x, double y, double w, double h) {
  if (image.empty() || w <= 0 || h <= 0) return 0.0;
  const double s = std::min(w / image.width, h / image.height);
  const double iw = image.width * s, ih = image.height * s;
  c.Image(image, x + 0.5 * (w - iw), y, iw, ih);
  c.StrokeRect(x + 0.5 * (w - iw), y, iw, ih, 0.5, kRule);
  return ih;
}

// One sentence per reason, "Face 7 (boss top): ..." for face reasons.
std::string ReasonText(const InspectionResult& r, const VerdictReason& reason) {
  if (reason.face_id <= 0) return reason.text;
  const FaceResult* f = r.face(reason.face_id);
  const std::string who = "Face " + std::to_string(reason.face_id) + (f && !f->name.empty() ? " (" + f->name + ")" : "");
  return reason.text.rfind("Face ", 0) == 0 || reason.text.rfind("face ", 0) == 0 ? reason.text : who + ": " + reason.text;
}

}  // namespace

void DrawSummaryPage(Context& ctx) {
  PdfCanvas& c = ctx.canvas;
  const InspectionResult& r = ctx.result;
  const double x = kMargin, w = ctx.content_width();
  StartPage(ctx, "Summary");
  c.Text(x, 72, "Dimensional conformance report", PdfFont::kBold, 18, kInk);
  c.Text(x, 90, c.Fit(BaseName(r.inputs.cad_path) + " against " + BaseName(r.inputs.scan_path), PdfFont::kRegular, 10, w),
         PdfFont::kRegular, 10, kMuted);

  // Identification block, two columns.
  const double col2 = x + 0.5 * w + 6, key_w = 84;
  const double half = 0.5 * w - key_w - 10;
  double y = 112;
  auto row = [&](double cx, double cy, const std::string& k, const std::string& v) {
    return KeyValue(ctx, cx, cy, key_w, k, c.Fit(v, PdfFont::kRegular, 8.5, half));
  };
  double yl = row(x, y, "Part / CAD file", BaseName(r.inputs.cad_path));
  yl = row(x, yl, "CAD path", r.inputs.cad_path);
  yl = row(x, yl, "CAD faces", std::to_string(r.inputs.cad_faces > 0 ? r.inputs.cad_faces : static_cast<int>(r.faces.size())));
  yl = row(x, yl, "Scan file", BaseName(r.inputs.scan_path));
  yl = row(x, yl, "Scan points", Count(r.inputs.scan_points) + " (" + Count(r.segmentation.labelled) + " labelled)");
  double yr = row(col2, y, "Tolerance spec", r.inputs.spec_name.empty() ? BaseName(r.inputs.tolerance_path) : r.inputs.spec_name);
  yr = row(col2, yr, "Spec file", r.inputs.tolerance_path);
  yr = row(col2, yr, "Inspection date", r.inputs.date_utc);
  yr = row(col2, yr, "Software", std::string("cadinspect ") + CADINSPECT_VERSION +
                                     (r.inputs.program_version.empty() || r.inputs.program_version == CADINSPECT_VERSION
                                          ? ""
                                          : " (inspected with " + r.inputs.program_version + ")"));
  yr = row(col2, yr, "Registration seed", std::to_string(r.inputs.seed));
  y = std::max(yl, yr) + 6;

  // Verdict banner: the verdict in large coloured type, its reasons beside it.
  const double banner_h = 74, box_w = 190;
  const Rgb vc = VerdictColour(r.verdict);
  c.FillRect(x, y, box_w, banner_h, vc);
  c.TextCentred(x + 0.5 * box_w, y + 22, "PART VERDICT", PdfFont::kBold, 8, {255, 255, 255});
  const std::string verdict = ToString(r.verdict);
  const double vsize = std::min(30.0, 30.0 * (box_w - 16) / std::max(1.0, c.TextWidth(verdict, PdfFont::kBold, 30)));
  c.TextCentred(x + 0.5 * box_w, y + 54, verdict, PdfFont::kBold, vsize, {255, 255, 255});
  c.StrokeRect(x, y, w, banner_h, 1.0, vc);
  double ry = y + 14;
  const double rx = x + box_w + 10, rw = w - box_w - 16;
  if (r.reasons.empty()) {
    c.Paragraph(rx, ry, rw, "Every inspected face is within its band, form and size tolerances, with enough coverage; "
                "the registration is reliable.", PdfFont::kRegular, 8.5, 11);
  } else {
    // Most severe first (FAIL, REWORK, INCONCLUSIVE), as many as fit the banner.
    std::vector<const VerdictReason*> order;
    for (const VerdictReason& reason : r.reasons) order.push_back(&reason);
    auto rank = [](Verdict v) { return v == Verdict::kFail ? 0 : v == Verdict::kRework ? 1 : v == Verdict::kInconclusive ? 2 : 3; };
    std::stable_sort(order.begin(), order.end(),
                     [&](const VerdictReason* a, const VerdictReason* b) { return rank(a->verdict) < rank(b->verdict); });
    const double leading = 10, limit = y + banner_h - 14;  // the last line stays free for "+ n more"
    size_t shown = 0;
    for (const VerdictReason* reason : order) {
      const std::string text = ReasonText(r, *reason);
      const int lines = c.ParagraphLines(rw - 10, text, PdfFont::kRegular, 8);
      const bool last = shown + 1 == order.size();
      if (ry + (lines - 1) * leading > (last ? y + banner_h - 4 : limit)) break;
      c.Text(rx, ry, "■", PdfFont::kRegular, 7, VerdictColour(reason->verdict));
      ry = c.Paragraph(rx + 10, ry, rw - 10, text, PdfFont::kRegular, 8, leading);
      ++shown;
    }
    if (shown < order.size())
      c.Text(rx + 10, y + banner_h - 5, "+ " + std::to_string(order.size() - shown) + " more reasons (face table)",
             PdfFont::kRegular, 7.5, kMuted);
  }
  y += banner_h + 22;

  // Registration summary.
  const RegistrationSummary& reg = r.registration;
  y = Heading(ctx, y, "Registration (LMedS-ICP)");
  const double kw = 110;
  yl = KeyValue(ctx, x, y, kw, "Inliers", Fixed(100.0 * reg.inlier_fraction, 1) + " %  (" +
                                            Count(static_cast<int64_t>(reg.num_inliers)) + " of " +
                                            Count(static_cast<int64_t>(reg.num_finite_points)) + ")");
  yl = KeyValue(ctx, x, yl, kw, "RMS residual", Fixed(reg.rms_residual_mm, 4) + " mm");
  yl = KeyValue(ctx, x, yl, kw, "Median residual", Fixed(reg.median_residual_mm, 4) + " mm");
  yl = KeyValue(ctx, x, yl, kw, "LMedS median (MS)", Fixed(reg.lmeds_median_mm, 4) + " mm");
  yr = KeyValue(ctx, col2, y, kw, "Pose uncertainty (1σ)", Fixed(reg.rotation_sigma_deg, 4) + "°  /  " +
                                                               Fixed(reg.translation_sigma_mm, 4) + " mm");
  yr = KeyValue(ctx, col2, yr, kw, "Termination", std::string(ToString(reg.termination)) + ", " +
                                                    std::to_string(reg.iterations) + " ICP iterations" +
                                                    (reg.exact_surface ? ", exact NURBS" : ""));
  std::string flags;
  for (RegistrationFlag f : reg.flags) flags += (flags.empty() ? "" : ", ") + std::string(ToString(f));
  yr = KeyValue(ctx, col2, yr, kw, "Reliability", reg.reliable() ? "reliable" : "NOT reliable: " + flags, 8.5,
                reg.reliable() ? VerdictColour(Verdict::kPass) : VerdictColour(Verdict::kInconclusive));
  yr = KeyValue(ctx, col2, yr, kw, "Outlier-free trial prob.", Fixed(reg.outlier_free_trial_probability, 4));
  y = std::max(yl, yr) + 8;

  // Faces: counts and the ones needing attention.
  y = Heading(ctx, y, "Faces");
  int counts[4] = {0, 0, 0, 0}, not_inspected = 0;
  std::vector<const FaceResult*> attention;
  for (const FaceResult& f : r.faces) {
    if (!f.inspected) {
      ++not_inspected;
      continue;
    }
    ++counts[static_cast<int>(f.verdict)];
    if (f.verdict != Verdict::kPass) attention.push_back(&f);
  }
  std::stable_sort(attention.begin(), attention.end(), [](const FaceResult* a, const FaceResult* b) {
    auto rank = [](Verdict v) { return v == Verdict::kFail ? 0 : v == Verdict::kRework ? 1 : 2; };
    return rank(a->verdict) < rank(b->verdict);
  });
  double cx = x;
  for (Verdict v : {Verdict::kPass, Verdict::kRework, Verdict::kFail, Verdict::kInconclusive}) {
    const std::string t = std::to_string(counts[static_cast<int>(v)]) + " " + ToString(v);
    c.FillRect(cx, y - 9, 10, 10, VerdictColour(v));
    c.Text(cx + 14, y, t, PdfFont::kBold, 9, kInk);
    cx += 14 + c.TextWidth(t, PdfFont::kBold, 9) + 16;
  }
  c.Text(cx, y, std::to_string(not_inspected) + " not inspected", PdfFont::kRegular, 9, kMuted);
  y += 15;
  const size_t max_rows = 5;
  for (size_t i = 0; i < attention.size() && i < max_rows; ++i) {
    const FaceResult& f = *attention[i];
    const DeviationStatistics& s = f.stats;
    c.FillRect(x, y - 8, 56, 11, VerdictColour(f.verdict));
    c.TextCentred(x + 28, y, ToString(f.verdict), PdfFont::kBold, 6.5, {255, 255, 255});
    std::string line = FaceTitle(f) + ": min " + Signed(s.min_mm, 3) + ", max " +
                       Signed(s.max_mm, 3) + " mm against band " + Band(f.tolerance) + " mm, " +
                       Fixed(s.percent_in_band, 1) + " % in band";
    auto page = ctx.face_page.find(f.id);
    if (page != ctx.face_page.end()) line += "  (page " + std::to_string(page->second) + ")";
    c.Text(x + 62, y, c.Fit(line, PdfFont::kRegular, 8, w - 62), PdfFont::kRegular, 8, kInk);
    y += 13;
  }
  if (attention.size() > max_rows)
    c.Text(x + 62, y, "+ " + std::to_string(attention.size() - max_rows) + " more faces in the face table",
           PdfFont::kRegular, 8, kMuted);
  if (attention.size() > max_rows) y += 13;
  y += 6;

  // Iso colour map in the rest of the page, its caption below.
  const std::string caption = "Colour map: every point against its own face's band; the legend shows the most common "
                              "band (" + ctx.images.overview_scale.Describe() + "). Grey: outlier, unlabelled or not "
                              "inspected.";
  const double caption_h = 22;
  const double used = FitImage(c, ctx.images.iso.image, x, y, w, ctx.bottom() - y - caption_h);
  if (used > 0) c.Paragraph(x, y + used + 10, w, caption, PdfFont::kRegular, 7, 8.5, kMuted);
}

void DrawOverviewPage(Context& ctx) {
  PdfCanvas& c = ctx.canvas;
  StartPage(ctx, "Colour-map views");
  double y = Heading(ctx, kContentTop + 8, "Colour-map views");
  const double w = ctx.content_width();
  const double each = 0.5 * (ctx.bottom() - y - 16);
  y += FitImage(c, ctx.images.top.image, kMargin, y, w, each) + 12;
  FitImage(c, ctx.images.front.image, kMargin, y, w, each);
}

namespace {

struct Column {
  const char* title;
  const char* unit;
  double width;
  bool right;  // right-aligned numbers
};
const Column kColumns[] = {
    {"Id", "", 20, true},          {"Name", "", 78, false},         {"Type", "", 44, false},
    {"Band", "[mm]", 62, false},   {"Points", "", 38, true},        {"Mean", "[mm]", 38, true},
    {"σ", "[mm]", 34, true},       {"Min", "[mm]", 38, true},       {"Max", "[mm]", 38, true},
    {"In band", "[%]", 34, true},  {"Form", "[mm]", 34, true},      {"Verdict", "", 57, false},
};
constexpr double kRowHeight = 12.0;
constexpr double kTableTop = kContentTop + 26;  // first row's top after heading and header

std::vector<std::string> Cells(const FaceResult& f) {
  const DeviationStatistics& s = f.stats;
  const std::string form = f.form && f.form->fitted ? Fixed(f.form->form_error_mm, 3) : "–";
  return {std::to_string(f.id), f.name.empty() ? "–" : f.name, ToString(f.type), Band(f.tolerance), Count(s.points),
          Signed(s.mean_mm, 3), Fixed(s.sigma_mm, 3), Signed(s.min_mm, 3), Signed(s.max_mm, 3),
          Fixed(s.percent_in_band, 1), form, FaceVerdictLabel(f)};
}

void TableRow(Context& ctx, double y, const std::vector<std::string>& cells, PdfFont font, Rgb fill, Rgb verdict_fill,
              bool verdict_cell) {
  PdfCanvas& c = ctx.canvas;
  const double scale = ctx.content_width() / 515.0;  // columns are laid out for A4's 515 pt
  c.FillRect(kMargin, y, ctx.content_width(), kRowHeight, fill);
  double x = kMargin;
  for (size_t i = 0; i < cells.size(); ++i) {
    const Column& col = kColumns[i];
    const double cw = col.width * scale;
    const bool verdict = verdict_cell && i + 1 == cells.size();
    if (verdict) {
      c.FillRect(x + 1, y + 1.5, cw - 2, kRowHeight - 3, verdict_fill);
      // Shrink long labels ("NOT INSPECTED") rather than cut them.
      const double size = std::min(6.5, 6.5 * (cw - 4) / std::max(1.0, c.TextWidth(cells[i], PdfFont::kBold, 6.5)));
      c.TextCentred(x + 0.5 * cw, y + 9, cells[i], PdfFont::kBold, size, {255, 255, 255});
    } else {
      const std::string t = c.Fit(cells[i], font, 7.2, cw - 4);
      if (col.right) {
        c.TextRight(x + cw - 2, y + 9, t, font, 7.2, kInk);
      } else {
        c.Text(x + 2, y + 9, t, font, 7.2, kInk);
      }
    }
    x += cw;
  }
}

void TableHeader(Context& ctx, double y) {
  PdfCanvas& c = ctx.canvas;
  const double scale = ctx.content_width() / 515.0;
  c.FillRect(kMargin, y, ctx.content_width(), 20, {45, 70, 110});
  double x = kMargin;
  for (const Column& col : kColumns) {
    const double cw = col.width * scale;
    const Rgb white{255, 255, 255};
    if (col.right) {
      c.TextRight(x + cw - 2, y + 9, col.title, PdfFont::kBold, 7, white);
      c.TextRight(x + cw - 2, y + 17, col.unit, PdfFont::kRegular, 6.5, white);
    } else {
      c.Text(x + 2, y + 9, col.title, PdfFont::kBold, 7, white);
      c.Text(x + 2, y + 17, col.unit, PdfFont::kRegular, 6.5, white);
    }
    x += cw;
  }
}

}  // namespace

int FaceTableRowsPerPage(const Context& ctx) {
  return std::max(1, static_cast<int>((ctx.bottom() - 30 - (kTableTop + 20)) / kRowHeight));
}

int FaceTablePages(const Context& ctx) {
  const int rows = static_cast<int>(ctx.result.faces.size()) + 1;  // + the part row
  const int per_page = FaceTableRowsPerPage(ctx);
  return (rows + per_page - 1) / per_page;
}

void DrawFaceTable(Context& ctx) {
  const InspectionResult& r = ctx.result;
  const int per_page = FaceTableRowsPerPage(ctx);
  const size_t n = r.faces.size();
  size_t next = 0;
  const int pages = FaceTablePages(ctx);
  for (int p = 0; p < pages; ++p) {
    StartPage(ctx, p == 0 ? "Face table" : "");
    Heading(ctx, kContentTop + 8, p == 0 ? "Face table" : "Face table (continued)");
    TableHeader(ctx, kTableTop);
    double y = kTableTop + 20;
    for (int row = 0; row < per_page && next <= n; ++row, ++next) {
      if (next == n) {  // the whole-part row
        FaceResult part;
        part.stats = r.part;
        part.verdict = r.verdict;
        std::vector<std::string> cells = Cells(part);
        cells[0] = "";
        cells[1] = "Whole part";
        cells[2] = "";
        cells[3] = "own bands";
        cells[10] = "–";
        ctx.canvas.Line(kMargin, y, kMargin + ctx.content_width(), y, 0.8, kInk);
        TableRow(ctx, y, cells, PdfFont::kBold, {255, 255, 255}, VerdictColour(r.verdict), true);
        y += kRowHeight;
        continue;
      }
      const FaceResult& f = r.faces[next];
      Rgb fill = row % 2 ? kShade : Rgb{255, 255, 255};
      if (f.inspected && f.verdict == Verdict::kFail) fill = {252, 226, 226};
      if (f.inspected && f.verdict == Verdict::kRework) fill = {253, 240, 215};
      std::vector<std::string> cells = Cells(f);
      if (!f.inspected) {
        for (size_t i = 4; i + 1 < cells.size(); ++i) cells[i] = "";
      }
      TableRow(ctx, y, cells, PdfFont::kRegular, fill, FaceVerdictColour(f), true);
      if (!f.inspected) {  // the reason spans the statistics columns
        const double scale = ctx.content_width() / 515.0;
        double x0 = kMargin, span = 0;
        for (size_t i = 0; i < 4; ++i) x0 += kColumns[i].width * scale;
        for (size_t i = 4; i + 1 < std::size(kColumns); ++i) span += kColumns[i].width * scale;
        ctx.canvas.Text(x0 + 2, y + 9, ctx.canvas.Fit(f.not_inspected_reason, PdfFont::kRegular, 7.2, span - 4),
                        PdfFont::kRegular, 7.2, kMuted);
      }
      y += kRowHeight;
    }
    ctx.canvas.Text(kMargin, y + 14,
                    "Mean, σ, min, max and % in band over the non-outlier points of each face; "
                    "form: peak-to-valley of the robust fit's residuals.",
                    PdfFont::kRegular, 7, kMuted);
  }
}

}  // namespace cadinspect::pdf_layout
