#pragma once
// The VTK scene of the viewer: CAD faces shaded, scan points in their view-state colours,
// deviation segments. Rebuilt from a ViewState; VTK types stay in scene.cpp.

#include <memory>

#include "cad/mesh.h"
#include "gui/view_state.h"
#include "reports/render.h"

class vtkRenderer;

namespace cadinspect {

class Scene {
 public:
  explicit Scene(vtkRenderer* renderer);
  ~Scene();

  // The CAD tessellation in the CAD frame (may be null: points only). Must outlive the scene.
  void SetCad(const Mesh* mesh);
  // Brings points, colours, segments and the CAD actor up to date with state. Only the colour
  // array is rewritten when the set of shown points did not change (interval edits).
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
