// `cadinspect deviation`: per-point signed distance of an already aligned scan to the exact
// CAD surfaces — CloudCompare's cloud-to-mesh distance, against the true NURBS.
//
// dev.csv: header "index,face_id,signed_distance_mm,foot_x,foot_y,foot_z,u,v", then one row
// per point of the scan file in file order (index: the point's 0-based position in the
// file). A point with no face within --max-distance, or with NaN/Inf coordinates (which the
// reader drops from an unorganised cloud: ScanReadInfo::dropped_indices puts their rows
// back), gets face_id 0 and empty fields. Distances, feet and (u, v) are rounded to 9
// decimals (1e-9 mm; kDecimals below says why that is enough for (u, v)), trailing zeros
// dropped ("121.5", "0").

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>

#include "acquisition/scan_io.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "cad/cad_reader.h"
#include "cad/model_cache.h"
#include "cad/projection.h"
#include "common/atomic_file.h"
#include "common/number_format.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "deviation";
// Decimals of the distance, the foot and (u, v): 1e-9 mm, far below any scanner's noise.
// Rounding (u, v) to 1e-9 moves the point s(u, v) by at most 5e-10 times the surface's speed
// |ds/du| (a radius for an angle, about the face's size for a normalised B-spline
// parameter): under 1e-6 mm on a part up to a metre across.
constexpr int kDecimals = 9;

void AppendRow(std::string* out, size_t index, const SurfaceProjection& r) {
  char row[2 * 24 + 6 * (1 + kMaxFixedChars) + 1];  // built here, appended once
  char* p = std::to_chars(row, row + 24, index).ptr;
  *p++ = ',';
  p = std::to_chars(p, p + 24, r.face_id).ptr;
  if (!r.found()) {
    out->append(row, p).append(",,,,,,\n");
    return;
  }
  for (double value : {r.signed_distance_mm, r.foot.x(), r.foot.y(), r.foot.z(), r.uv.x(), r.uv.y()}) {
    *p++ = ',';
    p = WriteFixedTrimmed(p, value, kDecimals);
  }
  *p++ = '\n';
  out->append(row, p);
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
  cad_options.cache_dir = DefaultCadCacheDirectory();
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
  const auto t1 = std::chrono::steady_clock::now();
  Scan scan;
  ScanReadInfo scan_info;
  status = ReadScan(scan_path, scan_options, &scan, &scan_info);
  if (!status.ok()) return FailCommand(kName, status);
  const std::vector<size_t>& dropped = scan_info.dropped_indices;  // file rows without a point
  const auto t2 = std::chrono::steady_clock::now();

  const std::unique_ptr<CadProjector> projector = CadProjector::Build(model, ProjectionOptions(), &status);
  if (!projector) return FailCommand(kName, status);
  const auto t3 = std::chrono::steady_clock::now();
  AtomicFile file(out_path);
  if (!file.is_open()) return FailCommand(kName, Status::InvalidInput(out_path + ": cannot create the output file"));
  file.stream() << "index,face_id,signed_distance_mm,foot_x,foot_y,foot_z,u,v\n";

  // Row r is the file's point r: the scan's point r - (dropped rows before r), or a dropped
  // one, so the points of a range of rows are consecutive in the scan. The rows go in rounds
  // (WriteRowsInParallel): a round's points are projected (ProjectBatch: in Morton order),
  // its rows formatted in parallel blocks and written while the next round is projected.
  // Memory stays small and in cache (all results at once would be ~90 bytes of fresh pages
  // per point).
  const size_t rows = scan.size() + dropped.size();
  auto dropped_before = [&](size_t row) {
    return static_cast<size_t>(std::lower_bound(dropped.begin(), dropped.end(), row) - dropped.begin());
  };
  std::vector<Eigen::Vector3d> points;
  std::vector<SurfaceProjection> results;
  size_t on_face = 0, inexact = 0, first_point = 0;
  double max_abs = 0.0, project_seconds = 0.0;
  auto project = [&](size_t first, size_t last) {
    const auto start = std::chrono::steady_clock::now();
    first_point = first - dropped_before(first);
    points.assign(scan.points.begin() + static_cast<std::ptrdiff_t>(first_point),
                  scan.points.begin() + static_cast<std::ptrdiff_t>(last - dropped_before(last)));
    projector->ProjectBatch(points, limit_mm, &results);
    project_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const SurfaceProjection& r : results) {
      if (!r.found()) continue;
      ++on_face;
      inexact += !r.exact;
      max_abs = std::max(max_abs, std::abs(r.signed_distance_mm));
    }
  };
  auto format = [&](size_t first, size_t last, std::string* text) {
    size_t skipped = dropped_before(first);
    for (size_t r = first; r < last; ++r) {
      if (skipped < dropped.size() && dropped[skipped] == r) {
        AppendRow(text, r, SurfaceProjection());
        ++skipped;
      } else {
        AppendRow(text, r, results[r - skipped - first_point]);
      }
    }
  };
  status = WriteRowsInParallel(file.stream(), rows, ParallelRowsOptions(), project, format);
  if (!status.ok()) return FailCommand(kName, status);
  status = file.Commit();
  if (!status.ok()) return FailCommand(kName, status);
  const auto t4 = std::chrono::steady_clock::now();

  auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::cout << "deviation: " << rows << " points, " << on_face << " on " << model.faces.size() << " faces ("
            << inexact << " from the tessellation only";
  if (!dropped.empty()) std::cout << ", " << dropped.size() << " with NaN/Inf coordinates";
  std::cout << "), max |d| " << max_abs << " mm; read CAD " << seconds(t0, t1)
            << (cad_summary.from_cache ? " s (model cache), scan " : " s, scan ") << seconds(t1, t2)
            << " s, index " << seconds(t2, t3) << " s, project " << project_seconds << " s, write "
            << seconds(t3, t4) - project_seconds << " s -> " << out_path << "\n";
  return 0;
}

}  // namespace cadinspect
