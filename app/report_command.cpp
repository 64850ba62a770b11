// `cadinspect report --result DIR --out report.pdf`: re-renders the PDF conformance report of
// an inspection from its result directory (result.json + points.csv, reports/result_files.h).
// The CAD model named in result.json (or --cad) is read again for the grey CAD faces behind
// the points; when it cannot be read the report still shows the points (with a warning).
// --images DIR also writes the PNG views, the per-face histograms and histograms.csv.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "app/command_line.h"
#include "app/commands.h"
#include "cad/cad_reader.h"
#include "cad/model_cache.h"
#include "inspect/inspection_files.h"
#include "reports/pdf_report.h"
#include "reports/report_images.h"
#include "reports/result_files.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "report";

}  // namespace

int RunReportCommand(const std::vector<std::string>& args) {
  CLI::App app("Re-render the PDF conformance report of an inspection result directory", kName);
  std::string result_dir, out_path, cad_path, paper_text = "a4", images_dir, organisation;
  bool no_face_pages = false;
  PdfReportOptions options;
  app.add_option("--result", result_dir, "result directory written by 'cadinspect inspect'")->required();
  app.add_option("--out", out_path, "PDF file to write")->required();
  app.add_option("--cad", cad_path, "CAD model to draw behind the points (default: the one in result.json)");
  app.add_option("--paper", paper_text, "paper size: a4 or letter");
  app.add_option("--organisation", organisation, "organisation line in the page header");
  app.add_option("--images", images_dir, "also write the PNG views, histograms and histograms.csv here");
  app.add_option("--max-image-points", options.images.max_points, "points drawn per image at most");
  app.add_option("--whisker-factor", options.images.whisker_factor,
                 "deviation whisker magnification (<= 0: automatic, stated on each image)");
  app.add_flag("--no-face-pages", no_face_pages, "omit the per-face pages");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;
  if (!FromString(paper_text, &options.paper))
    return FailCommand(kName, Status::InvalidArgument("--paper '" + paper_text + "': must be a4 or letter"));
  options.organisation = organisation;
  options.face_sections = !no_face_pages;
  options.creation_time_utc = InspectionTimeUtc();  // the one field allowed to differ
  std::string error;
  if (!options.Check(&error)) return FailCommand(kName, Status::InvalidArgument(error));

  InspectionResult result;
  Status status = ReadResultFiles(result_dir, &result);
  if (!status.ok()) return FailCommand(kName, status);
  if (result.points.empty())
    std::cerr << "cadinspect report: warning: " << result_dir << " has no points.csv: the colour maps are empty\n";

  // The CAD tessellation for the grey faces; optional.
  if (cad_path.empty()) cad_path = result.inputs.cad_path;
  CadModel model;
  const Mesh* mesh = nullptr;
  if (!cad_path.empty()) {
    CadReadSummary read;
    CadReadOptions cad_options;
    cad_options.cache_dir = DefaultCadCacheDirectory();
    status = ReadCadModel(cad_path, cad_options, &model, &read);
    if (status.ok()) {
      mesh = &model.mesh;
    } else {
      std::cerr << "cadinspect report: warning: " << status.message() << ": drawing the points without the CAD faces\n";
    }
  }

  ReportImages images;
  const PdfReportSummary summary = WritePdfReport(result, mesh, options, out_path, &images);
  if (!summary.ok()) {
    return FailCommand(kName, summary.termination == PdfReportTermination::kInvalidOptions ? Status::InvalidArgument(summary.message)
                                                                             : Status::InvalidInput(summary.message));
  }
  if (!images_dir.empty()) {
    status = WriteReportImages(images, images_dir);
    if (!status.ok()) return FailCommand(kName, status);
  }
  std::cout << out_path << ": " << summary.pages << " pages, verdict " << ToString(result.verdict) << "\n";
  return 0;
}

}  // namespace cadinspect
