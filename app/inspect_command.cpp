// `cadinspect inspect`: registration -> segmentation -> statistics, form fits and verdict
// Writes DIR/result.json, DIR/faces.csv, DIR/points.csv (reports/result_files.h,
// docs/result_schema.md) and, unless --report leaves pdf out, DIR/report.pdf with its images
// and histograms.csv (reports/pdf_report.h);
// prints the per-face table and the verdict; exits with the verdict code 0 / 10 / 20 / 30
// (2 usage or tolerance-spec error, or --out in use by another run; 3 unreadable input, 4
// internal error). The files appear in DIR all together or, when anything fails, not at all.
// With --serial the inspection is also stored in the history database (history/history_store.h).
//
// The tolerance file is checked against the CAD model before the scan is read: a bad spec
// runs nothing. Dates: SOURCE_DATE_EPOCH (seconds, UTC) when set, so that two runs on the
// same inputs give byte-identical result files; otherwise the current time.

#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/command_line.h"
#include "app/batch_manifest.h"
#include "app/commands.h"
#include "app/inspection_outputs.h"
#include "cad/model_cache.h"
#include "common/logging.h"
#include "common/staged_directory.h"
#include "history/history_store.h"
#include "inspect/inspection.h"
#include "inspect/inspection_files.h"
#include "reports/qif_results.h"
#include "reports/result_files.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "inspect";

}  // namespace

int RunInspectCommand(const std::vector<std::string>& args) {
  CLI::App app("Inspect a scanned part against its CAD model and tolerance specification: "
               "registration, segmentation, per-face statistics, form fits, verdict. Exit code: "
               "0 PASS, 10 REWORK, 20 FAIL, 30 INCONCLUSIVE", kName);
  std::string cad_path, scan_path, tol_path, out_dir, reports = "pdf,csv,json", units_text = "mm", cad_units_text = "mm";
  std::string serial, db_location;
  uint64_t seed = 1;
  double chord_mm = 0.0;
  bool aligned = false, verbose = false;
  app.add_option("--cad", cad_path, "CAD model (IGES, STEP, STL, PLY, OBJ)")->required();
  app.add_option("--scan", scan_path, "scan of the part (PLY, PCD, XYZ/ASC/CSV)")->required();
  app.add_option("--tolerances", tol_path, "tolerance specification (YAML or JSON)")->required();
  app.add_option("--out", out_dir, "result directory (created when missing)")->required();
  app.add_option("--report", reports, "outputs: pdf,csv,json,qif (default all; csv, json and qif are always written)");
  app.add_option("--serial", serial, "the part's serial number: written into the results and, with it, the inspection "
                                     "is stored in the history database");
  app.add_option("--db", db_location, "history database: an SQLite file or postgresql://... (default with --serial: "
                                      "history.sqlite beside the result directory)");
  app.add_option("--units", units_text, "unit of the scan file's coordinates: mm, cm, m, in");
  app.add_option("--cad-units", cad_units_text, "unit of a mesh CAD file (STL/PLY/OBJ): mm, cm, m, in");
  app.add_option("--chord-tolerance", chord_mm, "tessellation chord tolerance, mm (0: automatic)");
  app.add_option("--seed", seed, "seed of the registration's random choices");
  app.add_flag("--aligned", aligned, "the scan is already in the CAD frame: skip registration (the pose is "
                                     "then not verified and the verdict cannot be PASS unless it is)");
  app.add_flag("--verbose", verbose, "print the stage reports");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  InspectionOutputs outputs;
  std::string error;
  if (Status s = ParseReportList(reports, &outputs); !s.ok()) return FailCommand(kName, s);
  if (!serial.empty() && !IsUsableSerial(serial)) {
    return FailCommand(kName, Status::InvalidArgument("--serial '" + serial + "': must not be empty or hold '/', '\\' or control characters"));
  }
  if (!db_location.empty() && serial.empty()) return FailCommand(kName, Status::InvalidArgument("--db needs --serial"));
  if (!serial.empty() && db_location.empty()) {
    db_location = (std::filesystem::path(out_dir).lexically_normal().parent_path() / "history.sqlite").string();
  }
  InspectionFiles files;
  files.cad_path = cad_path;
  files.scan_path = scan_path;
  files.tolerance_path = tol_path;
  if (!FromString(units_text, &files.scan_units)) return FailCommand(kName, Status::InvalidArgument("--units " + units_text + ": must be mm, cm, m or in"));
  if (!FromString(cad_units_text, &files.cad.mesh_units)) {
    return FailCommand(kName, Status::InvalidArgument("--cad-units " + cad_units_text + ": must be mm, cm, m or in"));
  }
  files.cad.chord_tolerance_mm = chord_mm;
  files.cad.cache_dir = DefaultCadCacheDirectory();
  if (!files.cad.Check(&error)) return FailCommand(kName, Status::InvalidArgument("--chord-tolerance: " + error));
  if (std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir)) {
    return FailCommand(kName, Status::InvalidArgument("--out " + out_dir + ": exists and is not a directory"));
  }
  // Every result file is written into a staging directory and moved into --out only when all
  // are complete; the lock refuses a second run into the same --out at once.
  std::unique_ptr<StagedDirectory> staged;
  if (Status st = StagedDirectory::Open(out_dir, &staged); !st.ok()) return FailCommand(kName, st);
  InspectionOptions options;
  options.registration.seed = seed;
  options.skip_registration = aligned;

  // The database first: an unusable one is found before the inspection runs.
  std::unique_ptr<HistoryStore> store;
  if (!db_location.empty()) {
    if (Status s = HistoryStore::Open(db_location, {}, &store); !s.ok()) return FailCommand(kName, s);
  }
  TerminalProgress progress;
  CadModel model;
  InspectionResult result;
  InspectionSummary summary;
  Status st = RunInspectionOnFiles(files, options, &model, &result, &summary, &progress);
  if (!st.ok()) return FailCommand(kName, st);
  result.inputs.serial = serial;
  const double read_seconds = result.times.read_seconds;
  double write_seconds = 0.0;
  if (!(st = WriteInspectionOutputs(staged->path(), result, model, outputs, verbose, &write_seconds)).ok()) return FailCommand(kName, st);
  if (!(st = staged->Commit({kResultJsonName})).ok()) return FailCommand(kName, st);
  std::string stored;
  if (store && !(st = StoreInspection(store.get(), result, serial, out_dir, &stored)).ok()) return FailCommand(kName, st);

  if (verbose) {
    std::cerr << result.registration.FullReport() << "\n" << result.segmentation.FullReport() << "\n";
  }
  CI_LOG(kInfo) << "times: read " << read_seconds << " s, registration " << result.times.registration_seconds
                << " s, segmentation " << result.times.segmentation_seconds << " s, statistics+forms "
                << result.times.statistics_seconds << " s (form fits " << result.times.form_fit_seconds
                << " s), writing " << write_seconds << " s";
  std::cout << FaceTable(result);
  for (const VerdictReason& r : result.reasons) std::cout << "  - " << ToString(r.verdict) << ": " << r.text << "\n";
  std::cout << "verdict: " << ToString(result.verdict) << "\n";
  std::cout << "wrote " << out_dir << "/" << kResultJsonName << ", " << kFacesCsvName << ", " << kPointsCsvName << ", "
            << kResultQifName << (outputs.pdf ? ", report.pdf, histograms.csv, images" : "") << "\n";
  if (!stored.empty()) std::cout << stored << "\n";
  return ExitCodeFor(result.verdict);
}

}  // namespace cadinspect
