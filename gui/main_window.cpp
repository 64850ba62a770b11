#include "gui/main_window.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

#include <QAction>
#include <QButtonGroup>
#include <QCheckBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSlider>
#include <QSpinBox>
#include <QTimer>
#include <QStatusBar>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>
#include <functional>

#include "common/atomic_file.h"
#include "common/number_format.h"
#include "gui/face_history.h"
#include "gui/legend_widget.h"
#include "reports/histogram.h"
#include "reports/pdf_report.h"

namespace cadinspect {
namespace {

QColor VerdictColour(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass: return {60, 170, 70};
    case Verdict::kRework: return {235, 150, 30};
    case Verdict::kFail: return {210, 40, 40};
    case Verdict::kInconclusive: return {120, 110, 170};
  }
  return {120, 110, 170};
}

QColor FaceVerdictColour(const FaceResult& face) {
  return face.inspected ? VerdictColour(face.verdict) : QColor(170, 170, 170);
}

QString Mm(double v, int decimals = 3) {
  return std::isfinite(v) ? QString::fromStdString(FormatSignedMm(v, decimals)) : QString("-");
}

// Forwards clicks on the 3D view (a click that did not drag) to a callback in VTK display
// coordinates; rotation and zoom stay with VTK's interactor.
class ClickFilter : public QObject {
 public:
  ClickFilter(QWidget* widget, std::function<void(int, int, bool)> on_click)
      : QObject(widget), widget_(widget), on_click_(std::move(on_click)) {}

 protected:
  bool eventFilter(QObject*, QEvent* event) override {
    if (event->type() == QEvent::MouseButtonPress) {
      press_ = static_cast<QMouseEvent*>(event)->pos();
    } else if (event->type() == QEvent::MouseButtonRelease || event->type() == QEvent::MouseButtonDblClick) {
      auto* m = static_cast<QMouseEvent*>(event);
      if (m->button() == Qt::LeftButton && (m->pos() - press_).manhattanLength() <= 3) {
        const double dpr = widget_->devicePixelRatioF();
        on_click_(static_cast<int>(m->pos().x() * dpr),
                  static_cast<int>((widget_->height() - m->pos().y() - 1) * dpr),
                  event->type() == QEvent::MouseButtonDblClick);
      }
    }
    return false;
  }

 private:
  QWidget* widget_;
  std::function<void(int, int, bool)> on_click_;
  QPoint press_;
};

QDoubleSpinBox* MmSpin(double lo, double hi, double step) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi);
  s->setDecimals(3);
  s->setSingleStep(step);
  s->setSuffix(" mm");
  s->setKeyboardTracking(false);
  return s;
}

}  // namespace

MainWindow::MainWindow() { BuildUi(); }
MainWindow::~MainWindow() = default;

void MainWindow::BuildUi() {
  setWindowTitle("CADInspect viewer");
  vtk_widget_ = new QVTKOpenGLNativeWidget(this);
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtk_widget_->setRenderWindow(window);
  render_window_ = window;
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  renderer_ = renderer;
  scene_ = std::make_unique<Scene>(renderer_);
  setCentralWidget(vtk_widget_);
  still_render_ = new QTimer(this);
  still_render_->setSingleShot(true);
  still_render_->setInterval(300);
  connect(still_render_, &QTimer::timeout, this, [this] { Render(); });
  vtk_widget_->installEventFilter(new ClickFilter(vtk_widget_, [this](int x, int y, bool dbl) { OnClick(x, y, dbl); }));

  // Left: faces.
  faces_ = new QTreeWidget;
  faces_->setColumnCount(6);
  faces_->setHeaderLabels({"Face", "Type", "Verdict", "Points", "Mean", "Min / Max"});
  faces_->setRootIsDecorated(false);
  faces_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  faces_->setMinimumWidth(430);
  connect(faces_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item, QTreeWidgetItem*) {
    if (item && !syncing_) OnFaceSelected(item->data(0, Qt::UserRole).toInt());
  });
  auto* face_dock = new QDockWidget("Faces", this);
  face_dock->setWidget(faces_);
  face_dock->setFeatures(QDockWidget::DockWidgetMovable);
  addDockWidget(Qt::LeftDockWidgetArea, face_dock);

  // Right: display controls, legend, reports.
  auto* panel = new QWidget;
  auto* layout = new QVBoxLayout(panel);
  verdict_ = new QLabel;
  verdict_->setAlignment(Qt::AlignCenter);
  layout->addWidget(verdict_);

  auto* display = new QGroupBox("Display");
  auto* form = new QFormLayout(display);
  band_mode_ = new QRadioButton("Tolerance interval");
  threshold_mode_ = new QRadioButton("Threshold");
  auto* modes = new QButtonGroup(display);
  modes->addButton(band_mode_);
  modes->addButton(threshold_mode_);
  auto* mode_row = new QHBoxLayout;
  mode_row->addWidget(band_mode_);
  mode_row->addWidget(threshold_mode_);
  form->addRow(mode_row);
  lower_ = MmSpin(-100, 100, 0.01);
  upper_ = MmSpin(-100, 100, 0.01);
  threshold_ = MmSpin(-100, 100, 0.01);
  form->addRow("Lower", lower_);
  form->addRow("Upper", upper_);
  auto* reset = new QPushButton("Reset to specification band");
  form->addRow(reset);
  form->addRow("Threshold", threshold_);
  hide_outliers_ = new QCheckBox("Hide outliers and unlabelled points");
  form->addRow(hide_outliers_);
  show_cad_ = new QCheckBox("Show CAD faces");
  form->addRow(show_cad_);
  cad_opacity_ = new QSlider(Qt::Horizontal);
  cad_opacity_->setRange(0, 100);
  form->addRow("CAD opacity", cad_opacity_);
  segments_ = new QCheckBox("Deviation segments");
  form->addRow(segments_);
  magnification_ = new QDoubleSpinBox;
  magnification_->setRange(1, 1000);
  magnification_->setSuffix(" x");
  magnification_->setKeyboardTracking(false);
  form->addRow("Magnification", magnification_);
  worst_n_ = new QSpinBox;
  worst_n_->setRange(1, 100000);
  worst_n_->setKeyboardTracking(false);
  form->addRow("Worst N (part)", worst_n_);
  layout->addWidget(display);

  legend_ = new LegendWidget;
  layout->addWidget(legend_);
  counts_ = new QLabel;
  counts_->setWordWrap(true);
  layout->addWidget(counts_);
  histogram_ = new QLabel;
  histogram_->setMinimumSize(380, 170);
  layout->addWidget(histogram_);
  QFont mono("DejaVu Sans Mono");
  mono.setStyleHint(QFont::Monospace);
  mono.setPointSize(8);
  face_report_ = new QPlainTextEdit;
  face_report_->setReadOnly(true);
  face_report_->setFont(mono);
  face_report_->setMinimumHeight(200);
  layout->addWidget(face_report_);
  point_report_ = new QPlainTextEdit;
  point_report_->setReadOnly(true);
  point_report_->setFont(mono);
  point_report_->setPlaceholderText("Click a point for its local report; double-click a face to isolate it.");
  point_report_->setMaximumHeight(110);
  layout->addWidget(point_report_);
  auto* right_dock = new QDockWidget("Inspection", this);
  right_dock->setWidget(panel);
  right_dock->setFeatures(QDockWidget::DockWidgetMovable);
  addDockWidget(Qt::RightDockWidgetArea, right_dock);

  auto settings_from_controls = [this] {
    ViewSettings s = state_->settings();
    s.mode = threshold_mode_->isChecked() ? ColourScaleMode::kThreshold : ColourScaleMode::kToleranceBand;
    s.threshold_mm = threshold_->value();
    s.hide_outliers = hide_outliers_->isChecked();
    s.show_cad = show_cad_->isChecked();
    s.cad_opacity = cad_opacity_->value() / 100.0;
    s.show_segments = segments_->isChecked();
    s.segment_magnification = magnification_->value();
    s.segment_worst_n = worst_n_->value();
    return s;
  };
  auto on_change = [this, settings_from_controls] {
    if (!syncing_ && state_) Apply(settings_from_controls());
  };
  auto on_interval = [this, settings_from_controls] {
    if (syncing_ || !state_) return;
    ViewSettings s = settings_from_controls();
    s.lower_mm = lower_->value();
    s.upper_mm = upper_->value();
    s.use_face_bands = false;  // an edited interval applies to every shown point
    Apply(s);
  };
  connect(band_mode_, &QRadioButton::toggled, this, on_change);
  connect(threshold_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, on_change);
  connect(lower_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, on_interval);
  connect(upper_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, on_interval);
  for (QCheckBox* c : {hide_outliers_, show_cad_, segments_}) connect(c, &QCheckBox::toggled, this, on_change);
  connect(cad_opacity_, &QSlider::valueChanged, this, on_change);
  connect(magnification_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, on_change);
  connect(worst_n_, qOverload<int>(&QSpinBox::valueChanged), this, on_change);
  connect(reset, &QPushButton::clicked, this, [this] {
    if (state_) OnFaceSelected(state_->settings().selected_face);
  });

  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("Export PDF report...", this, [this] { ExportPdf(); });
  file->addAction("Save view as PNG...", this, [this] { SaveSnapshot(); });
  file->addSeparator();
  file->addAction("Quit", this, [this] { close(); });
  QMenu* history = menuBar()->addMenu("&History");
  history_action_ = history->addAction("Selected face over the stored parts...", this, [this] {
    const int face = state_ ? state_->settings().selected_face : 0;
    if (face <= 0) {
      QMessageBox::information(this, "Face history", "Select a face first.");
      return;
    }
    ShowFaceHistory(this, history_db_, face);
  });
  history_action_->setEnabled(false);
  QMenu* view = menuBar()->addMenu("&View");
  const std::pair<const char*, StandardView> views[] = {
      {"Iso", StandardView::kIso}, {"Top", StandardView::kTop}, {"Front", StandardView::kFront}};
  for (const auto& [name, v] : views) {
    const StandardView sv = v;
    view->addAction(name, this, [this, sv] {
      scene_->SetView(sv);
      Render();
    });
  }
}

void MainWindow::SetHistoryDatabase(const std::string& location) {
  history_db_ = location;
  history_action_->setEnabled(!location.empty());
  history_action_->setToolTip(QString::fromStdString(location));
}

void MainWindow::SetResult(InspectionResult result, std::unique_ptr<CadModel> model) {
  result_ = std::move(result);
  model_ = std::move(model);
  state_ = std::make_unique<ViewState>(result_);
  scene_->SetCad(model_ ? &model_->mesh : nullptr);
  const QString verdict = QString::fromStdString(ToString(result_.verdict));
  const QColor c = VerdictColour(result_.verdict);
  verdict_->setText(verdict);
  verdict_->setStyleSheet(QString("font-size: 22pt; font-weight: bold; color: white; background: %1; padding: 4px;")
                              .arg(c.name()));
  setWindowTitle(QString("CADInspect viewer - %1 - %2")
                     .arg(QString::fromStdString(result_.inputs.cad_path), verdict));
  FillFaceList();
  SyncControlsFromState();
  scene_->Update(*state_);
  scene_->SetView(StandardView::kIso);
  RefreshPanels();
  statusBar()->showMessage(QString("%1 points, %2 faces%3")
                               .arg(result_.points.size())
                               .arg(result_.faces.size())
                               .arg(model_ ? "" : "  (CAD model not readable: points only)"));
}

void MainWindow::FillFaceList() {
  syncing_ = true;
  faces_->clear();
  auto* part = new QTreeWidgetItem({"Part", "", QString::fromStdString(ToString(result_.verdict)),
                                    QString::number(result_.part.points), Mm(result_.part.mean_mm),
                                    Mm(result_.part.min_mm) + " / " + Mm(result_.part.max_mm)});
  part->setData(0, Qt::UserRole, 0);
  part->setBackground(2, VerdictColour(result_.verdict));
  faces_->addTopLevelItem(part);
  for (const FaceResult& f : result_.faces) {
    const std::string verdict = FaceVerdictString(f);
    QString label = QString::number(f.id);
    if (!f.name.empty()) label += " " + QString::fromStdString(f.name);
    auto* item = new QTreeWidgetItem({label, QString::fromStdString(ToString(f.type)), QString::fromStdString(verdict),
                                      QString::number(f.stats.points), Mm(f.stats.mean_mm),
                                      Mm(f.stats.min_mm) + " / " + Mm(f.stats.max_mm)});
    item->setData(0, Qt::UserRole, f.id);
    item->setBackground(2, FaceVerdictColour(f));
    item->setForeground(2, Qt::white);
    faces_->addTopLevelItem(item);
  }
  faces_->setCurrentItem(part);
  syncing_ = false;
}

void MainWindow::SyncControlsFromState() {
  syncing_ = true;
  const ViewSettings& s = state_->settings();
  band_mode_->setChecked(s.mode == ColourScaleMode::kToleranceBand);
  threshold_mode_->setChecked(s.mode == ColourScaleMode::kThreshold);
  lower_->setValue(s.lower_mm);
  upper_->setValue(s.upper_mm);
  threshold_->setValue(s.threshold_mm);
  hide_outliers_->setChecked(s.hide_outliers);
  show_cad_->setChecked(s.show_cad);
  cad_opacity_->setValue(static_cast<int>(std::lround(s.cad_opacity * 100)));
  segments_->setChecked(s.show_segments);
  magnification_->setValue(s.segment_magnification);
  worst_n_->setValue(s.segment_worst_n);
  for (int i = 0; i < faces_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* item = faces_->topLevelItem(i);
    if (item->data(0, Qt::UserRole).toInt() == s.selected_face) faces_->setCurrentItem(item);
  }
  syncing_ = false;
}

void MainWindow::Apply(ViewSettings settings, bool render) {
  std::string error;
  if (!state_->SetSettings(settings, &error)) {
    statusBar()->showMessage(QString::fromStdString(error));
    SyncControlsFromState();
    return;
  }
  scene_->Update(*state_);
  RefreshPanels();
  if (render) RenderInteractive();
}

void MainWindow::ApplySettings(int face, const ViewSettings& settings, bool set_interval, StandardView view) {
  if (!state_) return;
  state_->SelectFace(face);
  ViewSettings s = settings;
  s.selected_face = state_->settings().selected_face;
  if (!set_interval) {
    s.lower_mm = state_->settings().lower_mm;
    s.upper_mm = state_->settings().upper_mm;
    s.use_face_bands = true;
  } else {
    s.use_face_bands = false;
  }
  Apply(s, /*render=*/false);  // the full-resolution render below is the first
  SyncControlsFromState();
  scene_->SetView(view);
  Render();
}

void MainWindow::OnFaceSelected(int face_id) {
  state_->SelectFace(face_id);
  SyncControlsFromState();
  scene_->Update(*state_);
  scene_->FrameShown();
  RefreshPanels();
  Render();
}

void MainWindow::OnClick(int x, int y, bool double_click) {
  if (!state_) return;
  if (double_click) {
    const int face = scene_->PickFace(x, y);
    if (face > 0) OnFaceSelected(face);
    return;
  }
  const long index = scene_->PickPoint(x, y);
  if (index >= 0) point_report_->setPlainText(QString::fromStdString(state_->PointReport(static_cast<size_t>(index))));
}

void MainWindow::RefreshPanels() {
  const ViewSettings& s = state_->settings();
  const ViewCounts& c = state_->counts();
  QString note = s.mode == ColourScaleMode::kThreshold ? "threshold"
                 : s.use_face_bands && s.selected_face == 0 ? "(each face's own band)"
                                                            : "";
  legend_->SetScale(state_->scale(), note);
  if (s.mode == ColourScaleMode::kThreshold) {
    counts_->setText(QString("Shown %1 points: %2 below and %3 at or above %4 mm, %5 without deviation")
                         .arg(c.shown).arg(c.in_band).arg(c.above).arg(Mm(s.threshold_mm)).arg(c.no_data));
  } else {
    counts_->setText(QString("Shown %1 points: %2 in the interval, %3 above, %4 below, %5 without deviation")
                         .arg(c.shown).arg(c.in_band).arg(c.above).arg(c.below).arg(c.no_data));
  }
  face_report_->setPlainText(QString::fromStdString(state_->FaceReport(s.selected_face)));
  // Histogram of the shown points' deviations against the displayed interval.
  const Histogram h = ComputeHistogram(state_->shown_deviations(), state_->scale().options().lower_mm,
                                       state_->scale().options().upper_mm);
  const int w = std::max(histogram_->width(), 380), hh = 170;
  const RgbImage img = RenderHistogram(h, state_->scale(), w, hh,
                                       s.selected_face > 0 ? "Face " + std::to_string(s.selected_face) : "Part");
  if (!img.empty()) {
    histogram_->setPixmap(QPixmap::fromImage(
        QImage(img.pixels.data(), img.width, img.height, img.width * 3, QImage::Format_RGB888).copy()));
  }
}

namespace {
// Frames per second VTK aims at while the user interacts, and at rest.
constexpr double kInteractiveRate = 15.0;
constexpr double kStillRate = 0.0001;
}  // namespace

void MainWindow::Render() {
  render_window_->SetDesiredUpdateRate(kStillRate);
  render_window_->Render();
}

void MainWindow::RenderInteractive() {
  render_window_->SetDesiredUpdateRate(kInteractiveRate);
  render_window_->Render();
  still_render_->start();
}

bool MainWindow::SaveScreenshot(const QString& path, bool view_only) {
  Render();
  const QImage image = view_only ? vtk_widget_->grabFramebuffer() : grab().toImage();
  const std::string temp = TemporaryNameFor(path.toStdString());
  if (image.isNull() || !image.save(QString::fromStdString(temp), "PNG")) return false;
  return CommitTemporary(temp, path.toStdString()).ok();
}

void MainWindow::ExportPdf() {
  const QString path = QFileDialog::getSaveFileName(this, "Export PDF report", "report.pdf", "PDF (*.pdf)");
  if (path.isEmpty()) return;
  const PdfReportSummary s = WritePdfReport(result_, model_ ? &model_->mesh : nullptr, PdfReportOptions{}, path.toStdString());
  if (s.ok()) {
    statusBar()->showMessage("Wrote " + path);
  } else {
    QMessageBox::warning(this, "PDF report", QString::fromStdString(s.message));
  }
}

void MainWindow::SaveSnapshot() {
  const QString path = QFileDialog::getSaveFileName(this, "Save view", "view.png", "PNG (*.png)");
  if (path.isEmpty()) return;
  if (!SaveScreenshot(path, /*view_only=*/true)) {
    QMessageBox::warning(this, "Save view", "Cannot write " + path);
  } else {
    statusBar()->showMessage("Wrote " + path);
  }
}

}  // namespace cadinspect
