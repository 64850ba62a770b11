#pragma once
// The VTK scene of the viewer: CAD faces shaded, scan points in their view-state colours,
// deviation segments. Rebuilt from a ViewState; VTK types stay in scene.cpp.
// Two levels of detail (gui/interactive_level.h), chosen before every render from the render
// window's desired update rate: while the view moves (rate > 1 frame/s, as VTK's interactor
// and MainWindow::RenderInteractive ask for) a random subset of the points, a decimated CAD
// mesh and no multisampling; at rest (screenshots, picking) everything at full resolution.

#include <memory>

#include "cad/mesh.h"
#include "gui/view_state.h"
#include "reports/render.h"

class vtkRenderer;

namespace cadinspect {

class Scene {
 public:
  // renderer must already be in its render window (whose multisampling is the at-rest one).
  explicit Scene(vtkRenderer* renderer);
  ~Scene();

  // The CAD tessellation in the CAD frame (may be null: points only). Must outlive the scene.
  void SetCad(const Mesh* mesh);
  // Brings points, colours, segments and the CAD actor up to date with state. Only the colour
  // arrays are rewritten when the set of shown points did not change (interval edits): VTK
  // then uploads colours only, and the full-resolution ones only when it next draws them.
  void Update(const ViewState& state);
  // Point drawn at display pixel (x, y) (VTK display coordinates, origin bottom-left):
  // its index into result().points, or -1.
  long PickPoint(int x, int y) const;
  // CAD face under display pixel (x, y), or 0.
  int PickFace(int x, int y) const;
  // The report's standard views (reports/render.h), seen from the same directions; kCloseUp
  // frames the shown points from the iso direction.
  void SetView(StandardView view);
  // Frames the shown points (or the selected face's points).
  void FrameShown();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cadinspect
