#pragma once
// The accuracy figures of a segmentation against the simulator's truth, and the diagnostics that
// say where a labelling goes wrong.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "acquisition/truth_io.h"
#include "cad/cad_model.h"
#include "segmentation/labelling.h"

namespace cadinspect::testing {

struct LabellingFigures {
  double interior_correct = 0.0;   // of interior surface points, share with the true label
  double all_correct = 0.0;        // of all surface points, share with the true label
  double mislabelled = 0.0;        // of all surface points, share with a wrong face label
  double outliers_rejected = 0.0;  // of simulated outliers, share left unlabelled
  int surface = 0, interior = 0, outliers = 0;
};

// For every point with face_ids[i] > 0: the distance of feet[i] (on that face) to the face's
// boundary, mm: to the nearest edge of the face's tessellation that only one of its triangles
// uses (vertices welded by position first, so periodic seams and poles are not boundaries).
// The edges are sampled every 0.1 mm and the result lowered by half of that, so it never
// exceeds the distance to the tessellated boundary (which lies within the chord tolerance of
// the exact one). Points with face id 0 get +inf.
std::vector<double> FaceBoundaryDistances(const Mesh& mesh, const std::vector<int>& face_ids,
                                          const std::vector<Eigen::Vector3d>& feet);

// Figures of labelling (parallel to truth.points). "Interior": the true foot lies farther
// than interior_mm from its face's boundary (FaceBoundaryDistances). boundary_distance_mm
// (optional) receives that distance per point.
LabellingFigures MeasureLabelling(const CadModel& model, const ScanTruth& truth,
                                  const Labelling& labelling, double interior_mm,
                                  std::vector<double>* boundary_distance_mm = nullptr);

// One line of figures on stdout (tests only).
void ReportLabelling(const std::string& name, const LabellingFigures& f);

// Where the labelling goes wrong, on stdout: the largest groups of surface points not
// carrying their true face (true face, its type and point count -> outcome: a wrong face or
// the reason; how many of the group are interior, the group's median distance to the face
// boundary and median fit neighbours), at most max_rows groups.
void ReportLabellingErrors(const CadModel& model, const ScanTruth& truth, const Labelling& labelling,
                           const std::vector<double>& boundary_distance_mm, double interior_mm,
                           int max_rows);

// Median over the surface points of truth of the distance to their k-th nearest neighbour
// in points (outliers included, the point itself counted as the first): the radius of the
// k-nearest neighbourhood the labelling fits at the scan's actual sampling, mm. At most
// `sample` points (strided) are queried.
double MedianNeighbourhoodRadiusMm(const std::vector<Eigen::Vector3d>& points, const ScanTruth& truth,
                                   int k, size_t sample = 20000);

}  // namespace cadinspect::testing
