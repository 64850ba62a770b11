// cadinspect-view: the viewer's own executable, started by `cadinspect view` (app/view_command.cpp)
// with the same arguments. Qt and VTK (some hundred shared libraries to load and relocate at
// every start) are linked only here, not into cadinspect.

#include <CLI/CLI.hpp>

#include "app/command_line.h"
#include "common/memory_tuning.h"
#include "gui/viewer.h"

namespace cadinspect {
namespace {

int RunViewerCommand(const std::vector<std::string>& args) {
  CLI::App app("Interactive viewer of an inspection: colour map, tolerance interval, threshold, deviation segments, per-face reports",
               "view");
  ViewerOptions o;
  std::string mode = "band";
  double lower = 0, upper = 0;
  app.add_option("--result", o.result_dir, "result directory written by `cadinspect inspect`");
  app.add_option("--cad", o.files.cad_path, "CAD model (with --scan and --tolerances: inspect, then view)");
  app.add_option("--scan", o.files.scan_path, "scan file");
  app.add_option("--tolerances", o.files.tolerance_path, "tolerance specification (YAML/JSON)");
  app.add_option("--screenshot", o.screenshot_path, "render the window once, save it as PNG and exit");
  app.add_flag("--screenshot-view", o.screenshot_view_only, "the screenshot holds only the 3D view, not the whole window");
  app.add_option("--measure-frames", o.measure_frames, "time N rotations and N interval edits, print, exit");
  app.add_option("--face", o.face, "select this face id (0: whole part)");
  app.add_option("--mode", mode, "colour mode: band (tolerance interval) or threshold")->check(CLI::IsMember({"band", "threshold"}));
  auto* lower_opt = app.add_option("--lower", lower, "displayed interval lower limit, mm (with --upper)");
  auto* upper_opt = app.add_option("--upper", upper, "displayed interval upper limit, mm (with --lower)");
  lower_opt->needs(upper_opt);
  upper_opt->needs(lower_opt);
  app.add_option("--threshold", o.settings.threshold_mm, "threshold, mm (mode threshold)");
  app.add_flag("--segments", o.settings.show_segments, "draw deviation segments point -> foot point");
  app.add_option("--magnify", o.settings.segment_magnification, "segment magnification factor");
  app.add_option("--worst", o.settings.segment_worst_n, "segments for the N worst points of the part");
  app.add_flag("--hide-outliers", o.settings.hide_outliers, "hide outliers and unlabelled points");
  app.add_flag("!--no-cad", o.settings.show_cad, "do not shade the CAD faces");
  app.add_option("--db", o.history_db, "history database for the History menu (default: history.sqlite beside "
                                       "the result directory, when there is one)");
  app.add_option("--view", o.view, "standard view: iso, top, front");
  app.add_option("--width", o.width_px, "window width, px");
  app.add_option("--height", o.height_px, "window height, px");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;
  o.settings.mode = mode == "threshold" ? ColourScaleMode::kThreshold : ColourScaleMode::kToleranceBand;
  if (lower_opt->count() > 0) {
    o.set_interval = true;
    o.settings.lower_mm = lower;
    o.settings.upper_mm = upper;
  }
  std::string error;
  if (!o.Check(&error)) {
    PrintError("view", error);
    return 2;
  }
  return RunViewer(o);
}

}  // namespace
}  // namespace cadinspect

int main(int argc, char** argv) {
  cadinspect::TuneProcessMemory();
  try {
    return cadinspect::RunViewerCommand(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    cadinspect::PrintError("view", std::string("internal error: ") + e.what());
    return 4;
  }
}
