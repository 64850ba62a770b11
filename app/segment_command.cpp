// `cadinspect segment`: label every scan point with its CAD face ("Visual system for fast and
// automated inspection of 3D parts" §5, docs/references.md) and write labels.csv. The pose comes
// from `cadinspect register` (--pose pose.json), from a registration run here (--register), or the
// scan is already in the CAD frame (--aligned).
//
// Exit 0 on success, 2 usage or bad options, 3 unreadable input or a pose that does not fit
// (segmentation refuses, pointing at registration), 4 internal error or cancelled.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "acquisition/scan.h"
#include "acquisition/scan_io.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "inspect/inspection_files.h"
#include "cad/cad_reader.h"
#include "cad/model_cache.h"
#include "cad/projection.h"
#include "common/atomic_file.h"
#include "registration/registration.h"
#include "registration/registration_json.h"
#include "segmentation/labelling.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "segment";

// "%.6f" (1 nm) or "nan": deterministic text.
void Number(double v, std::string* out) {
  char buffer[32];
  if (std::isfinite(v)) {
    std::snprintf(buffer, sizeof(buffer), "%.6f", v == 0.0 ? 0.0 : v);
  } else {
    std::snprintf(buffer, sizeof(buffer), "nan");
  }
  out->append(buffer);
}

// labels.csv: one row per input scan point, the "Rap Geom Locale" record.
Status WriteLabelsCsv(const std::string& path, const Labelling& labelling) {
  AtomicFile file(path);
  if (!file.is_open()) return Status::InvalidInput(path + ": cannot create " + file.temp_path());
  file.stream() << "index,face_id,reason,signed_distance_mm,nearest_face_id,u,v,foot_x_mm,"
                   "foot_y_mm,foot_z_mm,angle_deg,point_gaussian_curvature,point_mean_curvature,"
                   "surface_gaussian_curvature,surface_mean_curvature,fit_rms_mm,"
                   "point_residual_mm,neighbours_used,fit_status\n";
  std::string text;
  for (size_t i = 0; i < labelling.labels.size(); ++i) {
    const PointLabel& l = labelling.labels[i];
    text += std::to_string(i) + "," + std::to_string(l.face_id) + "," + ToString(l.reason) + ",";
    for (double v : {l.signed_distance_mm}) Number(v, &text);
    text += "," + std::to_string(l.nearest_face_id);
    for (double v : {l.uv.x(), l.uv.y(), l.foot.x(), l.foot.y(), l.foot.z(), l.angle_deg,
                     l.point_gaussian_curvature, l.point_mean_curvature,
                     l.surface_gaussian_curvature, l.surface_mean_curvature, l.fit_rms_mm,
                     l.point_residual_mm}) {
      text += ",";
      Number(v, &text);
    }
    text += "," + std::to_string(l.neighbours_used) + "," + ToString(l.fit_status) + "\n";
    if (text.size() > (1 << 20)) {
      file.stream() << text;
      text.clear();
    }
  }
  file.stream() << text;
  return file.Commit();
}

}  // namespace

int RunSegmentCommand(const std::vector<std::string>& args) {
  CLI::App app("Label every scan point with its CAD face by distance and normal/curvature "
               "agreement; writes labels.csv", kName);
  std::string cad_path, scan_path, pose_path, out_path, units_text = "mm";
  bool run_registration = false, aligned = false, verbose = false;
  SegmentationOptions o;
  app.add_option("--cad", cad_path, "CAD model (IGES, STEP, STL, PLY, OBJ)")->required();
  app.add_option("--scan", scan_path, "scan (PLY, PCD, XYZ/ASC/CSV)")->required();
  app.add_option("--pose", pose_path, "pose.json of `cadinspect register` (cad_from_scan)");
  app.add_flag("--register", run_registration, "register the scan here (LMedS-ICP, default options)");
  app.add_flag("--aligned", aligned, "the scan is already in the CAD frame");
  app.add_option("--out", out_path, "labels CSV to write")->required();
  app.add_option("--units", units_text, "unit of the scan file's coordinates: mm, cm, m, in");
  app.add_option("--neighbours", o.neighbours, "k nearest neighbours of the local quadric fit");
  app.add_option("--radius", o.neighbourhood_radius_mm, "neighbourhood radius, mm (0: k nearest)");
  app.add_option("--window", o.grid_window, "N of the N x N window on organised scans");
  app.add_option("--sigma", o.local_fit.sensor_sigma_mm, "sensor noise (1 sigma), mm");
  app.add_option("--outlier-distance", o.outlier_distance_mm, "farther from every face: OUTLIER, mm");
  app.add_option("--max-angle", o.max_angle_deg, "alpha_tol: normal angle tolerance, degrees");
  app.add_option("--k-tol", o.gaussian_curvature_tolerance_per_mm2, "K_tol, 1/mm^2");
  app.add_option("--h-tol", o.mean_curvature_tolerance_per_mm, "H_tol, 1/mm");
  app.add_option("--ambiguity", o.ambiguity_margin_mm, "two faces nearer than this to each other: AMBIGUOUS, mm");
  app.add_option("--max-median", o.max_median_distance_mm, "refuse when the median distance exceeds this, mm");
  app.add_option("--coverage-cell", o.coverage_cell_mm, "coverage cell size, mm");
  app.add_flag("-v,--verbose", verbose, "print the per-face table");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  if ((pose_path.empty() ? 0 : 1) + (run_registration ? 1 : 0) + (aligned ? 1 : 0) != 1) {
    return FailCommand(kName, Status::InvalidArgument("give exactly one of --pose pose.json, --register, --aligned"));
  }
  LengthUnit units;
  if (!FromString(units_text, &units)) return FailCommand(kName, Status::InvalidArgument("--units " + units_text + ": must be mm, cm, m or in"));
  std::string error;
  if (!o.Check(&error)) return FailCommand(kName, Status::InvalidArgument(error));
  RigidTransform cad_from_scan;
  if (!pose_path.empty()) {
    if (Status st = ReadRegistrationJson(pose_path, &cad_from_scan); !st.ok()) return FailCommand(kName, st);
  }

  TerminalProgress progress;
  CadReadOptions cad_options;
  cad_options.cache_dir = DefaultCadCacheDirectory();
  CadModel model;
  Scan scan;
  std::unique_ptr<CadProjector> projector;
  if (Status st = ReadModelAndScan(cad_path, cad_options, scan_path, units, o.projection, &model, &scan, &projector,
                                   &progress);
      !st.ok()) {
    return FailCommand(kName, st);
  }
  if (run_registration) {
    const RegistrationSummary reg = RunRegistration(RegistrationOptions(), model, projector->index(),
                                                    projector.get(), scan, &progress);
    std::cout << reg.BriefReport() << "\n";
    if (!reg.ok()) return FailCommand(kName, Status::InvalidInput(scan_path + ": registration found no pose: " + reg.message));
    cad_from_scan = reg.cad_from_scan;
  }

  Labelling labelling;
  const SegmentationSummary summary =
      RunSegmentation(o, *projector, TransformScan(scan, cad_from_scan), &labelling, &progress);
  std::cout << (verbose ? summary.FullReport() : summary.BriefReport() + "\n");
  using T = SegmentationSummary::Termination;
  switch (summary.termination) {
    case T::kSuccess: break;
    case T::kInvalidOptions: return FailCommand(kName, Status::InvalidArgument(summary.message));
    case T::kPoseMismatch: return FailCommand(kName, Status::InvalidInput(scan_path + ": " + summary.message));
    case T::kCancelled: return FailCommand(kName, Status::Cancelled(summary.message));
    case T::kNotRun: return FailCommand(kName, Status::Internal("segmentation did not run"));
  }
  if (Status st = WriteLabelsCsv(out_path, labelling); !st.ok()) return FailCommand(kName, st);
  std::cout << "wrote " << out_path << "\n";
  return 0;
}

}  // namespace cadinspect
