#include "gui/scene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkCommand.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointPicker.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <numeric>

#include "common/logging.h"
#include "gui/interactive_level.h"

namespace cadinspect {
namespace {

// The render window's desired update rate above which the scene draws its interactive level
// (VTK's interactor asks for 15 frames/s while the mouse drags and 0.0001 at rest; MainWindow
// does the same).
constexpr double kMovingUpdateRate = 1.0;  // frames per second

vtkSmartPointer<vtkCellArray> VertexCells(size_t n) {
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(n + 1));
  conn->SetNumberOfValues(static_cast<vtkIdType>(n));
  for (size_t k = 0; k <= n; ++k) offsets->SetValue(static_cast<vtkIdType>(k), static_cast<vtkIdType>(k));
  for (size_t k = 0; k < n; ++k) conn->SetValue(static_cast<vtkIdType>(k), static_cast<vtkIdType>(k));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, conn);
  return cells;
}

vtkSmartPointer<vtkUnsignedCharArray> RgbArray(const char* name) {
  auto a = vtkSmartPointer<vtkUnsignedCharArray>::New();
  a->SetNumberOfComponents(3);
  a->SetName(name);
  return a;
}

}  // namespace

struct Scene::Impl {
  vtkRenderer* renderer = nullptr;
  const Mesh* mesh = nullptr;
  vtkRenderWindow* window = nullptr;  // the renderer's; observed before each of its renders
  unsigned long observer = 0;
  int still_samples = 0;  // the window's multisampling, used at rest
  // CAD at full tessellation (at rest) and decimated (moving, empty for small meshes:
  // then the full one moves); cells carry "face_id". cad_lod_data is cad_decimated with the
  // highlighted face at full resolution.
  vtkNew<vtkPolyData> cad_data;
  vtkNew<vtkActor> cad_actor;
  vtkNew<vtkPolyData> cad_decimated;
  vtkNew<vtkPolyData> cad_lod_data;
  vtkNew<vtkActor> cad_lod_actor;
  // Points: all shown points (at rest) and the interactive subset (moving).
  vtkNew<vtkPolyData> point_data;
  vtkNew<vtkActor> point_actor;
  vtkSmartPointer<vtkUnsignedCharArray> point_colours = RgbArray("deviation_colour");
  vtkNew<vtkPolyData> point_lod_data;
  vtkNew<vtkActor> point_lod_actor;
  vtkSmartPointer<vtkUnsignedCharArray> point_lod_colours = RgbArray("deviation_colour");
  std::vector<size_t> lod;  // interactive point k -> position in shown
  vtkNew<vtkPolyData> segment_data;
  vtkNew<vtkActor> segment_actor;
  std::vector<size_t> shown;  // vtk point id -> record index
  int shown_face = -1;        // selection the point set was built for
  bool shown_hide = false;
  size_t shown_count = static_cast<size_t>(-1);
  int cad_highlight = -1;
  bool show_cad = false;
  bool moving = false;

  void Init() {
    for (vtkActor* a : {cad_actor.Get(), cad_lod_actor.Get(), point_actor.Get(), point_lod_actor.Get(),
                        segment_actor.Get()}) {
      vtkNew<vtkPolyDataMapper> mapper;
      a->SetMapper(mapper);
      renderer->AddActor(a);
    }
    cad_actor->GetMapper()->SetInputDataObject(cad_data);
    cad_lod_actor->GetMapper()->SetInputDataObject(cad_lod_data);
    point_actor->GetMapper()->SetInputDataObject(point_data);
    point_lod_actor->GetMapper()->SetInputDataObject(point_lod_data);
    segment_actor->GetMapper()->SetInputDataObject(segment_data);
    // Points and segments show the scale's colours exactly: no lighting on them.
    for (vtkActor* a : {point_actor.Get(), point_lod_actor.Get(), segment_actor.Get()}) {
      a->GetProperty()->LightingOff();
      a->GetMapper()->SetColorModeToDirectScalars();
      a->GetMapper()->SetScalarModeToUsePointData();
    }
    point_actor->GetProperty()->SetPointSize(3.0);
    point_lod_actor->GetProperty()->SetPointSize(3.0);
    point_lod_actor->PickableOff();
    segment_actor->GetProperty()->SetLineWidth(1.5);
    for (vtkActor* a : {cad_actor.Get(), cad_lod_actor.Get()}) {
      a->GetMapper()->SetColorModeToDirectScalars();
      a->GetMapper()->SetScalarModeToUseCellData();
      a->GetProperty()->SetAmbient(0.25);
      a->GetProperty()->SetDiffuse(0.75);
    }
    cad_lod_actor->PickableOff();
    renderer->SetBackground(1.0, 1.0, 1.0);
    window = renderer->GetRenderWindow();
    if (window) {
      still_samples = window->GetMultiSamples();
      observer = window->AddObserver(vtkCommand::StartEvent, this, &Impl::OnWindowStart);
    }
    ShowLevel(false);
  }

  // Before the window sets up its framebuffers and renders: the level its update rate asks
  // for, and no multisampling while moving (on a software renderer 4x multisampling doubles
  // the cost of a frame); the window's own multisampling at rest.
  void OnWindowStart(vtkObject*, unsigned long, void*) {
    const bool now_moving = window->GetDesiredUpdateRate() > kMovingUpdateRate;
    window->SetMultiSamples(now_moving ? 0 : still_samples);
    ShowLevel(now_moving);
  }

  void ShowLevel(bool now_moving) {
    moving = now_moving;
    const bool cad = show_cad && mesh != nullptr;
    const bool cad_lod = moving && cad_lod_data->GetNumberOfCells() > 0;
    cad_actor->SetVisibility(cad && !cad_lod);
    cad_lod_actor->SetVisibility(cad && cad_lod);
    const bool point_lod = moving && lod.size() < shown.size();
    point_actor->SetVisibility(!point_lod);
    point_lod_actor->SetVisibility(point_lod);
  }

  void BuildCad() {
    cad_data->Initialize();
    cad_decimated->Initialize();
    cad_lod_data->Initialize();
    cad_highlight = -1;
    if (!mesh) return;
    vtkNew<vtkPoints> pts;
    pts->SetNumberOfPoints(static_cast<vtkIdType>(mesh->vertices.size()));
    for (size_t i = 0; i < mesh->vertices.size(); ++i) pts->SetPoint(i, mesh->vertices[i].data());
    vtkNew<vtkCellArray> tris;
    vtkNew<vtkIntArray> face_ids;
    face_ids->SetName("face_id");
    face_ids->SetNumberOfValues(static_cast<vtkIdType>(mesh->triangles.size()));
    for (size_t t = 0; t < mesh->triangles.size(); ++t) {
      const vtkIdType ids[3] = {mesh->triangles[t][0], mesh->triangles[t][1], mesh->triangles[t][2]};
      tris->InsertNextCell(3, ids);
      face_ids->SetValue(static_cast<vtkIdType>(t), t < mesh->triangle_face_id.size() ? mesh->triangle_face_id[t] : 0);
    }
    cad_data->SetPoints(pts);
    cad_data->SetPolys(tris);
    cad_data->GetCellData()->AddArray(face_ids);
    cad_data->GetCellData()->SetScalars(RgbArray("face_colour"));
    const auto t0 = std::chrono::steady_clock::now();
    DecimateForInteraction(cad_data, cad_decimated);
    CI_LOG(kInfo) << "viewer: CAD " << cad_data->GetNumberOfPolys() << " triangles, drawn with "
                  << (cad_decimated->GetNumberOfPolys() > 0 ? cad_decimated->GetNumberOfPolys() : cad_data->GetNumberOfPolys())
                  << " while the view moves ("
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s)";
  }

  static void ColourCells(vtkPolyData* data, int selected_face) {
    auto* ids = vtkIntArray::SafeDownCast(data->GetCellData()->GetArray("face_id"));
    auto* colours = vtkUnsignedCharArray::SafeDownCast(data->GetCellData()->GetScalars());
    if (!ids || !colours) return;
    colours->SetNumberOfTuples(ids->GetNumberOfValues());
    unsigned char* out = colours->GetPointer(0);
    for (vtkIdType t = 0; t < ids->GetNumberOfValues(); ++t) {
      const bool hit = selected_face > 0 && ids->GetValue(t) == selected_face;
      out[3 * t] = hit ? 120 : 200;
      out[3 * t + 1] = hit ? 150 : 200;
      out[3 * t + 2] = hit ? 210 : 205;
    }
    colours->Modified();
  }

  void ColourCad(int selected_face) {
    if (!mesh || selected_face == cad_highlight) return;
    ColourCells(cad_data, selected_face);
    WithFullResolutionFace(cad_decimated, cad_data, selected_face, cad_lod_data);
    if (cad_lod_data->GetNumberOfPolys() > 0) {
      cad_lod_data->GetCellData()->SetScalars(RgbArray("face_colour"));
      ColourCells(cad_lod_data, selected_face);
    }
    cad_highlight = selected_face;
  }

  static void SetPoints(vtkPolyData* data, vtkUnsignedCharArray* colours, const std::vector<Eigen::Vector3d>& p,
                        const std::vector<size_t>& which) {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToFloat();
    pts->SetNumberOfPoints(static_cast<vtkIdType>(which.size()));
    for (size_t k = 0; k < which.size(); ++k) pts->SetPoint(static_cast<vtkIdType>(k), p[which[k]].data());
    data->Initialize();
    data->SetPoints(pts);
    data->SetVerts(VertexCells(which.size()));
    colours->SetNumberOfTuples(static_cast<vtkIdType>(which.size()));
    data->GetPointData()->SetScalars(colours);
  }

  void BuildPoints(const ViewState& state) {
    const auto& records = state.result().points;
    shown = state.shown();
    std::vector<Eigen::Vector3d> p(shown.size());
    for (size_t k = 0; k < shown.size(); ++k) p[k] = records[shown[k]].p_in_cad;
    std::vector<size_t> all(shown.size());
    std::iota(all.begin(), all.end(), size_t{0});
    SetPoints(point_data, point_colours, p, all);
    lod = InteractiveSubset(p, kInteractivePoints);
    SetPoints(point_lod_data, point_lod_colours, p, lod);
  }

  // Only the colour arrays change: VTK re-uploads them and keeps the positions and cells.
  void ColourPoints(const ViewState& state) {
    const auto& colours = state.colours();
    unsigned char* out = point_colours->GetPointer(0);
    for (size_t k = 0; k < colours.size(); ++k) {
      out[3 * k] = colours[k].r;
      out[3 * k + 1] = colours[k].g;
      out[3 * k + 2] = colours[k].b;
    }
    point_colours->Modified();
    unsigned char* lod_out = point_lod_colours->GetPointer(0);
    for (size_t k = 0; k < lod.size(); ++k) {
      const Rgb& c = colours[lod[k]];
      lod_out[3 * k] = c.r;
      lod_out[3 * k + 1] = c.g;
      lod_out[3 * k + 2] = c.b;
    }
    point_lod_colours->Modified();
  }

  void BuildSegments(const ViewState& state) {
    segment_data->Initialize();
    const auto& idx = state.segment_points();
    if (idx.empty()) return;
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> lines;
    auto colours = RgbArray("deviation_colour");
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

Scene::~Scene() {
  if (impl_->window) impl_->window->RemoveObserver(impl_->observer);
}

void Scene::SetCad(const Mesh* mesh) {
  impl_->mesh = mesh;
  impl_->BuildCad();
  impl_->ShowLevel(impl_->moving);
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
  s.show_cad = v.show_cad;
  for (vtkActor* a : {s.cad_actor.Get(), s.cad_lod_actor.Get()}) a->GetProperty()->SetOpacity(v.cad_opacity);
  s.ColourCad(v.selected_face);
  s.ShowLevel(s.moving);
}

long Scene::PickPoint(int x, int y) const {
  impl_->ShowLevel(false);  // pick among all shown points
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
  impl_->ShowLevel(false);  // pick on the full tessellation, whose cells are mesh triangles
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
