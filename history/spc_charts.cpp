#include "history/spc_charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.h"
#include "reports/pdf_canvas.h"

namespace cadinspect {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kLimit(200, 40, 40), kCentre(40, 120, 40),
    kBand(60, 60, 200), kAlarm(220, 0, 0), kLine(30, 90, 180);

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// One panel: a series with horizontal reference lines, inside rect of image.
struct Reference {
  double value;
  cv::Scalar colour;
  std::string label;
};

// y[i] is drawn in slot first_slot + i of slots (so the moving ranges line up under their
// parts); the axis numbers the slots from 1.
void DrawPanel(cv::Mat& img, const cv::Rect& rect, const std::string& title, const std::vector<double>& y,
               int first_slot, int slots, const std::vector<Reference>& refs, const std::vector<bool>& alarm) {
  cv::rectangle(img, rect, kInk, 1);
  cv::putText(img, title, {rect.x + 6, rect.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
  if (y.empty()) return;
  double lo = *std::min_element(y.begin(), y.end()), hi = *std::max_element(y.begin(), y.end());
  for (const Reference& r : refs) {
    if (std::isfinite(r.value)) lo = std::min(lo, r.value), hi = std::max(hi, r.value);
  }
  if (!(hi > lo)) hi = lo + 1.0, lo -= 1.0;
  const double pad = 0.08 * (hi - lo);
  lo -= pad, hi += pad;
  const int n = static_cast<int>(y.size());
  auto px = [&](int i) {
    const int slot = first_slot + i;
    return rect.x + 10 + static_cast<int>(std::lround((rect.width - 70.0) * (slots > 1 ? double(slot) / (slots - 1) : 0.5)));
  };
  auto py = [&](double v) { return rect.y + rect.height - static_cast<int>(std::lround((v - lo) / (hi - lo) * rect.height)); };
  for (const Reference& r : refs) {
    if (!std::isfinite(r.value)) continue;
    cv::line(img, {rect.x, py(r.value)}, {rect.x + rect.width, py(r.value)}, r.colour, 1, cv::LINE_AA);
    cv::putText(img, r.label + " " + Fmt(r.value), {rect.x + rect.width - 150, py(r.value) - 3}, cv::FONT_HERSHEY_SIMPLEX,
                0.38, r.colour, 1, cv::LINE_AA);
  }
  // Part numbers along the bottom, about ten of them.
  const int step = std::max(1, slots / 10);
  for (int slot = 0; slot < slots; slot += step) {
    const int i = slot - first_slot, x = px(i);
    cv::line(img, {x, rect.y + rect.height}, {x, rect.y + rect.height + 4}, kInk, 1);
    cv::putText(img, std::to_string(slot + 1), {x - 6, rect.y + rect.height + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.38, kInk,
                1, cv::LINE_AA);
  }
  for (int i = 1; i < n; ++i) cv::line(img, {px(i - 1), py(y[i - 1])}, {px(i), py(y[i])}, kLine, 1, cv::LINE_AA);
  for (int i = 0; i < n; ++i) {
    const bool red = i < static_cast<int>(alarm.size()) && alarm[static_cast<size_t>(i)];
    cv::circle(img, {px(i), py(y[i])}, red ? 4 : 3, red ? kAlarm : kLine, cv::FILLED, cv::LINE_AA);
  }
}

RgbImage ToImage(const cv::Mat& mat) {
  RgbImage out;
  out.width = mat.cols;
  out.height = mat.rows;
  out.pixels.assign(mat.data, mat.data + mat.total() * 3);
  return out;
}

}  // namespace

RgbImage RenderIndividualsChart(const SpcSummary& s, const std::vector<SeriesPoint>& points, const SpcChartInfo& info,
                                int width_px, int height_px) {
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<double> values;
  for (const SeriesPoint& p : points) values.push_back(p.value);
  std::vector<bool> alarm(values.size(), false);
  for (const SpcAlarm& a : s.alarms) alarm[static_cast<size_t>(a.point)] = true;
  const int top = 30, gap = 50, h1 = (height_px - top - gap - 30) * 3 / 5, h2 = height_px - top - gap - 30 - h1;
  DrawPanel(img, {50, top, width_px - 70, h1}, "Individuals: " + info.characteristic + (info.unit.empty() ? "" : " (" + info.unit + ")"),
            values, 0, static_cast<int>(values.size()),
            {{s.individuals.upper, kLimit, "UCL"}, {s.individuals.centre, kCentre, "CL"}, {s.individuals.lower, kLimit, "LCL"},
             {s.upper_spec, kBand, "USL"}, {s.lower_spec, kBand, "LSL"}},
            alarm);
  DrawPanel(img, {50, top + h1 + gap, width_px - 70, h2}, "Moving range", s.moving_ranges, 1, static_cast<int>(values.size()),
            {{s.moving_range.upper, kLimit, "UCL"}, {s.moving_range.centre, kCentre, "MR-bar"}}, {});
  return ToImage(img);
}

RgbImage RenderSubgroupChart(const SpcSummary& s, const SpcChartInfo& info, int width_px, int height_px) {
  if (s.subgroup_means.empty() || !std::isfinite(s.xbar.centre)) return {};
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int top = 30, gap = 50, h1 = (height_px - top - gap - 30) / 2, h2 = height_px - top - gap - 30 - h1;
  std::vector<bool> out_of_control;
  for (double m : s.subgroup_means) out_of_control.push_back(m > s.xbar.upper || m < s.xbar.lower);
  DrawPanel(img, {50, top, width_px - 70, h1}, "X-bar, subgroups of " + std::to_string(s.subgroup_size) + ": " + info.characteristic,
            s.subgroup_means, 0, static_cast<int>(s.subgroup_means.size()), {{s.xbar.upper, kLimit, "UCL"}, {s.xbar.centre, kCentre, "CL"}, {s.xbar.lower, kLimit, "LCL"}},
            out_of_control);
  std::vector<bool> range_out;
  for (double r : s.subgroup_ranges) range_out.push_back(r > s.range.upper || r < s.range.lower);
  DrawPanel(img, {50, top + h1 + gap, width_px - 70, h2}, "Range", s.subgroup_ranges, 0, static_cast<int>(s.subgroup_ranges.size()),
            {{s.range.upper, kLimit, "UCL"}, {s.range.centre, kCentre, "R-bar"}, {s.range.lower, kLimit, "LCL"}}, range_out);
  return ToImage(img);
}

std::string SpcCsvText(const SpcSummary& s, const std::vector<SeriesPoint>& points) {
  std::string out = "point,inspection_id,serial,date_utc,value,moving_range,centre,lcl,ucl,alarms\n";
  std::vector<std::string> rules(points.size());
  for (const SpcAlarm& a : s.alarms) {
    std::string& r = rules[static_cast<size_t>(a.point)];
    r += (r.empty() ? "" : "; ") + std::string(ToString(a.rule));
  }
  char buf[256];
  for (size_t i = 0; i < points.size(); ++i) {
    const SeriesPoint& p = points[i];
    std::string serial = p.serial;
    if (serial.find_first_of(",\"\n") != std::string::npos) {
      std::string q = "\"";
      for (char c : serial) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      serial = q + "\"";
    }
    std::snprintf(buf, sizeof(buf), "%zu,%lld,", i + 1, static_cast<long long>(p.inspection_id));
    out += buf + serial + "," + p.date_utc;
    std::snprintf(buf, sizeof(buf), ",%.9g,", p.value);
    out += buf;
    if (i > 0) std::snprintf(buf, sizeof(buf), "%.9g", s.moving_ranges[i - 1]), out += buf;
    std::snprintf(buf, sizeof(buf), ",%.9g,%.9g,%.9g,", s.individuals.centre, s.individuals.lower, s.individuals.upper);
    out += buf + rules[i] + "\n";
  }
  return out;
}

Status WriteSpcOutputs(const std::string& prefix, const SpcSummary& s, const std::vector<SeriesPoint>& points,
                       const SpcChartInfo& info, long long creation_time_utc) {
  const RgbImage imr = RenderIndividualsChart(s, points, info, 1200, 760);
  const RgbImage xr = RenderSubgroupChart(s, info, 1200, 620);
  if (Status st = WritePng(imr, prefix + "_imr.png"); !st.ok()) return st;
  if (!xr.empty()) {
    if (Status st = WritePng(xr, prefix + "_xbar_r.png"); !st.ok()) return st;
  }
  if (Status st = WriteFileAtomically(prefix + ".csv", SpcCsvText(s, points)); !st.ok()) return st;

  PdfCanvasOptions options;
  options.title = "SPC " + info.characteristic;
  options.creator = "CADInspect";
  options.creation_time_utc = static_cast<std::time_t>(creation_time_utc);
  std::unique_ptr<PdfCanvas> pdf;
  if (Status st = PdfCanvas::Create(options, &pdf); !st.ok()) return st;
  pdf->AddPage();
  const double margin = 40, width = pdf->page_width() - 2 * margin;
  double y = margin + 14;
  pdf->Text(margin, y, "Statistical process control — " + info.characteristic, PdfFont::kBold, 14);
  y += 16;
  pdf->Text(margin, y, pdf->Fit(info.database, PdfFont::kRegular, 8, width), PdfFont::kRegular, 8, {90, 90, 90});
  y += 14;
  const std::string figures = std::to_string(s.points) + " parts (limits from the first " + std::to_string(s.baseline_points) +
                              "); mean " + Fmt(s.mean) + ", sigma within " + Fmt(s.sigma_within) + ", overall " +
                              Fmt(s.sigma_overall) +
                              (std::isfinite(s.cpk) ? "; Cp " + Fmt(s.cp) + ", Cpk " + Fmt(s.cpk) + ", Pp " + Fmt(s.pp) +
                                                          ", Ppk " + Fmt(s.ppk)
                                                    : std::string()) +
                              (s.message.empty() ? "" : "; " + s.message);
  y = pdf->Paragraph(margin, y, width, figures, PdfFont::kRegular, 9, 12);
  const double imr_h = width * imr.height / imr.width;
  pdf->Image(imr, margin, y, width, imr_h);
  y += imr_h + 6;
  if (!xr.empty()) {
    const double xr_h = std::min(width * xr.height / xr.width, pdf->page_height() - margin - y - 90);
    pdf->Image(xr, margin, y, xr_h * xr.width / xr.height, xr_h);
    y += xr_h + 14;
  }
  std::string alarms = s.alarms.empty() ? "No alarm." : std::to_string(s.alarms.size()) + " alarms: ";
  for (size_t i = 0; i < s.alarms.size() && i < 12; ++i) {
    alarms += (i ? "; " : "") + std::string(ToString(s.alarms[i].rule)) + " at part " + std::to_string(s.alarms[i].point + 1);
  }
  if (s.alarms.size() > 12) alarms += "; … (all in the CSV)";
  pdf->Paragraph(margin, y, width, alarms, PdfFont::kRegular, 9, 12, s.alarms.empty() ? Rgb{20, 20, 20} : Rgb{180, 0, 0});
  return pdf->Save(prefix + ".pdf");
}

}  // namespace cadinspect
