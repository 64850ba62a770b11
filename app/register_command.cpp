// `cadinspect register`: registration of a scan to its CAD model: the scene stage (scene/)
// when the scan is a scene or a crop is given, then LMedS-ICP on the points it kept.
//
// Writes pose.json (registration/registration_json.h) and optionally the scan moved into the
// CAD frame with per-point "inlier", "residual_mm" and (when the scene stage set any point
// aside) "scene_reason" properties. Exit 0 for a reliable pose, 30 when a pose was found but
// is flagged unreliable or no pose explains the scene (termination no_pose_found, pose.json
// still written; a later verdict would be INCONCLUSIVE), 3 for unusable input (the
// scene stage removed every point: the message names the step; nothing written), 2 for usage, 4 internal/cancelled.

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

#include "acquisition/scan_io.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "inspect/inspection_files.h"
#include "cad/cad_reader.h"
#include "cad/model_cache.h"
#include "cad/closest_point.h"
#include "cad/projection.h"
#include "registration/registration.h"
#include "registration/registration_json.h"
#include "registration/scene_registration.h"
#include "app/scene_flags.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "register";

// The scan moved into the CAD frame, with the inlier mask and |distance| to the CAD, and the
// scene stage's reason per point (SceneReason's value) when it recorded any.
Scan AlignedScan(const Scan& scan, const RegistrationSummary& s, const CadProjector& projector,
                 const std::vector<SceneReason>& reasons) {
  Scan out = scan;
  out.normals.clear();
  out.sensor_origins.clear();
  for (auto& p : out.points) p = s.cad_from_scan * p;
  for (auto& n : scan.normals) out.normals.push_back(s.cad_from_scan.Rotate(n));
  std::vector<SurfaceProjection> proj;
  projector.ProjectBatch(out.points, std::numeric_limits<double>::infinity(), &proj);
  std::vector<double>& inlier = out.extra["inlier"];
  std::vector<double>& residual = out.extra["residual_mm"];
  for (size_t i = 0; i < out.points.size(); ++i) {
    inlier.push_back(i < s.inlier_mask.size() ? s.inlier_mask[i] : 0);
    residual.push_back(proj[i].found() ? proj[i].signed_distance_mm : std::nan(""));
  }
  if (!reasons.empty()) {
    std::vector<double>& reason = out.extra["scene_reason"];
    for (SceneReason r : reasons) reason.push_back(static_cast<double>(r));
  }
  return out;
}

}  // namespace

int RunRegisterCommand(const std::vector<std::string>& args) {
  CLI::App app("Register a scan to its CAD model (robust LMedS-ICP); writes pose.json. "
               "Exit 0 reliable pose, 30 pose flagged unreliable, 3 unusable input", kName);
  std::string cad_path, scan_path, out_path, aligned_path, units_text = "mm", initial_path, coarse_text = "auto";
  bool verbose = false, no_exact = false;
  SceneRegistrationOptions scene_options;
  RegistrationOptions& options = scene_options.registration;
  SceneFlags scene_flags;
  app.add_option("--cad", cad_path, "CAD model (IGES, STEP, STL, PLY, OBJ)")->required();
  app.add_option("--scan", scan_path, "scan (PLY, PCD, XYZ/ASC/CSV)")->required();
  app.add_option("--out", out_path, "pose JSON to write")->required();
  app.add_option("--aligned", aligned_path, "also write the scan in the CAD frame (.ply, .pcd, .xyz) with inlier and residual_mm");
  app.add_option("--units", units_text, "unit of the scan file's coordinates: mm, cm, m, in");
  app.add_option("--initial-pose", initial_path, "start from cad_from_scan of this pose JSON");
  app.add_option("--coarse", coarse_text, "coarse alignment from any pose: auto, always, never");
  app.add_option("--seed", options.seed, "seed of every random choice");
  app.add_option("--sample-size", options.lmeds.sample_size, "N_S, points per LMedS subsample");
  app.add_option("--trials", options.lmeds.num_trials, "N_T, LMedS subsamples");
  app.add_option_function<double>(
      "--tau",
      [&](double tau) { options.lmeds.icp.convergence_tolerance = options.inlier_icp.convergence_tolerance = tau; },
      "ICP stopping tolerance tau (d_{k-1} - d_k < tau sigma^2) of the LMedS and inlier ICPs");
  app.add_option_function<double>(
      "--inlier-factor",
      [&](double k) { options.lmeds.inlier_factor = options.refinement.inlier_factor = k; },
      "inliers: distance <= factor * robust scale s (LMedS stage and refinement)");
  app.add_option("--max-rms", options.reliability.max_rms_residual_mm, "inlier RMS above this (mm) flags residual_too_high");
  app.add_flag("--no-exact", no_exact, "refine on the tessellation instead of the exact NURBS");
  app.add_flag("-v,--verbose", verbose, "print the full registration report");
  AddSceneFlags(app, &scene_flags);
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  LengthUnit units;
  if (!FromString(units_text, &units)) return FailCommand(kName, Status::InvalidArgument("--units " + units_text + ": must be mm, cm, m or in"));
  if (!FromString(coarse_text, &options.coarse_alignment)) {
    return FailCommand(kName, Status::InvalidArgument("--coarse " + coarse_text + ": must be auto, always or never"));
  }
  options.use_exact_surface = !no_exact;
  if (Status st = ApplySceneFlags(scene_flags, &scene_options.scene); !st.ok()) return FailCommand(kName, st);
  std::string error;
  if (!options.Check(&error)) return FailCommand(kName, Status::InvalidArgument(error));
  ScanFormat aligned_format = ScanFormat::kPlyBinary;
  if (!aligned_path.empty() && !ScanFormatFromPath(aligned_path, &aligned_format)) {
    return FailCommand(kName, Status::InvalidArgument("--aligned " + aligned_path + ": extension must be .ply, .pcd, .xyz, .asc, .csv or .txt"));
  }
  RigidTransform initial;
  if (!initial_path.empty()) {
    if (Status st = ReadRegistrationJson(initial_path, &initial); !st.ok()) return FailCommand(kName, st);
  }

  TerminalProgress progress;
  CadReadOptions cad_options;
  cad_options.cache_dir = DefaultCadCacheDirectory();
  CadModel model;
  Scan scan;
  std::unique_ptr<CadProjector> projector;
  if (Status st = ReadModelAndScan(cad_path, cad_options, scan_path, units, ProjectionOptions{}, &model, &scan, &projector,
                                   &progress);
      !st.ok()) {
    return FailCommand(kName, st);
  }

  SceneData scene;
  const SceneRegistrationSummary result =
      RunSceneRegistration(scene_options, model, projector->index(), projector.get(), scan, &scene, &progress, initial);
  const RegistrationSummary& summary = result.registration;
  std::cout << (verbose ? summary.FullReport() + result.scene.FullReport() : result.BriefReport() + "\n");
  switch (summary.termination) {
    case RegistrationSummary::Termination::kBadInput: return FailCommand(kName, Status::InvalidInput(scan_path + ": " + summary.message));
    case RegistrationSummary::Termination::kCancelled: return FailCommand(kName, Status::Cancelled(summary.message));
    default: break;
  }
  if (!aligned_path.empty() && summary.ok()) {
    if (Status st = WriteScan(aligned_path, AlignedScan(scan, summary, *projector, scene.reasons), aligned_format); !st.ok()) {
      return FailCommand(kName, st);
    }
  }
  if (Status st = WriteRegistrationJson(out_path, result, scene.reasons); !st.ok()) return FailCommand(kName, st);
  std::cout << "wrote " << out_path << (aligned_path.empty() || !summary.ok() ? "" : ", " + aligned_path) << "\n";
  return summary.reliable() ? 0 : 30;
}

}  // namespace cadinspect
