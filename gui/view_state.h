#pragma once
// The viewer's state without a window ("Visual system for fast and automated inspection of 3D
// parts" §6, Fig. 5): which points are shown, in which colours, the tolerance interval / threshold
// being looked at, the selected face, and the counts and reports the panels display. Qt and VTK
// only render what this computes, so everything here is testable headless.

#include <Eigen/Core>
#include <string>
#include <tuple>
#include <vector>

#include "inspect/inspection_result.h"
#include "reports/colour_scale.h"

namespace cadinspect {

struct ViewSettings {
  // "Intervalle Tolérance" (band) or "Seuillage" (threshold).
  ColourScaleMode mode = ColourScaleMode::kToleranceBand;
  // Tolerance interval being displayed, mm (lower < upper). Starts at the selected face's band
  // (the spec's default band when no face is selected) and may be edited freely.
  double lower_mm = -0.1;
  double upper_mm = 0.1;
  // true: every point is coloured against its own face's band from the spec (what the verdict
  // used); false: against lower_mm/upper_mm above. Editing the interval turns it off.
  bool use_face_bands = true;
  // Threshold, mm: points at or above it get one colour, below another.
  double threshold_mm = 0.0;
  // 0: the whole part; otherwise only this face's points are shown.
  int selected_face = 0;
  // Hide points without a deviation to show (unlabelled, outliers, faces not inspected).
  bool hide_outliers = false;
  // Deviation segments ("Affic de Segments"): point -> foot point, magnified.
  bool show_segments = false;
  double segment_magnification = 20.0;  // the segment is drawn this many times its length
  int segment_worst_n = 200;            // on the whole part: only the N largest |deviation|
  // CAD faces shaded behind the points.
  bool show_cad = true;
  double cad_opacity = 0.35;  // [0, 1]
  bool Check(std::string* error) const;
};

// Counts over the points currently shown, against the displayed interval or threshold.
struct ViewCounts {
  size_t shown = 0;
  size_t in_band = 0;  // threshold mode: below the threshold
  size_t above = 0;    // > upper (threshold mode: >= threshold)
  size_t below = 0;    // < lower (threshold mode: unused, 0)
  size_t no_data = 0;  // shown without a deviation (grey)
};

class ViewState {
 public:
  // result must outlive the state.
  explicit ViewState(const InspectionResult& result);

  const ViewSettings& settings() const { return settings_; }
  // Applies new settings and recomputes visibility, colours, counts and segments.
  // Returns false (state unchanged) when settings fail Check.
  bool SetSettings(const ViewSettings& settings, std::string* error = nullptr);
  // Selects a face (0: whole part) and resets the interval to that face's band.
  void SelectFace(int face_id);

  const InspectionResult& result() const { return result_; }
  // Indices into result().points of the points shown, in scan order.
  const std::vector<size_t>& shown() const { return shown_; }
  // Signed deviations (mm) of the shown points that have one, in shown() order: what the
  // histogram counts. Depends only on the selection and hide_outliers, not on the interval.
  const std::vector<double>& shown_deviations() const { return shown_deviations_; }
  // Colour of each shown point (same order as shown()).
  const std::vector<Rgb>& colours() const { return colours_; }
  const ViewCounts& counts() const { return counts_; }
  // Indices of the points that get a deviation segment.
  const std::vector<size_t>& segment_points() const { return segment_points_; }
  // End of the magnified segment of point i: p + magnification * (foot - p)... drawn from the
  // foot point outward so the segment shows the deviation's sign: foot + m * (p - foot).
  Eigen::Vector3d SegmentEnd(size_t index) const;
  // The scale of the legend: the displayed interval (or the selected face's band).
  const ColourScale& scale() const { return scale_; }

  // The paper's "Rap Geom Globale" (Fig. 7) for a face (0: the part), with form and verdict.
  std::string FaceReport(int face_id) const;
  // The paper's "Rap Geom Locale" of one point: face, deviation, normal angle, K and H.
  std::string PointReport(size_t index) const;

 private:
  void Recompute();
  void SelectShown();
  void SelectSegments();
  ColourScale MakeScale(double lower_mm, double upper_mm) const;

  const InspectionResult& result_;
  // Per point, packed from result_.points once (a PointRecord is over a hundred bytes;
  // recolouring after an interval edit should not stream them all): the face label and the
  // deviation to colour, NaN for points without one (unlabelled, outliers, not inspected).
  std::vector<int> point_face_;
  std::vector<double> point_deviation_;
  // Selection shown_ was built for (face, hide_outliers); -1: not built.
  int shown_face_ = -1;
  bool shown_hide_ = false;
  std::vector<double> shown_deviations_;
  // What segment_points_ was chosen for: face, hide_outliers, show_segments, segment_worst_n.
  using SegmentKey = std::tuple<int, bool, bool, int>;
  SegmentKey segments_key_{-1, false, false, -1};
  ViewSettings settings_;
  ColourScale scale_;
  std::vector<ColourScale> face_scales_;  // [face_id], when use_face_bands
  std::vector<size_t> shown_;
  std::vector<Rgb> colours_;
  ViewCounts counts_;
  std::vector<size_t> segment_points_;
};

}  // namespace cadinspect
