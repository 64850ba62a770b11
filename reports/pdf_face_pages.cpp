// One page per inspected face of the PDF report: close-up colour map, the statistics block of
// "Visual system for fast and automated inspection of 3D parts" Fig. 7, the histogram with the band
// limits, and the form-fit results.

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/units.h"
#include "reports/pdf_report_layout.h"

namespace cadinspect::pdf_layout {
namespace {

// Tick values for [lo, hi]: multiples of 1, 2 or 5 x 10^k, about `target` of them.
std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo)) return ticks;
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * p;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::fabs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::string Point3(const Eigen::Vector3d& p) {
  return "(" + Fixed(p.x(), 2) + ", " + Fixed(p.y(), 2) + ", " + Fixed(p.z(), 2) + ") mm";
}

// A statistics row: key at x, value right-aligned at x + w.
double StatRow(Context& ctx, double x, double y, double w, const std::string& key, const std::string& value,
               PdfFont font = PdfFont::kRegular) {
  ctx.canvas.Text(x, y, key, PdfFont::kRegular, 8, kMuted);
  ctx.canvas.TextRight(x + w, y, ctx.canvas.Fit(value, font, 8, w * 0.6), font, 8, kInk);
  return y + 11.4;
}

// "flatness 0.030 mm: measured 0.023 mm, OK".
std::string ToleranceCheck(const char* what, const std::optional<double>& tol, double measured) {
  if (!tol) return "";
  const bool ok = std::isfinite(measured) && measured <= *tol;
  return std::string(what) + " " + Fixed(*tol, 3) + " mm: measured " + Fixed(measured, 4) + " mm, " +
         (ok ? "OK" : "NOT OK");
}

void DrawFormFit(Context& ctx, double y, const FaceResult& face) {
  PdfCanvas& c = ctx.canvas;
  y = Heading(ctx, y, "Form fit (orthogonal least squares, then robust IRLS)");
  if (!face.form || !face.form->fitted) {
    c.Text(kMargin, y, face.form ? "No form fit: " + face.form->message
                                 : std::string("No form fit for a ") + ToString(face.type) +
                                       " face (plane, cylinder, sphere and cone faces are fitted).",
           PdfFont::kRegular, 8.5, kMuted);
    return;
  }
  const FormFitResult& f = *face.form;
  const double x = kMargin, col2 = kMargin + 0.5 * ctx.content_width() + 6, kw = 112;
  const char* loss = f.loss == RobustLoss::kTukey ? "Tukey biweight" : f.loss == RobustLoss::kHuber ? "Huber" : "least squares";
  double yl = KeyValue(ctx, x, y, kw, "Fit", std::string(ToString(f.type)) + ", " + loss);
  yl = KeyValue(ctx, x, yl, kw, "Points / inliers", Count(f.points) + " / " + Count(f.inliers));
  yl = KeyValue(ctx, x, yl, kw, "Form error (PV)", Fixed(f.form_error_mm, 4) + " mm", 8.5, kInk);
  if (std::isfinite(f.minimum_zone_mm)) yl = KeyValue(ctx, x, yl, kw, "Minimum zone", Fixed(f.minimum_zone_mm, 4) + " mm");
  yl = KeyValue(ctx, x, yl, kw, "Residuals min / max", Signed(f.min_residual_mm, 4) + " / " + Signed(f.max_residual_mm, 4) + " mm");
  yl = KeyValue(ctx, x, yl, kw, "RMS robust / LS", Fixed(f.rms_mm, 4) + " / " + Fixed(f.least_squares_rms_mm, 4) + " mm");
  yl = KeyValue(ctx, x, yl, kw, "Robust scale", Fixed(f.robust_scale_mm, 4) + " mm");
  const bool plane = f.type == SurfaceType::kPlane, sphere = f.type == SurfaceType::kSphere;
  double yr = KeyValue(ctx, col2, y, kw, plane ? "Point on plane" : sphere ? "Centre" : "Point on axis", Point3(f.point));
  if (!sphere)
    yr = KeyValue(ctx, col2, yr, kw, plane ? "Normal" : "Axis",
                  "(" + Fixed(f.axis.x(), 5) + ", " + Fixed(f.axis.y(), 5) + ", " + Fixed(f.axis.z(), 5) + ")");
  if (std::isfinite(f.radius_mm)) {
    std::string radius = Fixed(f.radius_mm, 4) + " mm";
    if (std::isfinite(f.nominal_radius_mm))
      radius += "  (nominal " + Fixed(f.nominal_radius_mm, 4) + ", " + Signed(f.radius_deviation_mm, 4) + ")";
    yr = KeyValue(ctx, col2, yr, kw, "Radius", radius);
  }
  if (std::isfinite(f.half_angle_rad))
    yr = KeyValue(ctx, col2, yr, kw, "Half angle", Fixed(DegFromRad(f.half_angle_rad), 4) + "°" +
                                                       (std::isfinite(f.half_angle_deviation_deg)
                                                            ? "  (" + Signed(f.half_angle_deviation_deg, 4) + "°)" : ""));
  if (f.has_nominal) {
    yr = KeyValue(ctx, col2, yr, kw, plane ? "Normal vs nominal" : "Axis vs nominal", Fixed(f.axis_angle_deg, 4) + "°");
    yr = KeyValue(ctx, col2, yr, kw, plane ? "Offset vs nominal" : sphere ? "Centre vs nominal" : "Axis offset",
                  Signed(f.position_mm, 4) + " mm");
  }
  y = std::max(yl, yr) + 4;
  const FormTolerances& t = face.tolerance.form;
  const double pv = std::isfinite(f.minimum_zone_mm) ? f.minimum_zone_mm : f.form_error_mm;
  for (const std::string& line :
       {ToleranceCheck("Flatness", t.flatness_mm, pv), ToleranceCheck("Cylindricity", t.cylindricity_mm, f.form_error_mm),
        ToleranceCheck("Circularity", t.circularity_mm, f.form_error_mm),
        ToleranceCheck("Sphericity", t.sphericity_mm, f.form_error_mm),
        ToleranceCheck("Profile", t.profile_mm, f.form_error_mm)}) {
    if (line.empty()) continue;
    const bool ok = line.size() >= 2 && line.compare(line.size() - 2, 2, "OK") == 0 &&
                    line.find("NOT OK") == std::string::npos;
    y = KeyValue(ctx, x, y, kw, "Form tolerance", line, 8.5, ok ? VerdictColour(Verdict::kPass) : VerdictColour(Verdict::kFail));
  }
  if (face.tolerance.size && std::isfinite(f.radius_deviation_mm)) {
    const SizeTolerance& s = *face.tolerance.size;
    const bool ok = f.radius_deviation_mm >= s.lower_mm && f.radius_deviation_mm <= s.upper_mm;
    KeyValue(ctx, x, y, kw, "Size tolerance",
             "radius " + Signed(s.lower_mm, 3) + " / " + Signed(s.upper_mm, 3) + " mm: measured " +
                 Signed(f.radius_deviation_mm, 4) + " mm, " + (ok ? "OK" : "NOT OK"),
             8.5, ok ? VerdictColour(Verdict::kPass) : VerdictColour(Verdict::kFail));
  }
}

}  // namespace

void DrawHistogram(Context& ctx, double x, double y, double w, double h, const Histogram& hist, const ColourScale& scale,
                   double mean_mm) {
  PdfCanvas& c = ctx.canvas;
  const double left = x + 40, right = x + w - 8, top = y + 16, bottom = y + h - 26;
  const double lo = hist.lower_edge_mm, hi = hist.upper_edge_mm();
  if (hist.counts.empty() || !(hi > lo)) return;
  const double max_count = std::max<double>(1.0, static_cast<double>(hist.MaxCount()));
  auto px = [&](double v) { return left + (v - lo) / (hi - lo) * (right - left); };
  auto py = [&](double n) { return bottom - n / max_count * (bottom - top); };
  for (double t : NiceTicks(0, max_count, 4)) {  // horizontal grid and count labels
    c.Line(left, py(t), right, py(t), 0.3, {215, 215, 215});
    c.TextRight(left - 4, py(t) + 2.5, Count(static_cast<int64_t>(std::llround(t))), PdfFont::kRegular, 6.5, kMuted);
  }
  for (size_t i = 0; i < hist.counts.size(); ++i) {
    if (hist.counts[i] == 0) continue;
    const double x0 = px(hist.BinLower(i)), x1 = px(hist.BinUpper(i));
    const double top_y = py(static_cast<double>(hist.counts[i]));
    c.FillRect(x0, top_y, x1 - x0, bottom - top_y, scale.Colour(0.5 * (hist.BinLower(i) + hist.BinUpper(i))));
    c.StrokeRect(x0, top_y, x1 - x0, bottom - top_y, 0.25, {90, 90, 90});
  }
  c.Line(left, bottom, right, bottom, 0.7, kInk);
  c.Line(left, top, left, bottom, 0.7, kInk);
  for (double t : NiceTicks(lo, hi, 8)) {
    c.Line(px(t), bottom, px(t), bottom + 3, 0.5, kInk);
    c.TextCentred(px(t), bottom + 11, Signed(t, 3), PdfFont::kRegular, 6.5, kInk);
  }
  c.TextCentred(0.5 * (left + right), bottom + 22, "signed deviation [mm]  (+ excess material, − missing material)",
                PdfFont::kRegular, 7, kMuted);
  c.Text(x, top - 6, "points", PdfFont::kRegular, 7, kMuted);
  for (const auto& [v, label] : {std::pair{hist.band_lower_mm, "lower "}, std::pair{hist.band_upper_mm, "upper "}}) {
    c.Line(px(v), top - 2, px(v), bottom, 1.0, kInk, true);
    c.TextCentred(px(v), top - 5, label + Signed(v, 3), PdfFont::kBold, 7, kInk);
  }
  if (std::isfinite(mean_mm) && mean_mm >= lo && mean_mm <= hi) {
    c.Line(px(mean_mm), top + 8, px(mean_mm), bottom, 0.8, {30, 60, 160});
    c.Text(px(mean_mm) + 2, top + 14, "mean", PdfFont::kRegular, 6.5, {30, 60, 160});
  }
  if (hist.below > 0)
    c.Text(left + 2, bottom - 4, "◀ " + Count(static_cast<int64_t>(hist.below)) + " beyond", PdfFont::kRegular, 6.5, kInk);
  if (hist.above > 0)
    c.TextRight(right - 2, bottom - 4, Count(static_cast<int64_t>(hist.above)) + " beyond ▶", PdfFont::kRegular, 6.5, kInk);
}

void DrawFacePage(Context& ctx, const FaceImages& images) {
  PdfCanvas& c = ctx.canvas;
  const FaceResult& face = *ctx.result.face(images.face_id);
  const DeviationStatistics& s = face.stats;
  const double x = kMargin, w = ctx.content_width();
  StartPage(ctx, FaceTitle(face) + " · " + FaceVerdictLabel(face));

  // Title bar with the verdict badge.
  c.FillRect(x, 46, w, 30, kShade);
  const std::string title = FaceTitle(face);
  c.Text(x + 8, 66, c.Fit(title, PdfFont::kBold, 13, w - 240), PdfFont::kBold, 13, kInk);
  const std::string sub = std::string(ToString(face.type)) + " · band " + Band(face.tolerance) + " mm";
  c.TextRight(x + w - 118, 65, sub, PdfFont::kRegular, 8.5, kMuted);
  c.FillRect(x + w - 108, 50, 104, 22, FaceVerdictColour(face));
  c.TextCentred(x + w - 56, 66, FaceVerdictLabel(face), PdfFont::kBold, 12, {255, 255, 255});
  double y = 90;
  for (const VerdictReason& reason : face.reasons) {
    if (y > 118) break;
    y = c.Paragraph(x, y, w, reason.text, PdfFont::kRegular, 8, 10, VerdictColour(reason.verdict));
  }
  y += 2;

  // Close-up (left) and the Fig. 7 statistics block (right).
  const double img_w = 0.585 * w, block_x = x + img_w + 14, block_w = w - img_w - 14;
  const double top = y;
  if (images.has_closeup) {
    const RgbImage& img = images.closeup.image;
    const double img_h = img_w * img.height / std::max(1, img.width);
    c.Image(img, x, y, img_w, img_h);
    c.StrokeRect(x, y, img_w, img_h, 0.5, kRule);
    char caption[256];
    std::snprintf(caption, sizeof(caption),
                  "Centred on the worst point (ring), %s mm across; whiskers: point to CAD foot point magnified x%g. "
                  "Grey points: outliers of this face.",
                  Fixed(2 * images.half_width_mm, 1).c_str(), images.whisker_factor);
    y = c.Paragraph(x, y + img_h + 10, img_w, caption, PdfFont::kRegular, 7, 8.5, kMuted);
  } else {
    c.Text(x, y + 12, "No labelled point on this face: no close-up.", PdfFont::kRegular, 9, kMuted);
    y += 20;
  }
  double by = top + 10;
  c.Text(block_x, by, "Tolerance report — face " + std::to_string(face.id), PdfFont::kBold, 9, kInk);
  c.Line(block_x, by + 4, block_x + block_w, by + 4, 0.5, kRule);
  by += 16;
  by = StatRow(ctx, block_x, by, block_w, "Number of points", Count(s.points));
  by = StatRow(ctx, block_x, by, block_w, "Number of outliers", Count(s.outliers));
  by = StatRow(ctx, block_x, by, block_w, "Number of non-outliers", Count(s.non_outliers));
  by = StatRow(ctx, block_x, by, block_w, "Arithmetic mean (non-outl.)", Signed(s.mean_mm, 4) + " mm", PdfFont::kBold);
  by = StatRow(ctx, block_x, by, block_w, "Variance (σ²)", Fixed(s.variance_mm2, 6) + " mm²");
  by = StatRow(ctx, block_x, by, block_w, "Standard deviation (σ)", Fixed(s.sigma_mm, 4) + " mm", PdfFont::kBold);
  by = StatRow(ctx, block_x, by, block_w, "Minimum value", Signed(s.min_mm, 4) + " mm", PdfFont::kBold);
  by = StatRow(ctx, block_x, by, block_w, "Maximum value", Signed(s.max_mm, 4) + " mm", PdfFont::kBold);
  c.Line(block_x, by - 7, block_x + block_w, by - 7, 0.3, kRule);
  by += 2;
  by = StatRow(ctx, block_x, by, block_w, "Median / RMS", Signed(s.median_mm, 4) + " / " + Fixed(s.rms_mm, 4) + " mm");
  by = StatRow(ctx, block_x, by, block_w, "p1 / p99", Signed(s.p1_mm, 4) + " / " + Signed(s.p99_mm, 4) + " mm");
  by = StatRow(ctx, block_x, by, block_w, "p0.1 / p99.9", Signed(s.p0_1_mm, 4) + " / " + Signed(s.p99_9_mm, 4) + " mm");
  by = StatRow(ctx, block_x, by, block_w, "In band", Fixed(s.percent_in_band, 2) + " %", PdfFont::kBold);
  by = StatRow(ctx, block_x, by, block_w, "Below / above band", Count(s.below_band) + " / " + Count(s.above_band));
  by = StatRow(ctx, block_x, by, block_w, "Cp / Cpk", Fixed(s.cp, 2) + " / " + Fixed(s.cpk, 2));
  by = StatRow(ctx, block_x, by, block_w, "Coverage",
               Fixed(100.0 * s.coverage, 1) + " % of " + Fixed(s.area_mm2, 1) + " mm²");
  if (s.worst_excess.valid) {
    by = StatRow(ctx, block_x, by, block_w, "Worst excess", Signed(s.worst_excess.deviation_mm, 4) + " mm");
    c.TextRight(block_x + block_w, by - 2, "at " + Point3(s.worst_excess.point_in_cad), PdfFont::kRegular, 6.5, kMuted);
    by += 8;
  }
  if (s.worst_deficit.valid) {
    by = StatRow(ctx, block_x, by, block_w, "Worst deficit", Signed(s.worst_deficit.deviation_mm, 4) + " mm");
    c.TextRight(block_x + block_w, by - 2, "at " + Point3(s.worst_deficit.point_in_cad), PdfFont::kRegular, 6.5, kMuted);
    by += 8;
  }
  if (s.excess_volume_mm3 > 0.0)
    by = StatRow(ctx, block_x, by, block_w, "Excess to remove (est.)", Fixed(s.excess_volume_mm3, 2) + " mm³");
  y = std::max(y, by) + 10;

  // Histogram, then the form fit.
  y = Heading(ctx, y, "Deviation histogram (non-outliers)");
  const double hist_h = std::min(190.0, std::max(120.0, ctx.bottom() - y - 150));
  DrawHistogram(ctx, x, y, w, hist_h, images.histogram, images.scale, s.mean_mm);
  y += hist_h + 14;
  DrawFormFit(ctx, y, face);
}

}  // namespace cadinspect::pdf_layout
