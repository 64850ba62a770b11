// MainWindow::MeasureInteraction: the viewer's own frame timing (`cadinspect view
// --measure-frames N`), kept apart from the window's layout code.
#include <sys/resource.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

#include <QApplication>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <vector>

#include "gui/main_window.h"

namespace cadinspect {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// CPU time of the whole process, llvmpipe's threads included, ms: on a shared machine it
// moves less with the others' load than the wall time does.
double CpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1e3 * static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-3 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// A frame is what the user waits for: VTK's render and Qt's paint of it into the window,
// which the render only schedules (QVTKOpenGLNativeWidget blits in paintGL).
void Present() { QApplication::processEvents(); }

struct FrameTimes {
  std::vector<double> ms;
  double cpu_ms = 0.0;
  double Mean() const { return ms.empty() ? 0.0 : std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size(); }
  double Max() const { return ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()); }
  double CpuPerFrame() const { return ms.empty() ? 0.0 : cpu_ms / ms.size(); }
};

}  // namespace

std::string MainWindow::MeasureInteraction(int frames) {
  vtkCamera* camera = renderer_->GetActiveCamera();
  vtkNew<vtkCamera> saved_camera;
  saved_camera->DeepCopy(camera);
  const ViewSettings saved_settings = state_->settings();
  // Rotation as VTK's trackball interactor does it: turn, reset the clipping range, render.
  const auto turn = [&](double degrees) {
    camera->Azimuth(degrees);
    renderer_->ResetCameraClippingRange();
  };
  Render();
  Present();
  for (int i = 0; i < 3; ++i) {  // warm-up: shaders and buffers of the interactive level
    turn(1.0);
    RenderInteractive();
    Present();
  }
  FrameTimes rotate, edit;
  double cpu = CpuMs();
  for (int i = 0; i < frames; ++i) {
    const auto t = Clock::now();
    turn(360.0 / frames);
    RenderInteractive();
    Present();
    rotate.ms.push_back(Ms(Clock::now() - t));
  }
  rotate.cpu_ms = CpuMs() - cpu;
  // Interval edits, timed by phase: what Apply() does for one edit.
  ViewSettings s = saved_settings;
  s.use_face_bands = false;
  Clock::duration state_time{}, scene_time{}, panel_time{};
  cpu = CpuMs();
  for (int i = 0; i < frames; ++i) {
    s.lower_mm = saved_settings.lower_mm * (i % 2 ? 1.0 : 0.5);
    s.upper_mm = saved_settings.upper_mm * (i % 2 ? 1.0 : 0.5);
    const auto a = Clock::now();
    state_->SetSettings(s);
    const auto b = Clock::now();
    scene_->Update(*state_);
    const auto c = Clock::now();
    RefreshPanels();
    const auto d = Clock::now();
    RenderInteractive();
    Present();
    state_time += b - a;
    scene_time += c - b;
    panel_time += d - c;
    edit.ms.push_back(Ms(Clock::now() - a));
  }
  edit.cpu_ms = CpuMs() - cpu;
  // Back to where the measurement started, then the still frame the user sees at rest.
  still_render_->stop();
  camera->DeepCopy(saved_camera);
  state_->SetSettings(saved_settings);
  scene_->Update(*state_);
  RefreshPanels();
  const auto t = Clock::now();
  Render();
  Present();
  const double still_ms = Ms(Clock::now() - t);
  const double n = std::max(frames, 1);
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%zu points shown%s: rotate %.1f ms/frame (max %.1f, CPU %.1f), interval edit %.1f ms/frame "
                "(max %.1f, CPU %.1f; state %.1f, scene %.1f, panels %.1f), full-resolution still frame %.1f ms",
                state_->counts().shown, saved_settings.show_cad && model_ ? " + CAD" : "", rotate.Mean(), rotate.Max(),
                rotate.CpuPerFrame(), edit.Mean(), edit.Max(), edit.CpuPerFrame(), Ms(state_time) / n,
                Ms(scene_time) / n, Ms(panel_time) / n, still_ms);
  return buf;
}

}  // namespace cadinspect
