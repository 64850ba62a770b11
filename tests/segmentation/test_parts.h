#pragma once
// Test parts built from exact analytic faces (cad/analytic_faces.h) and clouds sampled on them
// with known face ids: the segmentation tests' truth until (and besides) the simulator.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "cad/cad_model.h"
#include "cad/projection.h"
#include "common/rng.h"

namespace cadinspect::testing {

struct SampledCloud {
  std::vector<Eigen::Vector3d> points;     // #P, CAD frame, mm
  std::vector<int> true_face;              // #P, 0 = outlier
  std::vector<double> boundary_distance;   // #P, mm: distance of the true foot to the nearest
                                           // other face (inf for outliers)
};

// Displacement along the outward normal (mm) at a nominal point of a face: defects.
using Displacement = std::function<double(int face_id, const Eigen::Vector3d& p)>;

// Area-uniform random points on the faces (about one per spacing_mm^2), moved by the
// displacement and by Gaussian noise of sigma_mm along the outward normal.
void SampleFaces(const CadModel& model, const std::vector<int>& face_ids, double spacing_mm,
                 double sigma_mm, Rng& rng, SampledCloud* cloud,
                 const Displacement& displacement = nullptr);

// Appends outliers uniform in box until they are `fraction` of the whole cloud.
void AddUniformOutliers(const Eigen::AlignedBox3d& box, double fraction, Rng& rng,
                        SampledCloud* cloud);

// Fills cloud->boundary_distance: for every surface point, the exact distance of its nominal
// foot (the point without noise) to the nearest other face, capped at max_mm.
void ComputeBoundaryDistances(const CadProjector& projector, const std::vector<Eigen::Vector3d>& feet,
                              double max_mm, SampledCloud* cloud);

// A shaft: cylinder R = 8 mm, z in [0, 20] (face 1) under a tangent hemisphere cap (face 2).
CadModel MakeCappedShaft();
// A trough: concave half cylinder R = 10 mm along x (face 1, outward towards the axis, the
// bottom half) between two lands (faces 2, 3) at z = 0; x in [-20, 20].
CadModel MakeTrough();

}  // namespace cadinspect::testing
