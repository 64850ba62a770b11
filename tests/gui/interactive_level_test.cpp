#include "gui/interactive_level.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "common/rng.h"
#include "tests/gui/synthetic_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(size_t n) {
  Rng rng(7);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& x : p) x = Eigen::Vector3d(rng.Uniform(-50, 50), rng.Uniform(0, 20), rng.Uniform(-5, 5));
  return p;
}

Eigen::AlignedBox3d Box(const std::vector<Eigen::Vector3d>& p, const std::vector<size_t>& ids) {
  Eigen::AlignedBox3d box;
  for (size_t i : ids) box.extend(p[i]);
  return box;
}

TEST(InteractiveSubset, SmallSetsAreKeptWhole) {
  const auto p = RandomPoints(1000);
  const std::vector<size_t> ids = InteractiveSubset(p, 1000);
  ASSERT_EQ(ids.size(), 1000u);
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], i);
}

TEST(InteractiveSubset, SampleIsDistinctSortedDeterministicAndKeepsTheBounds) {
  const auto p = RandomPoints(200000);
  const std::vector<size_t> ids = InteractiveSubset(p, 50000);
  // 50 000 sampled plus at most the 6 extreme points.
  EXPECT_GE(ids.size(), 50000u);
  EXPECT_LE(ids.size(), 50006u);
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  EXPECT_TRUE(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
  EXPECT_LT(ids.back(), p.size());
  EXPECT_EQ(ids, InteractiveSubset(p, 50000));
  std::vector<size_t> all(p.size());
  std::iota(all.begin(), all.end(), size_t{0});
  // The extremes are in, so the boxes are equal exactly (same coordinates, no arithmetic).
  EXPECT_TRUE(Box(p, ids).min() == Box(p, all).min());
  EXPECT_TRUE(Box(p, ids).max() == Box(p, all).max());
  // Uniform sample: a quarter of the points, so about a quarter of those with x < 0 (half of
  // all). Binomial sd of the count is sqrt(n p (1-p)) ~ 97 for n = 50 000, p = 1/2: 5 sd.
  const auto left = std::count_if(ids.begin(), ids.end(), [&](size_t i) { return p[i].x() < 0; });
  EXPECT_NEAR(static_cast<double>(left), 25000.0, 500.0);
}

vtkNew<vtkPolyData> ToPolyData(const Mesh& mesh) {
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPoints> points;
  for (const auto& v : mesh.vertices) points->InsertNextPoint(v.data());
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIntArray> ids;
  ids->SetName("face_id");
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const vtkIdType tri[3] = {mesh.triangles[t][0], mesh.triangles[t][1], mesh.triangles[t][2]};
    polys->InsertNextCell(3, tri);
    ids->InsertNextValue(mesh.triangle_face_id[t]);
  }
  data->SetPoints(points);
  data->SetPolys(polys);
  data->GetCellData()->AddArray(ids);
  return data;
}

std::map<int, vtkIdType> CellsPerFace(vtkPolyData* data) {
  std::map<int, vtkIdType> n;
  auto* ids = vtkIntArray::SafeDownCast(data->GetCellData()->GetArray("face_id"));
  if (!ids) return n;
  for (vtkIdType c = 0; c < ids->GetNumberOfValues(); ++c) ++n[ids->GetValue(c)];
  return n;
}

TEST(DecimateForInteraction, SmallMeshesAreNotDecimated) {
  // 2 faces x 100 x 100 x 2 = 40 000 triangles would be; 2 x 50 x 50 x 2 = 10 000 stay.
  const vtkNew<vtkPolyData> cad = ToPolyData(testing::MakeSyntheticCad(100.0, 50));
  ASSERT_LE(static_cast<size_t>(cad->GetNumberOfPolys()), kInteractiveCadMinTriangles);
  vtkNew<vtkPolyData> out;
  DecimateForInteraction(cad, out);
  EXPECT_EQ(out->GetNumberOfPolys(), 0);
}

TEST(DecimateForInteraction, LargeMeshKeepsItsFacesWithFewerTriangles) {
  // 2 x 150 x 150 x 2 = 90 000 triangles over a 100 mm square: 0.67 mm cells.
  const vtkNew<vtkPolyData> cad = ToPolyData(testing::MakeSyntheticCad(100.0, 150));
  vtkNew<vtkPolyData> out;
  DecimateForInteraction(cad, out);
  // Bins of 100 / kInteractiveCadDivisions = 1.25 mm: a plane square gets at most about 2 x 80
  // x 80 triangles, far fewer than its 45 000.
  const auto n = CellsPerFace(out);
  ASSERT_EQ(n.size(), 2u);
  for (const auto& [face, count] : n) {
    EXPECT_TRUE(face == 1 || face == 2);
    EXPECT_GT(count, 1000);
    EXPECT_LE(count, 2 * (kInteractiveCadDivisions + 1) * (kInteractiveCadDivisions + 1));
  }
  // Clustering moves vertices within their bin (the quadric optimum of planar triangles lies
  // on the plane): the bounds stay within one bin of the input's.
  double a[6], b[6];
  cad->GetBounds(a);
  out->GetBounds(b);
  const double bin = 100.0 / kInteractiveCadDivisions;
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[k], b[k], bin);
}

TEST(WithFullResolutionFace, SelectedFaceComesFromTheFullMesh) {
  const vtkNew<vtkPolyData> cad = ToPolyData(testing::MakeSyntheticCad(100.0, 150));
  vtkNew<vtkPolyData> decimated;
  DecimateForInteraction(cad, decimated);
  const auto full = CellsPerFace(cad);
  const auto coarse = CellsPerFace(decimated);
  vtkNew<vtkPolyData> none;
  WithFullResolutionFace(decimated, cad, 0, none);
  EXPECT_EQ(CellsPerFace(none), coarse);
  vtkNew<vtkPolyData> with2;
  WithFullResolutionFace(decimated, cad, 2, with2);
  const auto n = CellsPerFace(with2);
  EXPECT_EQ(n.at(1), coarse.at(1));
  EXPECT_EQ(n.at(2), full.at(2));
  // Face 2's full-resolution vertices are appended once each: (150 + 1)^2 of them.
  EXPECT_EQ(with2->GetNumberOfPoints(), decimated->GetNumberOfPoints() + 151 * 151);
}

}  // namespace
}  // namespace cadinspect
