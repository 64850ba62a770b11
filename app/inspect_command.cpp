// `cadinspect inspect`: registration -> segmentation -> statistics, form fits and verdict
// (issue 7). Writes DIR/result.json, DIR/faces.csv, DIR/points.csv (reports/result_files.h,
// docs/result_schema.md) and, unless --report leaves pdf out, DIR/report.pdf with its images
// and histograms.csv (reports/pdf_report.h);
// prints the per-face table and the verdict; exits with the verdict code 0 / 10 / 20 / 30
// (2 usage or tolerance-spec error, 3 unreadable input, 4 internal error).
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
#include "app/commands.h"
#include "cad/model_cache.h"
#include "common/logging.h"
#include "inspect/inspection.h"
#include "inspect/inspection_files.h"
#include "reports/report_images.h"
#include "reports/pdf_report.h"
#include "reports/result_files.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "inspect";

struct Outputs {
  bool pdf = false;
};

// "--report pdf,csv,json": csv and json are always written (the output contract); pdf adds
// report.pdf and the report's images and histograms.csv.
bool ParseReports(const std::string& text, Outputs* out, std::string* error) {
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item == "pdf") out->pdf = true;
    else if (item != "csv" && item != "json") {
      *error = "--report '" + text + "': items must be pdf, csv or json";
      return false;
    }
  }
  return true;
}

}  // namespace

int RunInspectCommand(const std::vector<std::string>& args) {
  CLI::App app("Inspect a scanned part against its CAD model and tolerance specification: "
               "registration, segmentation, per-face statistics, form fits, verdict. Exit code: "
               "0 PASS, 10 REWORK, 20 FAIL, 30 INCONCLUSIVE", kName);
  std::string cad_path, scan_path, tol_path, out_dir, reports = "pdf,csv,json", units_text = "mm", cad_units_text = "mm";
  uint64_t seed = 1;
  double chord_mm = 0.0;
  bool aligned = false, verbose = false;
  app.add_option("--cad", cad_path, "CAD model (IGES, STEP, STL, PLY, OBJ)")->required();
  app.add_option("--scan", scan_path, "scan of the part (PLY, PCD, XYZ/ASC/CSV)")->required();
  app.add_option("--tolerances", tol_path, "tolerance specification (YAML or JSON)")->required();
  app.add_option("--out", out_dir, "result directory (created when missing)")->required();
  app.add_option("--report", reports, "outputs: pdf,csv,json (default all; csv and json are always written)");
  app.add_option("--units", units_text, "unit of the scan file's coordinates: mm, cm, m, in");
  app.add_option("--cad-units", cad_units_text, "unit of a mesh CAD file (STL/PLY/OBJ): mm, cm, m, in");
  app.add_option("--chord-tolerance", chord_mm, "tessellation chord tolerance, mm (0: automatic)");
  app.add_option("--seed", seed, "seed of the registration's random choices");
  app.add_flag("--aligned", aligned, "the scan is already in the CAD frame: skip registration (the pose is "
                                     "then not verified and the verdict cannot be PASS unless it is)");
  app.add_flag("--verbose", verbose, "print the stage reports");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  Outputs outputs;
  std::string error;
  if (!ParseReports(reports, &outputs, &error)) return FailCommand(kName, Status::InvalidArgument(error));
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
  InspectionOptions options;
  options.registration.seed = seed;
  options.skip_registration = aligned;

  TerminalProgress progress;
  CadModel model;
  InspectionResult result;
  InspectionSummary summary;
  Status st = RunInspectionOnFiles(files, options, &model, &result, &summary, &progress);
  if (!st.ok()) return FailCommand(kName, st);
  const double read_seconds = result.times.read_seconds;

  const auto tw = std::chrono::steady_clock::now();
  if (!(st = WriteResultFiles(out_dir, result)).ok()) return FailCommand(kName, st);
  const double write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count();
  if (outputs.pdf) {
    PdfReportOptions pdf_options;
    pdf_options.creation_time_utc = InspectionTimeUtc();
    ReportImages images;
    const PdfReportSummary pdf = WritePdfReport(result, &model.mesh, pdf_options, out_dir + "/report.pdf", &images);
    if (!pdf.ok()) return FailCommand(kName, Status::InvalidInput(out_dir + "/report.pdf: " + pdf.message));
    if (!(st = WriteReportImages(images, out_dir)).ok()) return FailCommand(kName, st);
    if (verbose) std::cerr << pdf.BriefReport() << "\n";
  }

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
  std::cout << "wrote " << out_dir << "/" << kResultJsonName << ", " << kFacesCsvName << ", " << kPointsCsvName
            << (outputs.pdf ? ", report.pdf, histograms.csv, images" : "") << "\n";
  return ExitCodeFor(result.verdict);
}

}  // namespace cadinspect
