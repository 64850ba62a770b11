#include "gui/scene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkIdTypeArray.h>
#include <vtkLODActor.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointPicker.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Geometry>

namespace cadinspect {

struct Scene::Impl {
  vtkRenderer* renderer = nullptr;
  const Mesh* mesh = nullptr;
  vtkNew<vtkPolyData> cad_data;
  vtkNew<vtkActor> cad_actor;
  vtkNew<vtkUnsignedCharArray> cad_colours;
  vtkNew<vtkPolyData> point_data;
  // While the view moves, a million points would take a software renderer most of a second:
  // the LOD actor then draws a random subset (kInteractivePoints) and the full cloud at rest.
  static constexpr int kInteractivePoints = 100000;
  vtkNew<vtkLODActor> point_actor;
  vtkNew<vtkUnsignedCharArray> point_colours;
  vtkNew<vtkPolyData> segment_data;
  vtkNew<vtkActor> segment_actor;
  std::vector<size_t> shown;  // vtk point id -> record index
  int shown_face = -1;        // selection the point set was built for
  bool shown_hide = false;
  size_t shown_count = static_cast<size_t>(-1);
  int cad_highlight = -1;

  void Init() {
    for (vtkActor* a : {cad_actor.Get(), static_cast<vtkActor*>(point_actor.Get()), segment_actor.Get()}) {
      vtkNew<vtkPolyDataMapper> mapper;
      a->SetMapper(mapper);
      renderer->AddActor(a);
    }
    cad_actor->GetMapper()->SetInputDataObject(cad_data);
    point_actor->GetMapper()->SetInputDataObject(point_data);
    segment_actor->GetMapper()->SetInputDataObject(segment_data);
    // Points and segments show the scale's colours exactly: no lighting on them.
    for (vtkActor* a : {static_cast<vtkActor*>(point_actor.Get()), segment_actor.Get()}) {
      a->GetProperty()->LightingOff();
      a->GetMapper()->SetColorModeToDirectScalars();
      a->GetMapper()->SetScalarModeToUsePointData();
    }
    point_actor->GetProperty()->SetPointSize(3.0);
    point_actor->SetNumberOfCloudPoints(kInteractivePoints);
    segment_actor->GetProperty()->SetLineWidth(1.5);
    cad_actor->GetMapper()->SetColorModeToDirectScalars();
    cad_actor->GetMapper()->SetScalarModeToUseCellData();
    cad_actor->PickableOn();
    cad_actor->GetProperty()->SetAmbient(0.25);
    cad_actor->GetProperty()->SetDiffuse(0.75);
    point_colours->SetNumberOfComponents(3);
    point_colours->SetName("deviation_colour");
    cad_colours->SetNumberOfComponents(3);
    renderer->SetBackground(1.0, 1.0, 1.0);
  }

  void BuildCad() {
    cad_data->Initialize();
    if (!mesh) return;
    vtkNew<vtkPoints> pts;
    pts->SetNumberOfPoints(static_cast<vtkIdType>(mesh->vertices.size()));
    for (size_t i = 0; i < mesh->vertices.size(); ++i) pts->SetPoint(i, mesh->vertices[i].data());
    vtkNew<vtkCellArray> tris;
    for (const auto& t : mesh->triangles) {
      const vtkIdType ids[3] = {t[0], t[1], t[2]};
      tris->InsertNextCell(3, ids);
    }
    cad_data->SetPoints(pts);
    cad_data->SetPolys(tris);
    cad_colours->SetNumberOfTuples(static_cast<vtkIdType>(mesh->triangles.size()));
    cad_data->GetCellData()->SetScalars(cad_colours);
    cad_highlight = -1;
  }

  void ColourCad(int selected_face) {
    if (!mesh || selected_face == cad_highlight) return;
    for (size_t t = 0; t < mesh->triangles.size(); ++t) {
      const int face = t < mesh->triangle_face_id.size() ? mesh->triangle_face_id[t] : 0;
      const bool hit = selected_face > 0 && face == selected_face;
      const unsigned char c[3] = {static_cast<unsigned char>(hit ? 120 : 200),
                                  static_cast<unsigned char>(hit ? 150 : 200),
                                  static_cast<unsigned char>(hit ? 210 : 205)};
      cad_colours->SetTypedTuple(static_cast<vtkIdType>(t), c);
    }
    cad_colours->Modified();
    cad_highlight = selected_face;
  }

  void BuildPoints(const ViewState& state) {
    const auto& records = state.result().points;
    shown = state.shown();
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToFloat();
    pts->SetNumberOfPoints(static_cast<vtkIdType>(shown.size()));
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkIdTypeArray> offsets, conn;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(shown.size() + 1));
    conn->SetNumberOfValues(static_cast<vtkIdType>(shown.size()));
    for (size_t k = 0; k < shown.size(); ++k) {
      const Eigen::Vector3d& p = records[shown[k]].p_in_cad;
      pts->SetPoint(static_cast<vtkIdType>(k), p.x(), p.y(), p.z());
      offsets->SetValue(static_cast<vtkIdType>(k), static_cast<vtkIdType>(k));
      conn->SetValue(static_cast<vtkIdType>(k), static_cast<vtkIdType>(k));
    }
    offsets->SetValue(static_cast<vtkIdType>(shown.size()), static_cast<vtkIdType>(shown.size()));
    verts->SetData(offsets, conn);
    point_data->Initialize();
    point_data->SetPoints(pts);
    point_data->SetVerts(verts);
    point_colours->SetNumberOfTuples(static_cast<vtkIdType>(shown.size()));
    point_data->GetPointData()->SetScalars(point_colours);
  }

  void ColourPoints(const ViewState& state) {
    const auto& colours = state.colours();
    unsigned char* out = point_colours->GetPointer(0);
    for (size_t k = 0; k < colours.size(); ++k) {
      out[3 * k] = colours[k].r;
      out[3 * k + 1] = colours[k].g;
      out[3 * k + 2] = colours[k].b;
    }
    point_colours->Modified();
    point_data->Modified();
  }

  void BuildSegments(const ViewState& state) {
    segment_data->Initialize();
    const auto& idx = state.segment_points();
    if (idx.empty()) return;
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    const auto& records = state.result().points;
    for (size_t i : idx) {
      const Eigen::Vector3d a = records[i].foot_in_cad;
      const Eigen::Vector3d b = state.SegmentEnd(i);
      const vtkIdType ids[2] = {pts->InsertNextPoint(a.data()), pts->InsertNextPoint(b.data())};
      lines->InsertNextCell(2, ids);
      // Segments carry the point's colour, looked up through its position in shown().
      const auto it = std::lower_bound(state.shown().begin(), state.shown().end(), i);
      const Rgb c = state.colours()[static_cast<size_t>(it - state.shown().begin())];
      const unsigned char rgb[3] = {c.r, c.g, c.b};
      colours->InsertNextTypedTuple(rgb);
      colours->InsertNextTypedTuple(rgb);
    }
    segment_data->SetPoints(pts);
    segment_data->SetLines(lines);
    segment_data->GetPointData()->SetScalars(colours);
  }
};

Scene::Scene(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  impl_->renderer = renderer;
  impl_->Init();
}

Scene::~Scene() = default;

void Scene::SetCad(const Mesh* mesh) {
  impl_->mesh = mesh;
  impl_->BuildCad();
}

void Scene::Update(const ViewState& state) {
  Impl& s = *impl_;
  const ViewSettings& v = state.settings();
  if (v.selected_face != s.shown_face || v.hide_outliers != s.shown_hide || state.shown().size() != s.shown_count) {
    s.BuildPoints(state);
    s.shown_face = v.selected_face;
    s.shown_hide = v.hide_outliers;
    s.shown_count = state.shown().size();
  }
  s.ColourPoints(state);
  s.BuildSegments(state);
  s.segment_actor->SetVisibility(v.show_segments);
  s.cad_actor->SetVisibility(v.show_cad && s.mesh != nullptr);
  s.cad_actor->GetProperty()->SetOpacity(v.cad_opacity);
  s.ColourCad(v.selected_face);
}

long Scene::PickPoint(int x, int y) const {
  vtkNew<vtkPointPicker> picker;
  picker->SetTolerance(0.005);
  picker->PickFromListOn();
  picker->AddPickList(impl_->point_actor);
  if (!picker->Pick(x, y, 0, impl_->renderer)) return -1;
  const vtkIdType id = picker->GetPointId();
  if (id < 0 || static_cast<size_t>(id) >= impl_->shown.size()) return -1;
  return static_cast<long>(impl_->shown[static_cast<size_t>(id)]);
}

int Scene::PickFace(int x, int y) const {
  if (!impl_->mesh) return 0;
  vtkNew<vtkCellPicker> picker;
  picker->SetTolerance(0.001);
  picker->PickFromListOn();
  picker->AddPickList(impl_->cad_actor);
  if (!picker->Pick(x, y, 0, impl_->renderer)) return 0;
  const vtkIdType cell = picker->GetCellId();
  const auto& ids = impl_->mesh->triangle_face_id;
  return cell >= 0 && static_cast<size_t>(cell) < ids.size() ? ids[static_cast<size_t>(cell)] : 0;
}

void Scene::SetView(StandardView view) {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  cam->SetFocalPoint(0, 0, 0);
  switch (view) {
    case StandardView::kIso:
    case StandardView::kCloseUp: cam->SetPosition(1, -1, 1); cam->SetViewUp(0, 0, 1); break;
    case StandardView::kTop: cam->SetPosition(0, 0, 1); cam->SetViewUp(0, 1, 0); break;
    case StandardView::kFront: cam->SetPosition(0, -1, 0); cam->SetViewUp(0, 0, 1); break;
  }
  FrameShown();
}

void Scene::FrameShown() {
  double bounds[6];
  if (impl_->point_data->GetNumberOfPoints() > 0) {
    impl_->point_data->GetBounds(bounds);
  } else if (impl_->mesh) {
    impl_->cad_data->GetBounds(bounds);
  } else {
    return;
  }
  impl_->renderer->ResetCamera(bounds);
}

}  // namespace cadinspect
