#pragma once
// The images of a conformance report, derived from an InspectionResult: iso / top / front
// overviews of the whole part and one close-up per inspected face centred on its worst point
// with whiskers, plus the per-face histograms. Rendered in parallel (TBB), deterministically.

#include <string>
#include <vector>

#include "cad/mesh.h"
#include "common/status.h"
#include "inspect/inspection_result.h"
#include "reports/colour_scale.h"
#include "reports/histogram.h"
#include "reports/render.h"

namespace cadinspect {

struct ReportImageOptions {
  // Image sizes, px: about 130 dpi at their printed size (iso 515 pt wide, close-up 300 pt),
  // enough for 3 x 3 px points to read at print size; larger costs deflate time in the PDF.
  RenderOptions overview{960, 740, 150};  // iso view on page 1
  RenderOptions side{960, 560, 150};      // top and front views (height follows the part)
  RenderOptions closeup{580, 420, 125};   // per-face close-up
  // Points drawn per image at most (deterministic stride subsample beyond).
  size_t max_points = 300000;
  // Worst points of each face that get a whisker in its close-up.
  int whiskers_per_face = 12;
  // Whisker magnification; <= 0: chosen per face so the longest whisker spans about a tenth
  // of the close-up, rounded down to 1, 2 or 5 times a power of ten.
  double whisker_factor = 0.0;
  // Colour steps (ColourScaleOptions) of every scale.
  int steps_per_side = 3;
  int in_band_steps = 2;
  HistogramOptions histogram;
  bool render_overview = true;
  bool render_closeups = true;

  bool Check(std::string* error) const;
};

// One inspected face's pictures and the figures that annotate them.
struct FaceImages {
  int face_id = 0;
  ColourScale scale;            // the face's band, display range from its data
  Histogram histogram;          // non-outlier deviations
  bool has_closeup = false;
  RenderedView closeup;
  size_t worst_point = 0;       // index into result.points (valid when has_closeup)
  double worst_deviation_mm = 0.0;
  double whisker_factor = 0.0;  // stated on the image
  double half_width_mm = 0.0;   // close-up half-width
};

struct ReportImages {
  ColourScale overview_scale;   // reference band of the overview (the most common band)
  RenderedView iso, top, front;
  std::vector<FaceImages> faces;  // inspected faces, by id
};

// The face's colour scale: its band, display range covering p0.1..p99.9 of its deviations.
ColourScale FaceColourScale(const FaceResult& face, int steps_per_side, int in_band_steps);

// Maps a deviation from one scale to the value with the same step and relative position in
// another with the same number of steps: the overview colours every point against its own
// face's band while showing one legend.
double MapBetweenScales(double deviation_mm, const ColourScale& from, const ColourScale& to);

// Indices of result.points per face id (index 0: unlabelled), the non-outlier points only
// when non_outliers_only.
std::vector<std::vector<size_t>> PointsByFace(const InspectionResult& result, bool non_outliers_only);

// Renders everything; mesh (CAD frame, with face ids) may be null: points only.
Status RenderReportImages(const InspectionResult& result, const Mesh* mesh, const ReportImageOptions& options,
                          ReportImages* images);

// Writes iso.png, top.png, front.png and face_<id>.png / face_<id>_histogram.png into dir,
// and histograms.csv; returns the first error.
Status WriteReportImages(const ReportImages& images, const std::string& dir);

}  // namespace cadinspect
