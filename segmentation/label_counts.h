#pragma once
// The counts and per-face coverage of a finished labelling (segmentation internal).

#include <Eigen/Core>
#include <vector>

#include "cad/cad_model.h"
#include "segmentation/labelling.h"

namespace cadinspect {

// Fills summary's point counts (labelled, outliers, ambiguous, ...), and per face its points,
// unlabelled points it is nearest to, area and coverage (ComputeFaceCoverage at
// coverage_cell_mm); points and labels are #P each.
void CountLabels(const CadModel& model, const std::vector<Eigen::Vector3d>& points,
                 const std::vector<PointLabel>& labels, double coverage_cell_mm, SegmentationSummary* summary);

}  // namespace cadinspect
