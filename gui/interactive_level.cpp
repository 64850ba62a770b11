#include "gui/interactive_level.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/rng.h"

namespace cadinspect {
namespace {

vtkIntArray* FaceIds(vtkPolyData* data) {
  return vtkIntArray::SafeDownCast(data->GetCellData()->GetArray("face_id"));
}

}  // namespace

std::vector<size_t> InteractiveSubset(const std::vector<Eigen::Vector3d>& points, size_t count) {
  std::vector<size_t> ids(points.size());
  std::iota(ids.begin(), ids.end(), size_t{0});
  if (points.size() <= count) return ids;
  // Partial Fisher-Yates: the first `count` entries become a uniform random sample.
  Rng rng(kInteractiveSubsetSeed);
  for (size_t i = 0; i < count; ++i) std::swap(ids[i], ids[i + rng.UniformIndex(ids.size() - i)]);
  ids.resize(count);
  for (int axis = 0; axis < 3; ++axis) {
    size_t lo = 0, hi = 0;
    for (size_t i = 1; i < points.size(); ++i) {
      if (points[i][axis] < points[lo][axis]) lo = i;
      if (points[i][axis] > points[hi][axis]) hi = i;
    }
    ids.push_back(lo);
    ids.push_back(hi);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

void DecimateForInteraction(vtkPolyData* cad, vtkPolyData* out) {
  out->Initialize();
  if (static_cast<size_t>(cad->GetNumberOfPolys()) <= kInteractiveCadMinTriangles || !FaceIds(cad)) return;
  // Only the geometry and the face ids go in: the decimation copies every cell array.
  vtkNew<vtkPolyData> input;
  input->SetPoints(cad->GetPoints());
  input->SetPolys(cad->GetPolys());
  input->GetCellData()->AddArray(FaceIds(cad));
  double b[6];
  input->GetBounds(b);
  const double longest = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
  if (!(longest > 0)) return;
  int divisions[3];
  for (int axis = 0; axis < 3; ++axis) {
    const double extent = b[2 * axis + 1] - b[2 * axis];
    divisions[axis] = std::max(1, static_cast<int>(std::ceil(kInteractiveCadDivisions * extent / longest)));
  }
  vtkNew<vtkQuadricClustering> decimate;
  decimate->SetInputData(input);
  decimate->AutoAdjustNumberOfDivisionsOff();
  decimate->SetNumberOfDivisions(divisions);
  decimate->CopyCellDataOn();
  decimate->Update();
  vtkPolyData* result = decimate->GetOutput();
  // Keep the triangles only (cell data follows verts, lines, polys in that order).
  if (result->GetNumberOfVerts() + result->GetNumberOfLines() + result->GetNumberOfStrips() > 0 ||
      !FaceIds(result)) {
    return;
  }
  out->ShallowCopy(result);
}

void WithFullResolutionFace(vtkPolyData* decimated, vtkPolyData* cad, int selected_face, vtkPolyData* out) {
  out->Initialize();
  vtkIntArray* decimated_ids = FaceIds(decimated);
  vtkIntArray* cad_ids = FaceIds(cad);
  if (decimated->GetNumberOfPolys() == 0 || !decimated_ids || !cad_ids) return;
  vtkNew<vtkPoints> points;
  points->DeepCopy(decimated->GetPoints());
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIntArray> ids;
  ids->SetName("face_id");
  vtkNew<vtkIdList> cell;
  vtkCellArray* decimated_polys = decimated->GetPolys();
  for (vtkIdType c = 0; c < decimated_polys->GetNumberOfCells(); ++c) {
    const int face = decimated_ids->GetValue(c);
    if (selected_face > 0 && face == selected_face) continue;
    decimated_polys->GetCellAtId(c, cell);
    polys->InsertNextCell(cell);
    ids->InsertNextValue(face);
  }
  if (selected_face > 0) {
    std::vector<vtkIdType> remap(static_cast<size_t>(cad->GetNumberOfPoints()), -1);
    vtkCellArray* cad_polys = cad->GetPolys();
    for (vtkIdType c = 0; c < cad_polys->GetNumberOfCells(); ++c) {
      if (cad_ids->GetValue(c) != selected_face) continue;
      cad_polys->GetCellAtId(c, cell);
      for (vtkIdType k = 0; k < cell->GetNumberOfIds(); ++k) {
        vtkIdType& id = remap[static_cast<size_t>(cell->GetId(k))];
        if (id < 0) id = points->InsertNextPoint(cad->GetPoint(cell->GetId(k)));
        cell->SetId(k, id);
      }
      polys->InsertNextCell(cell);
      ids->InsertNextValue(selected_face);
    }
  }
  out->SetPoints(points);
  out->SetPolys(polys);
  out->GetCellData()->AddArray(ids);
}

}  // namespace cadinspect
