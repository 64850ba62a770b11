// `cadinspect deviation`: per-point signed distance of an already aligned scan to the exact
// CAD surfaces (issue 3) — CloudCompare's cloud-to-mesh distance, against the true NURBS.
//
// dev.csv: header "index,face_id,signed_distance_mm,foot_x,foot_y,foot_z,u,v", then one row
// per point of the scan in file order (index 0-based). A point with no face within
// --max-distance (or a NaN cell of an organised scan) gets face_id 0 and empty fields.
// Distances and feet are printed to 1e-9 mm, (u, v) to 12 significant digits.

#include <CLI/CLI.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>

#include "acquisition/scan_io.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "cad/cad_reader.h"
#include "cad/projection.h"
#include "common/atomic_file.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "deviation";

void Append(std::string* out, double value, std::chars_format format, int precision) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, format, precision);
  out->append(buffer, result.ptr);
}

void AppendRow(std::string* out, size_t index, const SurfaceProjection& r) {
  char buffer[32];
  out->append(buffer, std::to_chars(buffer, buffer + sizeof(buffer), index).ptr);
  out->push_back(',');
  out->append(buffer, std::to_chars(buffer, buffer + sizeof(buffer), r.face_id).ptr);
  if (!r.found()) {
    out->append(",,,,,,\n");
    return;
  }
  for (double mm : {r.signed_distance_mm, r.foot.x(), r.foot.y(), r.foot.z()}) {
    out->push_back(',');
    Append(out, mm, std::chars_format::fixed, 9);
  }
  for (double t : {r.uv.x(), r.uv.y()}) {
    out->push_back(',');
    Append(out, t, std::chars_format::general, 12);
  }
  out->push_back('\n');
}

}  // namespace

int RunDeviationCommand(const std::vector<std::string>& args) {
  CLI::App app("Signed distance of every point of an aligned scan to the exact CAD faces "
               "(CSV: index,face_id,signed_distance_mm,foot_x,foot_y,foot_z,u,v)", kName);
  std::string cad_path, scan_path, out_path, units_text = "mm", cad_units_text = "mm";
  double max_distance_mm = 0.0, chord_mm = 0.0;
  app.add_option("--cad", cad_path, "CAD model (IGES, STEP, STL, PLY, OBJ)")->required();
  app.add_option("--scan", scan_path, "scan already in the CAD frame (PLY, PCD, XYZ/CSV)")->required();
  app.add_option("--out", out_path, "CSV file to write")->required();
  app.add_option("--max-distance", max_distance_mm,
                 "points farther than this from every face get face_id 0, mm (0: no limit)");
  app.add_option("--units", units_text, "unit of the scan file's coordinates: mm, cm, m, in");
  app.add_option("--cad-units", cad_units_text, "unit of a mesh CAD file (STL/PLY/OBJ): mm, cm, m, in");
  app.add_option("--chord-tolerance", chord_mm, "tessellation chord tolerance, mm (0: automatic)");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  ScanReadOptions scan_options;
  CadReadOptions cad_options;
  if (!FromString(units_text, &scan_options.units))
    return FailCommand(kName, Status::InvalidArgument("--units '" + units_text + "': must be mm, cm, m or in"));
  if (!FromString(cad_units_text, &cad_options.mesh_units))
    return FailCommand(kName, Status::InvalidArgument("--cad-units '" + cad_units_text + "': must be mm, cm, m or in"));
  if (!(max_distance_mm >= 0.0) || !std::isfinite(max_distance_mm))
    return FailCommand(kName, Status::InvalidArgument("--max-distance must be a finite value >= 0 (0: no limit)"));
  cad_options.chord_tolerance_mm = chord_mm;
  std::string error;
  if (!cad_options.Check(&error)) return FailCommand(kName, Status::InvalidArgument(error));
  const double limit_mm = max_distance_mm > 0.0 ? max_distance_mm : std::numeric_limits<double>::infinity();

  const auto t0 = std::chrono::steady_clock::now();
  CadModel model;
  CadReadSummary cad_summary;
  Status status = ReadCadModel(cad_path, cad_options, &model, &cad_summary);
  if (!status.ok()) return FailCommand(kName, status);
  for (const std::string& w : cad_summary.warnings) PrintError(kName, "warning: " + w);
  Scan scan;
  ScanReadInfo scan_info;
  status = ReadScan(scan_path, scan_options, &scan, &scan_info);
  if (!status.ok()) return FailCommand(kName, status);
  if (scan_info.dropped_non_finite > 0) {
    // The reader drops NaN points of unorganised clouds, so file positions are lost.
    PrintError(kName, "warning: " + scan_path + ": " + std::to_string(scan_info.dropped_non_finite) +
                          " points with NaN/Inf coordinates were dropped; index counts the remaining points");
  }
  const auto t1 = std::chrono::steady_clock::now();

  const std::unique_ptr<CadProjector> projector = CadProjector::Build(model, ProjectionOptions(), &status);
  if (!projector) return FailCommand(kName, status);
  std::vector<SurfaceProjection> results;
  projector->ProjectBatch(scan.points, limit_mm, &results);
  const auto t2 = std::chrono::steady_clock::now();

  // Rows formatted in parallel blocks, written in order.
  constexpr size_t kBlock = 16384;
  std::vector<std::string> blocks((results.size() + kBlock - 1) / kBlock);
  tbb::parallel_for(size_t{0}, blocks.size(), [&](size_t b) {
    std::string& text = blocks[b];
    text.reserve(kBlock * 96);
    for (size_t k = b * kBlock; k < std::min(results.size(), (b + 1) * kBlock); ++k) AppendRow(&text, k, results[k]);
  });
  AtomicFile file(out_path);
  if (!file.is_open()) return FailCommand(kName, Status::InvalidInput(out_path + ": cannot create the output file"));
  file.stream() << "index,face_id,signed_distance_mm,foot_x,foot_y,foot_z,u,v\n";
  for (const std::string& text : blocks) file.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  status = file.Commit();
  if (!status.ok()) return FailCommand(kName, status);
  const auto t3 = std::chrono::steady_clock::now();

  size_t on_face = 0, inexact = 0;
  double max_abs = 0.0;
  for (const SurfaceProjection& r : results) {
    if (!r.found()) continue;
    ++on_face;
    inexact += !r.exact;
    max_abs = std::max(max_abs, std::abs(r.signed_distance_mm));
  }
  auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::cout << "deviation: " << scan.size() << " points, " << on_face << " on " << model.faces.size()
            << " faces (" << inexact << " from the tessellation only), max |d| " << max_abs << " mm; read "
            << seconds(t0, t1) << " s, project " << seconds(t1, t2) << " s, write " << seconds(t2, t3)
            << " s -> " << out_path << "\n";
  return 0;
}

}  // namespace cadinspect
