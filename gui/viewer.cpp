#include "gui/viewer.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkLogger.h>

#include <QApplication>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSurfaceFormat>
#include <QTimer>
#include <atomic>
#include <iostream>
#include <mutex>
#include <filesystem>
#include <thread>

#include "cad/model_cache.h"
#include "common/logging.h"
#include "gui/main_window.h"
#include "reports/result_files.h"

namespace cadinspect {
namespace {

// Progress of the worker thread, polled by the GUI thread.
class SharedProgress : public Progress {
 public:
  void Update(const std::string& stage, double fraction) override {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = stage;
    fraction_ = fraction;
  }
  std::pair<std::string, double> Get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {stage_, fraction_};
  }

 private:
  mutable std::mutex mutex_;
  std::string stage_ = "reading";
  double fraction_ = 0.0;
};

std::unique_ptr<CadModel> ReadModelOrNull(const std::string& path) {
  if (path.empty()) return nullptr;
  auto model = std::make_unique<CadModel>();
  CadReadSummary summary;
  CadReadOptions options;
  options.cache_dir = DefaultCadCacheDirectory();
  const Status s = ReadCadModel(path, options, model.get(), &summary);
  if (!s.ok()) {
    CI_LOG(kWarning) << "viewer: CAD model not shown: " << s.message();
    return nullptr;
  }
  return model;
}

StandardView ViewFromOptions(const ViewerOptions& options) {
  StandardView v = StandardView::kIso;
  FromString(options.view, &v);
  return v;
}

}  // namespace

bool ViewerOptions::Check(std::string* error) const {
  const bool raw = !files.cad_path.empty() || !files.scan_path.empty() || !files.tolerance_path.empty();
  if (result_dir.empty() == !raw) {
    *error = "give either --result DIR or all of --cad, --scan and --tolerances";
    return false;
  }
  if (raw && (files.cad_path.empty() || files.scan_path.empty() || files.tolerance_path.empty())) {
    *error = "--cad, --scan and --tolerances go together";
    return false;
  }
  StandardView v;
  if (!FromString(view, &v) || v == StandardView::kCloseUp) {
    *error = "ViewerOptions::view = " + view + ", must be iso, top or front";
    return false;
  }
  if (width_px < 320 || height_px < 240) {
    *error = "window size must be at least 320 x 240";
    return false;
  }
  return settings.Check(error);
}

int RunViewer(const ViewerOptions& options) {
  // Read everything that can fail before any window exists.
  InspectionResult loaded;
  std::unique_ptr<CadModel> model;
  if (!options.result_dir.empty()) {
    const Status s = ReadResultFiles(options.result_dir, &loaded);
    if (!s.ok()) {
      std::cerr << "cadinspect view: " << s.message() << "\n";
      return ExitCodeFor(s);
    }
    model = ReadModelOrNull(loaded.inputs.cad_path);
  }

  // Keep VTK's log to errors so the terminal shows ours.
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_ERROR);
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  static int argc = 1;
  static char name[] = "cadinspect";
  static char* argv[] = {name, nullptr};
  QApplication app(argc, argv);
  MainWindow window;
  window.resize(options.width_px, options.height_px);
  std::string history_db = options.history_db;
  if (history_db.empty() && !options.result_dir.empty()) {
    const std::filesystem::path beside = std::filesystem::path(options.result_dir).lexically_normal().parent_path() / "history.sqlite";
    if (std::filesystem::exists(beside)) history_db = beside.string();
  }
  window.SetHistoryDatabase(history_db);

  int exit_code = 0;
  auto finish_setup = [&] {
    window.ApplySettings(options.face, options.settings, options.set_interval, ViewFromOptions(options));
    if (options.measure_frames > 0 || !options.screenshot_path.empty()) {
      QTimer::singleShot(0, &window, [&] {
        // With both, the screenshot shows the view at rest after the measured interaction.
        if (options.measure_frames > 0) {
          std::cerr << "interaction: " << window.MeasureInteraction(options.measure_frames) << "\n";
        }
        if (options.screenshot_path.empty()) {
          QApplication::quit();
          return;
        }
        window.Render();
        QApplication::processEvents();
        if (!window.SaveScreenshot(QString::fromStdString(options.screenshot_path), options.screenshot_view_only)) {
          std::cerr << "cadinspect view: cannot write screenshot " << options.screenshot_path << "\n";
          exit_code = 4;
        }
        QApplication::quit();
      });
    }
  };

  std::thread worker;
  SharedProgress progress;
  std::atomic<bool> done{false};
  Status worker_status;
  InspectionSummary worker_summary;
  auto worker_model = std::make_unique<CadModel>();
  InspectionResult worker_result;

  window.show();
  if (!options.result_dir.empty()) {
    window.SetResult(std::move(loaded), std::move(model));
    finish_setup();
  } else {
    // Raw inputs: the pipeline runs in a worker thread; the window stays responsive.
    auto* dialog = new QProgressDialog("Inspecting...", "Cancel", 0, 100, &window);
    dialog->setWindowModality(Qt::WindowModal);
    dialog->setMinimumDuration(0);
    QObject::connect(dialog, &QProgressDialog::canceled, [&progress] { progress.Cancel(); });
    worker = std::thread([&] {
      worker_status = RunInspectionOnFiles(options.files, options.inspection, worker_model.get(), &worker_result,
                                           &worker_summary, &progress);
      done = true;
    });
    auto* timer = new QTimer(&window);
    QObject::connect(timer, &QTimer::timeout, [&, timer, dialog] {
      const auto [stage, fraction] = progress.Get();
      dialog->setLabelText(QString::fromStdString("Inspecting: " + stage));
      dialog->setValue(static_cast<int>(fraction * 100));
      if (!done) return;
      timer->stop();
      worker.join();
      dialog->close();
      if (!worker_status.ok() || worker_summary.termination == InspectionSummary::Termination::kCancelled) {
        const std::string message = worker_status.ok() ? worker_summary.message : worker_status.message();
        std::cerr << "cadinspect view: " << message << "\n";
        exit_code = worker_status.ok() ? 4 : ExitCodeFor(worker_status);
        if (options.screenshot_path.empty()) QMessageBox::critical(&window, "Inspection", QString::fromStdString(message));
        QApplication::quit();
        return;
      }
      window.SetResult(std::move(worker_result), std::move(worker_model));
      finish_setup();
    });
    timer->start(100);
  }
  const int app_code = app.exec();
  if (worker.joinable()) {
    progress.Cancel();
    worker.join();
  }
  return exit_code != 0 ? exit_code : app_code;
}

}  // namespace cadinspect
