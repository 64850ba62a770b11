#include "segmentation/face_coverage.h"

#include "cad/analytic_faces.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// Feet on a regular grid of `step` over x in [x0, x1] on the +z face of a 20 x 10 x 4 box.
void TopGrid(double x0, double x1, double step, std::vector<Eigen::Vector3d>* feet,
             std::vector<int>* ids) {
  for (double x = x0; x <= x1 + 1e-9; x += step) {
    for (double y = -5.0; y <= 5.0 + 1e-9; y += step) {
      feet->emplace_back(x, y, 2.0);
      ids->push_back(5);  // MakeBoxModel: +z is face 5
    }
  }
}

TEST(FaceCoverage, AreasAreTheFaceAreas) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(20, 10, 4), 4);
  const FaceCoverage c = ComputeFaceCoverage(box.mesh, 6, {}, {}, 1.0);
  ASSERT_EQ(c.area_mm2.size(), 6u);
  EXPECT_NEAR(c.area_mm2[4], 200.0, 1e-9);  // planar faces: the tessellation is exact
  EXPECT_NEAR(c.area_mm2[0], 40.0, 1e-9);
  for (double v : c.coverage) EXPECT_EQ(v, 0.0);
}

TEST(FaceCoverage, HalfCoveredFace) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(20, 10, 4), 4);
  std::vector<Eigen::Vector3d> feet;
  std::vector<int> ids;
  TopGrid(-10.0, 0.0, 0.25, &feet, &ids);  // left half, dense
  const double cell = 1.0;
  const FaceCoverage c = ComputeFaceCoverage(box.mesh, 6, feet, ids, cell);
  // Covered: x <= 0 + cell (within a cell of the last column), i.e. 11 of 20 mm; sampling at
  // sub-triangles of <= 1 mm blurs the limit by one cell: 0.5 .. 0.6.
  EXPECT_GT(c.coverage[4], 0.5);
  EXPECT_LT(c.coverage[4], 0.6);
  // Other faces have no labelled points (the same points with another id do not count).
  EXPECT_EQ(c.coverage[0], 0.0);
}

TEST(FaceCoverage, SparsePointsCoverOnlyTheirCells) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(20, 10, 4), 4);
  std::vector<Eigen::Vector3d> feet;
  std::vector<int> ids;
  TopGrid(-10.0, 10.0, 0.5, &feet, &ids);
  const FaceCoverage full = ComputeFaceCoverage(box.mesh, 6, feet, ids, 1.0);
  EXPECT_NEAR(full.coverage[4], 1.0, 1e-12);
  // Points 5 mm apart with a 0.5 mm cell: each covers a disc of pi 0.25 mm^2 of 25 mm^2 (3 %).
  feet.clear();
  ids.clear();
  TopGrid(-10.0, 10.0, 5.0, &feet, &ids);
  const FaceCoverage sparse = ComputeFaceCoverage(box.mesh, 6, feet, ids, 0.5);
  EXPECT_LT(sparse.coverage[4], 0.15);
  EXPECT_GT(sparse.coverage[4], 0.0);
}

}  // namespace
}  // namespace cadinspect
