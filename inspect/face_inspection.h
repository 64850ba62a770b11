#pragma once
// One face's inspection once the points are labelled: the outlier rules
// (inspect/outlier_rules.h), the deviation statistics, each point's status and the robust
// form fit. Faces are independent: InspectLabelledPoints runs them in parallel.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "cad/cad_model.h"
#include "inspect/inspection_options.h"
#include "inspect/inspection_result.h"
#include "inspect/outlier_rules.h"

namespace cadinspect {

// What one face's inspection counted besides its FaceResult (for the log and StageTimes).
struct FaceInspectionFigures {
  size_t isolated_points = 0;     // excluded by the isolated-point rule
  double form_fit_seconds = 0.0;  // wall time of the form fit
};

// Inspects one face: result receives id, name, type, the tolerance, whether it is inspected,
// the statistics of its points (index: scan indices labelled with the face, ascending) and
// the form fit; the records at index get their status. coverage: the face's segmentation
// figures (area, coverage), or nullptr (the CAD area, no coverage). mislabelled: #P flags from
// FindMislabelledPoints, or empty. No verdict yet (DecideFaceVerdict).
FaceInspectionFigures InspectFace(const InspectionOptions& options, double outlier_distance_mm, const Face& face,
                                  const FaceTolerance& tolerance, const FaceSegmentationStats* coverage,
                                  const std::vector<size_t>& index, const Labelling& labelling,
                                  const std::vector<uint8_t>& mislabelled, std::vector<PointRecord>* records,
                                  FaceResult* result);

// Per-face statistics of the points not excluded (each status written to records): kept
// points count against the band, excluded ones are outliers; not inspected: every point
// kNotInspected. area_mm2, coverage: copied into the statistics.
DeviationStatistics FaceStatistics(const FacePoints& points, const FaceTolerance& tolerance, bool inspected,
                                   double outlier_distance_mm, double area_mm2, double coverage,
                                   std::vector<PointRecord>* records);

// The robust form fit of an inspected plane / cylinder / sphere / cone face (nullopt for other
// types or with options.fit_forms off): its points not excluded and within
// outlier_distance_mm, at most options.max_form_fit_points of them (a deterministic stride
// subsample), against the CAD's nominal primitive or one fitted to the foot points. Fewer than
// options.min_form_fit_points: a result that says so, not fitted. Residuals and inlier flags
// are dropped (a subsample's are not per scan point).
std::optional<FormFitResult> FitFaceForm(const InspectionOptions& options, double outlier_distance_mm,
                                         const Face& face, const DeviationStatistics& stats,
                                         const FacePoints& points, const Labelling& labelling);

}  // namespace cadinspect
