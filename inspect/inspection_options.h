#pragma once
// The options of the whole inspection: each stage's own Options struct, and the inspect
// stage's rules (outliers of a face, form fits).

#include <string>

#include "inspect/form_fit.h"
#include "registration/registration.h"
#include "segmentation/labelling.h"

namespace cadinspect {

struct InspectionOptions {
  RegistrationOptions registration;
  SegmentationOptions segmentation;
  FormFitOptions form;
  // true: trust initial_cad_from_scan and skip registration (the scan is already aligned,
  // e.g. measured on a fixture); the registration summary then says so and is not reliable
  // unless trust_initial_pose_as_reliable.
  bool skip_registration = false;
  bool trust_initial_pose_as_reliable = false;
  // Fit forms on plane / cylinder / sphere / cone faces.
  bool fit_forms = true;
  // Fewest non-outlier points for a form fit.
  int min_form_fit_points = 20;
  // A labelled point whose offset from its foot point has a tangential component (across the
  // surface normal) above this lies beyond the face's trimmed edge: its foot is clamped to the
  // boundary and its signed distance is not a deviation of that face, so it is counted as an
  // outlier of the face, mm. Interior feet are orthogonal projections (tangential part ~1e-9
  // mm); 0.01 mm is 40 % of the sensor sigma: a point that far past the edge is not the face.
  double max_edge_offset_mm = 0.01;
  // Isolated out-of-band points are outliers: a point beyond its face's band counts only when
  // at least defect_min_support other points of the face within defect_support_radius_mm are
  // beyond the band on the same side. A defect the scan resolves at all covers many samples
  // (the demo sensor samples every 0.5 mm along a profile, profiles up to 1.5 mm apart: a
  // 0.3 mm bump of radius 2 mm holds > 10 points), while speckle, multipath and clutter points
  // that survive labelling stand alone or in twos and threes along one profile (multipath near
  // a concave edge). With sigma = 0.025 mm a +-0.1 mm band is 4 sigma: four noise points out of
  // band on one side within 2 mm are negligible. 0: every out-of-band point counts.
  double defect_support_radius_mm = 2.0;
  int defect_min_support = 3;
  // At most this many points per face go into a form fit (deterministic stride subsample);
  // 0: all. 20 000 points pin the fitted parameters to sigma / 140 (0.2 um at the 0.025 mm
  // sensor), while the form error (peak-to-valley) of a subsample can only be smaller than the
  // full set's by the few most extreme inliers.
  int max_form_fit_points = 20000;
  bool Check(std::string* error) const;
};

}  // namespace cadinspect
