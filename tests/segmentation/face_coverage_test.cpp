#include "segmentation/face_coverage.h"

#include "cad/analytic_faces.h"
#include "common/rng.h"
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

// Triangles far smaller than the cell are sampled at their centroid alone, so each counts as
// covered exactly when a foot of its face lies within the cell of that centroid: the voxel
// search (own column, the 8 others, the 3 cells of each) must agree with a brute-force scan
// of all feet, including feet across voxel edges and corners from the sample.
TEST(FaceCoverage, CentroidSamplesMatchABruteForceSearch) {
  Rng rng(11);
  const double cell = 1.0;
  Mesh mesh;
  for (int t = 0; t < 3000; ++t) {
    const Eigen::Vector3d c(rng.Uniform(0, 20), rng.Uniform(0, 20), rng.Uniform(0, 20));
    const int base = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(c + Eigen::Vector3d(0.05, 0.0, 0.0));
    mesh.vertices.push_back(c + Eigen::Vector3d(0.0, 0.05, 0.01));
    mesh.vertices.push_back(c + Eigen::Vector3d(-0.03, -0.04, 0.02));
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    mesh.triangle_face_id.push_back(1 + t % 2);
  }
  // ~1300 feet in 8000 mm^3: a ball of one cell holds one with probability ~1/2.
  std::vector<Eigen::Vector3d> feet;
  std::vector<int> ids;
  for (int i = 0; i < 2600; ++i) {
    feet.emplace_back(rng.Uniform(0, 20), rng.Uniform(0, 20), rng.Uniform(0, 20));
    ids.push_back(1 + static_cast<int>(rng.UniformIndex(2)));
  }
  const FaceCoverage c = ComputeFaceCoverage(mesh, 2, feet, ids, cell);
  double area[2] = {0, 0}, covered[2] = {0, 0};
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int f = mesh.triangle_face_id[t];
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d centroid =
        (mesh.vertices[tri(0)] + mesh.vertices[tri(1)] + mesh.vertices[tri(2)]) / 3.0;
    bool hit = false;
    for (size_t i = 0; i < feet.size() && !hit; ++i) {
      hit = ids[i] == f && (feet[i] - centroid).squaredNorm() <= cell * cell;
    }
    area[f - 1] += mesh.TriangleArea(t);
    covered[f - 1] += hit ? mesh.TriangleArea(t) : 0.0;
  }
  for (int f = 0; f < 2; ++f) {
    ASSERT_GT(covered[f], 0.2 * area[f]);  // the case is mixed, not all or nothing
    ASSERT_LT(covered[f], 0.8 * area[f]);
    // Same triangles counted: equal up to the rounding of the two area formulas (1e-16
    // relative per triangle).
    EXPECT_NEAR(c.coverage[f], covered[f] / area[f], 1e-12) << "face " << f + 1;
  }
}

}  // namespace
}  // namespace cadinspect
