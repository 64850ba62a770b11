#include "gui/view_state.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/number_format.h"

namespace cadinspect {
namespace {

std::string Fixed(double v, int decimals = 4) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// A point has a deviation worth colouring when it is labelled with an inspected face.
bool HasDeviation(const PointRecord& p) {
  return p.face_id > 0 && std::isfinite(p.deviation_mm) &&
         (p.status == PointStatus::kInBand || p.status == PointStatus::kAbove ||
          p.status == PointStatus::kBelow);
}

}  // namespace

bool ViewSettings::Check(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "ViewSettings::" + m;
    return false;
  };
  if (!(lower_mm < upper_mm)) return fail("lower_mm = " + Fixed(lower_mm) + ", must be < upper_mm = " + Fixed(upper_mm));
  if (!std::isfinite(threshold_mm)) return fail("threshold_mm must be finite");
  if (selected_face < 0) return fail("selected_face = " + std::to_string(selected_face) + ", must be >= 0");
  if (!(segment_magnification > 0)) return fail("segment_magnification must be > 0");
  if (segment_worst_n < 0) return fail("segment_worst_n must be >= 0");
  if (!(cad_opacity >= 0 && cad_opacity <= 1)) return fail("cad_opacity = " + Fixed(cad_opacity) + ", must be in [0, 1]");
  return true;
}

ViewState::ViewState(const InspectionResult& result) : result_(result) {
  point_face_.resize(result_.points.size());
  point_deviation_.resize(result_.points.size());
  for (size_t i = 0; i < result_.points.size(); ++i) {
    const PointRecord& p = result_.points[i];
    point_face_[i] = p.face_id;
    point_deviation_[i] = HasDeviation(p) ? p.deviation_mm : std::numeric_limits<double>::quiet_NaN();
  }
  SelectFace(0);
}

ColourScale ViewState::MakeScale(double lower_mm, double upper_mm) const {
  ColourScaleOptions o;
  o.mode = settings_.mode;
  o.lower_mm = lower_mm;
  o.upper_mm = upper_mm;
  o.threshold_mm = settings_.threshold_mm;
  const DeviationStatistics& s =
      settings_.selected_face > 0 && result_.face(settings_.selected_face)
          ? result_.face(settings_.selected_face)->stats
          : result_.part;
  const double lo = std::isfinite(s.p0_1_mm) ? s.p0_1_mm : lower_mm;
  const double hi = std::isfinite(s.p99_9_mm) ? s.p99_9_mm : upper_mm;
  const auto [dmin, dmax] = SuggestDisplayRange(lower_mm, upper_mm, lo, hi);
  o.display_min_mm = dmin;
  o.display_max_mm = dmax;
  return ColourScale(o);
}

bool ViewState::SetSettings(const ViewSettings& settings, std::string* error) {
  if (!settings.Check(error)) return false;
  settings_ = settings;
  Recompute();
  return true;
}

void ViewState::SelectFace(int face_id) {
  ViewSettings s = settings_;
  s.selected_face = result_.face(face_id) ? face_id : 0;
  // The interval shown is the selected face's band, or the first inspected face's band.
  const FaceResult* band_face = result_.face(s.selected_face);
  if (!band_face) {
    for (const FaceResult& f : result_.faces) {
      if (f.inspected) {
        band_face = &f;
        break;
      }
    }
  }
  if (band_face) {
    s.lower_mm = band_face->tolerance.lower_mm;
    s.upper_mm = band_face->tolerance.upper_mm;
  }
  s.use_face_bands = true;
  settings_ = s;
  Recompute();
}

void ViewState::Recompute() {
  scale_ = MakeScale(settings_.lower_mm, settings_.upper_mm);
  face_scales_.clear();
  const bool per_face = settings_.use_face_bands && settings_.mode == ColourScaleMode::kToleranceBand;
  if (per_face) {
    face_scales_.reserve(result_.faces.size() + 1);
    face_scales_.push_back(scale_);
    for (const FaceResult& f : result_.faces) {
      face_scales_.push_back(f.tolerance.lower_mm < f.tolerance.upper_mm
                                 ? MakeScale(f.tolerance.lower_mm, f.tolerance.upper_mm)
                                 : scale_);
    }
  }
  SelectShown();
  colours_.resize(shown_.size());
  // Colours and counts of the shown points, in parallel blocks: a million points after each
  // interval edit. The counts are sums, so the result does not depend on the blocks.
  const auto count_block = [&](const tbb::blocked_range<size_t>& range, ViewCounts c) {
    for (size_t k = range.begin(); k != range.end(); ++k) {
      const size_t i = shown_[k];
      const double d = point_deviation_[i];
      if (std::isnan(d)) {
        colours_[k] = scale_.no_data_colour();
        ++c.no_data;
        continue;
      }
      const int face = point_face_[i];
      const ColourScale& scale =
          per_face && static_cast<size_t>(face) < face_scales_.size() ? face_scales_[face] : scale_;
      colours_[k] = scale.Colour(d);
      const double lower = per_face ? scale.options().lower_mm : settings_.lower_mm;
      const double upper = per_face ? scale.options().upper_mm : settings_.upper_mm;
      if (settings_.mode == ColourScaleMode::kThreshold) {
        (d >= settings_.threshold_mm ? c.above : c.in_band)++;
      } else if (d > upper) {
        ++c.above;
      } else if (d < lower) {
        ++c.below;
      } else {
        ++c.in_band;
      }
    }
    return c;
  };
  const auto add = [](ViewCounts a, const ViewCounts& b) {
    a.in_band += b.in_band;
    a.above += b.above;
    a.below += b.below;
    a.no_data += b.no_data;
    return a;
  };
  counts_ = tbb::parallel_reduce(tbb::blocked_range<size_t>(0, shown_.size(), 16384), ViewCounts{}, count_block, add);
  counts_.shown = shown_.size();
  SelectSegments();
}

// Segments: every shown point with a foot point on a selected face; on the whole part the N
// largest |deviation| (a million segments would hide the part). They do not depend on the
// interval either.
void ViewState::SelectSegments() {
  const SegmentKey key{settings_.selected_face, settings_.hide_outliers, settings_.show_segments,
                       settings_.segment_worst_n};
  if (key == segments_key_) return;
  segments_key_ = key;
  segment_points_.clear();
  if (!settings_.show_segments) return;
  const auto& points = result_.points;
  for (size_t i : shown_) {
    if (!std::isnan(point_deviation_[i]) && points[i].foot_in_cad.allFinite()) segment_points_.push_back(i);
  }
  if (settings_.selected_face == 0 && segment_points_.size() > static_cast<size_t>(settings_.segment_worst_n)) {
    const auto by_size = [&](size_t a, size_t b) {
      const double da = std::abs(point_deviation_[a]), db = std::abs(point_deviation_[b]);
      return da != db ? da > db : a < b;
    };
    std::nth_element(segment_points_.begin(), segment_points_.begin() + settings_.segment_worst_n,
                     segment_points_.end(), by_size);
    segment_points_.resize(settings_.segment_worst_n);
    std::sort(segment_points_.begin(), segment_points_.end());
  }
}

// The shown points change only with the selection: interval and threshold edits keep them.
void ViewState::SelectShown() {
  if (shown_face_ == settings_.selected_face && shown_hide_ == settings_.hide_outliers) return;
  shown_face_ = settings_.selected_face;
  shown_hide_ = settings_.hide_outliers;
  shown_.clear();
  shown_deviations_.clear();
  for (size_t i = 0; i < point_face_.size(); ++i) {
    if (shown_face_ > 0 && point_face_[i] != shown_face_) continue;
    const bool has = !std::isnan(point_deviation_[i]);
    if (!has && shown_hide_) continue;
    shown_.push_back(i);
    if (has) shown_deviations_.push_back(point_deviation_[i]);
  }
}

Eigen::Vector3d ViewState::SegmentEnd(size_t index) const {
  const PointRecord& p = result_.points[index];
  return p.foot_in_cad + settings_.segment_magnification * (p.p_in_cad - p.foot_in_cad);
}

std::string ViewState::FaceReport(int face_id) const {
  std::ostringstream out;
  const FaceResult* f = result_.face(face_id);
  const DeviationStatistics& s = f ? f->stats : result_.part;
  if (f) {
    out << "TOLERANCE REPORT  FACE " << f->id;
    if (!f->name.empty()) out << " \"" << f->name << "\"";
    out << "  (" << ToString(f->type) << ")\n";
    out << "Band:                      [" << FormatSignedMm(f->tolerance.lower_mm) << ", "
        << FormatSignedMm(f->tolerance.upper_mm) << "] mm\n";
    out << "Verdict:                   " << FaceVerdictString(*f) << "\n";
  } else {
    out << "TOLERANCE REPORT  WHOLE PART\n";
    out << "Verdict:                   " << ToString(result_.verdict) << "\n";
  }
  out << "Number of points:          " << s.points << "\n"
      << "Number of outliers:        " << s.outliers << "\n"
      << "Number of non-outliers:    " << s.non_outliers << "\n"
      << "Mean (non-outliers):       " << Fixed(s.mean_mm) << " mm\n"
      << "Variance (sigma^2):        " << Fixed(s.variance_mm2, 6) << " mm^2\n"
      << "Standard deviation:        " << Fixed(s.sigma_mm) << " mm\n"
      << "Minimum:                   " << Fixed(s.min_mm) << " mm\n"
      << "Maximum:                   " << Fixed(s.max_mm) << " mm\n"
      << "Median / RMS:              " << Fixed(s.median_mm) << " / " << Fixed(s.rms_mm) << " mm\n"
      << "In band:                   " << Fixed(s.percent_in_band, 2) << " %\n"
      << "Cp / Cpk:                  " << Fixed(s.cp, 2) << " / " << Fixed(s.cpk, 2) << "\n"
      << "Coverage:                  " << Fixed(100.0 * s.coverage, 1) << " % of "
      << Fixed(s.area_mm2, 1) << " mm^2\n";
  if (f && f->form && f->form->fitted) {
    const FormFitResult& fit = *f->form;
    out << "Form fit (" << ToString(fit.loss) << "):  form error " << Fixed(fit.form_error_mm) << " mm";
    if (std::isfinite(fit.minimum_zone_mm)) out << ", minimum zone " << Fixed(fit.minimum_zone_mm) << " mm";
    if (std::isfinite(fit.radius_mm)) out << ", radius " << Fixed(fit.radius_mm) << " mm";
    out << "\n";
  }
  if (f) {
    for (const VerdictReason& r : f->reasons) out << "- " << r.text << "\n";
  }
  return out.str();
}

std::string ViewState::PointReport(size_t index) const {
  if (index >= result_.points.size()) return "";
  const PointRecord& p = result_.points[index];
  std::ostringstream out;
  out << "POINT " << index << "  (" << Fixed(p.p_in_cad.x(), 3) << ", " << Fixed(p.p_in_cad.y(), 3) << ", "
      << Fixed(p.p_in_cad.z(), 3) << ") mm\n"
      << "Face:            " << (p.face_id > 0 ? std::to_string(p.face_id) : std::string("none")) << "  ("
      << ToString(p.reason) << ", " << ToString(p.status) << ")\n";
  if (p.face_id == 0 && p.nearest_face_id > 0) out << "Nearest face:    " << p.nearest_face_id << "\n";
  out << "Deviation:       " << (std::isfinite(p.deviation_mm) ? FormatSignedMm(p.deviation_mm, 4) : "-") << " mm\n"
      << "Normal angle:    " << Fixed(p.normal_angle_deg, 2) << " deg\n"
      << "K point/surface: " << Fixed(p.point_gaussian_curvature, 5) << " / "
      << Fixed(p.surface_gaussian_curvature, 5) << " 1/mm^2\n"
      << "H point/surface: " << Fixed(p.point_mean_curvature, 4) << " / " << Fixed(p.surface_mean_curvature, 4)
      << " 1/mm\n";
  return out.str();
}

}  // namespace cadinspect
