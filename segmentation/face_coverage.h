#pragma once
// Per-face coverage of a labelling: the fraction of each face's area that has a point
// labelled with that face within a cell size.

#include <Eigen/Core>
#include <vector>

#include "cad/mesh.h"

namespace cadinspect {

struct FaceCoverage {
  std::vector<double> area_mm2;  // per face (index face_id - 1): tessellation area
  std::vector<double> coverage;  // per face: covered area / area, in [0, 1] (0 for no area)
};

// Samples every face's tessellation triangles at spacing <= cell_mm (sub-triangle centroids,
// each weighted by its area) and counts a sample as covered when a foot point labelled with
// the same face lies within cell_mm of it. feet[i] and face_ids[i] describe labelled point i
// (face_ids 1-based; entries with face id 0 are ignored).
FaceCoverage ComputeFaceCoverage(const Mesh& mesh, int num_faces,
                                 const std::vector<Eigen::Vector3d>& feet,
                                 const std::vector<int>& face_ids, double cell_mm);

}  // namespace cadinspect
