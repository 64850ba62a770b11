#pragma once
// The viewer's main window (the display of "Visual system for fast and automated inspection of 3D
// parts" Fig. 5, done better): 3D view, face list with verdict colours, tolerance interval /
// threshold / segments / outlier controls, legend, the global (Fig. 7) and local reports,
// histogram, exports.

#include <QMainWindow>
#include <memory>

#include "cad/cad_model.h"
#include "gui/scene.h"
#include "gui/view_state.h"
#include "inspect/inspection_result.h"

class QVTKOpenGLNativeWidget;
class QTreeWidget;
class QDoubleSpinBox;
class QSpinBox;
class QCheckBox;
class QRadioButton;
class QSlider;
class QLabel;
class QPlainTextEdit;
class vtkRenderer;
class vtkGenericOpenGLRenderWindow;

namespace cadinspect {

class LegendWidget;

class MainWindow : public QMainWindow {
 public:
  MainWindow();
  ~MainWindow() override;

  // Shows a result; model may be null (no CAD file readable: points only).
  void SetResult(InspectionResult result, std::unique_ptr<CadModel> model);
  // Applies initial settings (after SetResult).
  void ApplySettings(int face, const ViewSettings& settings, bool set_interval, StandardView view);
  // Renders now and saves the whole window (or only the 3D view) as PNG, atomically.
  bool SaveScreenshot(const QString& path, bool view_only = false);
  // Renders the 3D view now at full resolution.
  void Render();
  // Renders now at the interactive level (Scene: point subset, decimated CAD, no
  // multisampling) and at full resolution once the controls have been still for 300 ms.
  void RenderInteractive();
  // Times `frames` rotations of the camera (one render each) and `frames` edits of the
  // tolerance interval (recolour + panels + render), each frame until Qt has painted it, then
  // restores the camera and settings and times the full-resolution still frame: the
  // interaction figures of bench/README.md (gui/measure_interaction.cpp).
  std::string MeasureInteraction(int frames);
  ViewState* state() { return state_.get(); }
  // The history database of the shown part's inspections (History menu; "" none).
  void SetHistoryDatabase(const std::string& location);

 private:
  void BuildUi();
  void FillFaceList();
  void SyncControlsFromState();
  // Applies settings to the state, scene and panels; render: at the interactive level (an
  // edit), re-rendered at full resolution once the controls are still.
  void Apply(ViewSettings settings, bool render = true);
  void OnFaceSelected(int face_id);
  void OnClick(int x, int y, bool double_click);
  void RefreshPanels();
  void ExportPdf();
  void SaveSnapshot();

  InspectionResult result_;
  std::unique_ptr<CadModel> model_;
  std::unique_ptr<ViewState> state_;
  std::unique_ptr<Scene> scene_;
  bool syncing_ = false;
  std::string history_db_;
  class QAction* history_action_ = nullptr;
  class QTimer* still_render_ = nullptr;

  QVTKOpenGLNativeWidget* vtk_widget_ = nullptr;
  vtkGenericOpenGLRenderWindow* render_window_ = nullptr;
  vtkRenderer* renderer_ = nullptr;
  QTreeWidget* faces_ = nullptr;
  QRadioButton* band_mode_ = nullptr;
  QRadioButton* threshold_mode_ = nullptr;
  QDoubleSpinBox* lower_ = nullptr;
  QDoubleSpinBox* upper_ = nullptr;
  QDoubleSpinBox* threshold_ = nullptr;
  QCheckBox* hide_outliers_ = nullptr;
  QCheckBox* show_cad_ = nullptr;
  QSlider* cad_opacity_ = nullptr;
  QCheckBox* segments_ = nullptr;
  QDoubleSpinBox* magnification_ = nullptr;
  QSpinBox* worst_n_ = nullptr;
  LegendWidget* legend_ = nullptr;
  QLabel* counts_ = nullptr;
  QLabel* verdict_ = nullptr;
  QLabel* histogram_ = nullptr;
  QPlainTextEdit* face_report_ = nullptr;
  QPlainTextEdit* point_report_ = nullptr;
};

}  // namespace cadinspect
