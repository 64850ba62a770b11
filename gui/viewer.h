#pragma once
// Entry point of `cadinspect view`: the Qt 5 + VTK 9 window on an inspection result, or on raw
// inputs run through the pipeline in a worker thread.

#include <string>

#include "gui/view_state.h"
#include "inspect/inspection_files.h"

namespace cadinspect {

struct ViewerOptions {
  // Either a result directory written by `cadinspect inspect` ...
  std::string result_dir;
  // ... or raw inputs, inspected in a worker thread with a progress bar and a cancel button.
  InspectionFiles files;
  InspectionOptions inspection;
  // Render the window once, save it as PNG here and exit (tests, documentation).
  std::string screenshot_path;
  // What the screenshot holds: the whole window, or only the 3D view.
  bool screenshot_view_only = false;
  // > 0: time this many rotations and interval edits, print the figures to stderr and exit
  // (after the screenshot, if one is asked for: it then shows the view at rest afterwards).
  int measure_frames = 0;
  // Initial display: face to select (0: whole part), mode, interval (when set_interval),
  // threshold, segments, hidden outliers, standard view ("iso", "top", "front").
  int face = 0;
  ViewSettings settings;
  bool set_interval = false;
  std::string view = "iso";
  // The history database behind the History menu; "" with a result directory: its parent's
  // history.sqlite when there is one (where `cadinspect batch` puts it).
  std::string history_db;
  int width_px = 1500;
  int height_px = 950;
  bool Check(std::string* error) const;
};

// Runs the viewer until its window closes; returns the process exit code (0, or 3 when the
// result directory or inputs cannot be read, 4 when the screenshot cannot be written).
int RunViewer(const ViewerOptions& options);

}  // namespace cadinspect
