#include "reports/histogram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.h"
#include "common/number_format.h"

namespace cadinspect {

bool HistogramOptions::Check(std::string* error) const {
  if (target_bins < 4 || target_bins > 200) {
    if (error) *error = "HistogramOptions::target_bins = " + std::to_string(target_bins) + ", must be in [4, 200]";
    return false;
  }
  if (!(max_band_widths_outside >= 0.5) || !std::isfinite(max_band_widths_outside)) {
    if (error) *error = "HistogramOptions::max_band_widths_outside must be finite and >= 0.5";
    return false;
  }
  return true;
}

uint64_t Histogram::MaxCount() const {
  uint64_t m = 0;
  for (uint64_t c : counts) m = std::max(m, c);
  return m;
}

Histogram ComputeHistogram(std::span<const double> values, double band_lower, double band_upper,
                           const HistogramOptions& options_in) {
  HistogramOptions options = options_in;
  if (!options.Check(nullptr)) options = HistogramOptions();
  Histogram h;
  h.band_lower_mm = band_lower;
  h.band_upper_mm = band_upper;
  if (!(band_upper > band_lower)) band_upper = band_lower + 1e-3;  // degenerate band: still a histogram
  const double bw = band_upper - band_lower;
  double vmin = band_lower, vmax = band_upper;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  const double lo = std::max(std::min(vmin, band_lower - 0.5 * bw), band_lower - options.max_band_widths_outside * bw);
  const double hi = std::min(std::max(vmax, band_upper + 0.5 * bw), band_upper + options.max_band_widths_outside * bw);
  // Bin width = band width / m so that both limits are bin edges.
  const double w0 = (hi - lo) / options.target_bins;
  const int m = std::clamp(static_cast<int>(std::lround(bw / w0)), 1, 200);
  const double w = bw / m;
  const int left = static_cast<int>(std::ceil((band_lower - lo) / w - 1e-9));
  const int right = static_cast<int>(std::ceil((hi - band_upper) / w - 1e-9));
  h.bin_width_mm = w;
  h.lower_edge_mm = band_lower - left * w;
  const int k_lower = left, k_upper = left + m, n = left + m + right;
  h.counts.assign(static_cast<size_t>(n), 0);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++h.total;
    const double u = (v - h.lower_edge_mm) / w;
    long idx;
    if (v > band_upper) {
      idx = std::max<long>(static_cast<long>(std::ceil(u)) - 1, k_upper);  // (lo, hi]
    } else if (v >= band_lower) {
      idx = std::clamp<long>(static_cast<long>(std::floor(u)), k_lower, k_upper - 1);
    } else {
      idx = std::min<long>(static_cast<long>(std::floor(u)), k_lower - 1);  // [lo, hi)
    }
    if (idx < 0) {
      ++h.below;
    } else if (idx >= n) {
      ++h.above;
    } else {
      ++h.counts[static_cast<size_t>(idx)];
    }
  }
  return h;
}

namespace {

cv::Scalar ToScalar(const Rgb& c) { return cv::Scalar(c.r, c.g, c.b); }

void Text(cv::Mat& m, const std::string& s, int x, int y, double scale = 0.4) {
  cv::putText(m, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(25, 25, 25), 1, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale = 0.4) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}

}  // namespace

RgbImage RenderHistogram(const Histogram& h, const ColourScale& scale, int width_px, int height_px,
                         const std::string& title) {
  RgbImage img;
  img.width = std::max(width_px, 120);
  img.height = std::max(height_px, 80);
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 3, 255);
  cv::Mat m(img.height, img.width, CV_8UC3, img.pixels.data());
  const int left = 52, right = img.width - 12, top = 28, bottom = img.height - 34;
  if (!title.empty()) Text(m, title, 6, 16, 0.5);
  const size_t n = h.counts.size();
  const double max_count = std::max<double>(1.0, static_cast<double>(h.MaxCount()));
  const double x_lo = h.lower_edge_mm, x_hi = h.upper_edge_mm();
  auto xpix = [&](double v) { return left + (v - x_lo) / (x_hi - x_lo) * (right - left); };
  auto ypix = [&](double c) { return bottom - c / max_count * (bottom - top); };
  for (size_t i = 0; i < n; ++i) {
    if (h.counts[i] == 0) continue;
    const double centre = 0.5 * (h.BinLower(i) + h.BinUpper(i));
    const cv::Point a(cvRound(xpix(h.BinLower(i))), cvRound(ypix(static_cast<double>(h.counts[i]))));
    const cv::Point b(cvRound(xpix(h.BinUpper(i))) - 1, bottom);
    cv::rectangle(m, a, b, ToScalar(scale.Colour(centre)), cv::FILLED);
    cv::rectangle(m, a, b, cv::Scalar(90, 90, 90), 1);
  }
  cv::line(m, cv::Point(left, bottom), cv::Point(right, bottom), cv::Scalar(25, 25, 25), 1);
  cv::line(m, cv::Point(left, top), cv::Point(left, bottom), cv::Scalar(25, 25, 25), 1);
  for (double limit : {h.band_lower_mm, h.band_upper_mm}) {  // dashed band limits
    const int x = cvRound(xpix(limit));
    for (int y = top; y < bottom; y += 8) cv::line(m, cv::Point(x, y), cv::Point(x, std::min(y + 4, bottom)), cv::Scalar(0, 0, 0), 2);
    const std::string label = FormatSignedMm(limit);
    Text(m, label, x - TextWidth(label) / 2, bottom + 14);
  }
  const std::string lo_label = FormatSignedMm(x_lo), hi_label = FormatSignedMm(x_hi);
  Text(m, lo_label, left, bottom + 28);
  Text(m, hi_label, right - TextWidth(hi_label), bottom + 28);
  Text(m, "deviation [mm]", (left + right) / 2 - TextWidth("deviation [mm]") / 2, bottom + 28);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%llu", static_cast<unsigned long long>(max_count));
  Text(m, buf, left - 6 - TextWidth(buf), top + 5);
  Text(m, "0", left - 6 - TextWidth("0"), bottom + 4);
  Text(m, "points", 4, (top + bottom) / 2);
  return img;
}

std::string FormatHistogramsCsv(const std::vector<int>& face_ids, const std::vector<Histogram>& histograms) {
  std::string out = "face_id,bin_lower_mm,bin_upper_mm,count,in_band\n";
  char buf[160];
  for (size_t f = 0; f < histograms.size() && f < face_ids.size(); ++f) {
    const Histogram& h = histograms[f];
    if (h.below > 0) {
      std::snprintf(buf, sizeof(buf), "%d,-inf,%.6f,%llu,0\n", face_ids[f], h.lower_edge_mm,
                    static_cast<unsigned long long>(h.below));
      out += buf;
    }
    for (size_t i = 0; i < h.counts.size(); ++i) {
      const double centre = 0.5 * (h.BinLower(i) + h.BinUpper(i));
      const int in_band = centre >= h.band_lower_mm && centre <= h.band_upper_mm;
      std::snprintf(buf, sizeof(buf), "%d,%.6f,%.6f,%llu,%d\n", face_ids[f], h.BinLower(i), h.BinUpper(i),
                    static_cast<unsigned long long>(h.counts[i]), in_band);
      out += buf;
    }
    if (h.above > 0) {
      std::snprintf(buf, sizeof(buf), "%d,%.6f,inf,%llu,0\n", face_ids[f], h.upper_edge_mm(),
                    static_cast<unsigned long long>(h.above));
      out += buf;
    }
  }
  return out;
}

Status WriteHistogramsCsv(const std::string& path, const std::vector<int>& face_ids,
                          const std::vector<Histogram>& histograms) {
  if (face_ids.size() != histograms.size())
    return Status::InvalidArgument("WriteHistogramsCsv: one face id per histogram expected");
  return WriteFileAtomically(path, FormatHistogramsCsv(face_ids, histograms));
}

}  // namespace cadinspect
