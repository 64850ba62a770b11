// `cadinspect simulate`: a virtual laser scan of a CAD model with known truth.
//
// Writes the scan (sensor frame; format from the --out extension, binary PLY for .ply) and
// truth.json + its companion CSV (acquisition/truth_io.h). Nothing is written unless every
// input is valid and the simulation succeeded; the scan goes to a temporary name first.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "acquisition/scan_io.h"
#include "acquisition/simulator.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "cad/cad_reader.h"
#include "cad/model_cache.h"
#include "common/atomic_file.h"
#include "common/file_read.h"
#include "common/text_parse.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "simulate";

// "random" or six comma-separated numbers x,y,z (mm), rx,ry,rz (degrees, R = Rz Ry Rx).
bool ParsePose(const std::string& text, SimulationOptions* options, std::string* error) {
  if (text == "random") {
    options->pose_mode = PoseMode::kRandom;
    return true;
  }
  double v[6];
  std::stringstream in(text);
  std::string token;
  int n = 0;
  while (std::getline(in, token, ',')) {
    if (n == 6 || !ParseDoubleToken(Trim(token), &v[n]) || !std::isfinite(v[n])) {
      *error = "--pose '" + text + "': must be 'random' or x,y,z,rx,ry,rz (mm, degrees)";
      return false;
    }
    ++n;
  }
  if (n != 6) {
    *error = "--pose '" + text + "': must be 'random' or x,y,z,rx,ry,rz (mm, degrees)";
    return false;
  }
  options->pose_mode = PoseMode::kGiven;
  options->scan_from_cad = RigidTransform::FromTranslationEulerDeg({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
  return true;
}

}  // namespace

int RunSimulateCommand(const std::vector<std::string>& args) {
  CLI::App app("Simulate a laser scan of a CAD model, with ground truth (sensor frame scan, "
               "truth.json + truth CSV)", kName);
  std::string cad_path, sensor_path, defects_path, pose_text = "0,0,0,0,0,0", out_path, truth_path;
  uint64_t seed = 1;
  double outlier_fraction = -1.0, chord_mm = 0.0;
  double options_tilt_deg = SimulationOptions().random_max_tilt_deg, options_shift_mm = SimulationOptions().random_max_shift_mm;
  bool float32 = false, origins = false, verbose = false;
  app.add_option("--cad", cad_path, "CAD model to scan (IGES, STEP, STL, PLY, OBJ)")->required();
  app.add_option("--sensor", sensor_path, "sensor, motion, error model and fixture (YAML); defaults when absent");
  app.add_option("--defects", defects_path, "defects to inject (YAML)");
  app.add_option("--pose", pose_text, "part pose in the sensor frame: random or x,y,z,rx,ry,rz (mm, deg)");
  app.add_option("--seed", seed, "seed of every random choice (same seed: identical files)");
  app.add_option("--outlier-fraction", outlier_fraction, "override the sensor's outlier_fraction, in [0, 0.8]");
  app.add_option("--chord-tolerance", chord_mm, "tessellation chord tolerance, mm (0: automatic)");
  app.add_option("--out", out_path, "scan file to write (.ply binary, .pcd, .xyz)")->required();
  app.add_option("--truth", truth_path, "truth JSON to write; its CSV goes next to it (.csv)")->required();
  app.add_flag("--float32", float32, "binary coordinates as float32 instead of float64");
  app.add_flag("--sensor-origins", origins, "also write each point's laser origin (sx, sy, sz)");
  app.add_flag("--verbose", verbose, "print the full simulation report");
  app.add_option("--random-tilt", options_tilt_deg, "--pose random: largest tilt of the part from upright, degrees (180: any orientation)");
  app.add_option("--random-shift", options_shift_mm, "--pose random: largest shift of the part in x and y, mm");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  SimulationOptions options;
  options.seed = seed;
  options.keep_sensor_origins = origins;
  options.random_max_tilt_deg = options_tilt_deg;
  options.random_max_shift_mm = options_shift_mm;
  std::string error;
  if (!ParsePose(pose_text, &options, &error)) return FailCommand(kName, Status::InvalidArgument(error));
  ScanFormat format;
  if (!ScanFormatFromPath(out_path, &format)) {
    return FailCommand(kName, Status::InvalidArgument("--out " + out_path + ": extension must be .ply, .pcd, .xyz, .asc, .csv or .txt"));
  }
  if (LowerExtension(truth_path) != "json") return FailCommand(kName, Status::InvalidArgument("--truth " + truth_path + ": must end in .json"));
  if (!sensor_path.empty()) {
    const Status st = LoadSensorOptions(sensor_path, &options.sensor);
    if (!st.ok()) return FailCommand(kName, st);
  }
  if (outlier_fraction >= 0.0 || app.count("--outlier-fraction") > 0) {
    if (!(outlier_fraction >= 0.0 && outlier_fraction <= 0.8)) {
      return FailCommand(kName, Status::InvalidArgument("--outlier-fraction " + std::to_string(outlier_fraction) + ": must be in [0, 0.8]"));
    }
    options.sensor.outlier_fraction = outlier_fraction;
  }
  if (!defects_path.empty()) {
    const Status st = LoadDefectSpec(defects_path, &options.defects);
    if (!st.ok()) return FailCommand(kName, st);
  }
  if (!options.Check(&error)) return FailCommand(kName, Status::InvalidArgument(error));

  TerminalProgress progress;
  CadReadOptions read_options;
  read_options.cache_dir = DefaultCadCacheDirectory();
  read_options.chord_tolerance_mm = chord_mm;
  if (!read_options.Check(&error)) return FailCommand(kName, Status::InvalidArgument("--chord-tolerance: " + error));
  CadModel model;
  CadReadSummary read_summary;
  Status st = ReadCadModel(cad_path, read_options, &model, &read_summary, &progress);
  if (!st.ok()) return FailCommand(kName, st);
  // The other models of the scene, relative paths from the sensor file's folder.
  for (const SceneObject& object : options.sensor.objects) {
    std::filesystem::path path(object.path);
    if (path.is_relative() && !sensor_path.empty()) path = std::filesystem::path(sensor_path).parent_path() / path;
    CadModel other;
    CadReadSummary other_summary;
    CadReadOptions other_options = read_options;
    other_options.chord_tolerance_mm = 0.0;
    st = ReadCadModel(path.string(), other_options, &other, &other_summary, &progress);
    if (!st.ok()) return FailCommand(kName, Status::InvalidInput(sensor_path + ": objects: " + st.message()));
    options.object_meshes.push_back(std::make_shared<const Mesh>(std::move(other.mesh)));
  }

  Scan scan;
  ScanTruth truth;
  const SimulationSummary summary = RunSimulation(options, model, &scan, &truth, &progress);
  switch (summary.termination) {
    case SimulationSummary::Termination::kSuccess: break;
    case SimulationSummary::Termination::kCancelled: return FailCommand(kName, Status::Cancelled(summary.message));
    case SimulationSummary::Termination::kInvalidInput:  // a defect that does not fit the model
      return FailCommand(kName, Status::InvalidInput((defects_path.empty() ? cad_path : defects_path) + ": " + summary.message));
    default:  // too much work, or no point: the sensor's keys (or the pose) decide both
      return FailCommand(kName, Status::InvalidInput((sensor_path.empty() ? std::string("the default sensor") : sensor_path) +
                                                     " on " + cad_path + ": " + summary.message));
  }
  truth.cad_path = cad_path;

  // Scan to a temporary name, truth (atomic), then the scan under its name.
  ScanWriteOptions write_options;
  write_options.single_precision = float32;
  const std::string scan_temp = TemporaryNameFor(out_path);
  st = WriteScan(scan_temp, scan, format, write_options);
  if (st.ok()) st = WriteScanTruth(truth_path, truth);
  if (st.ok()) {
    st = CommitTemporary(scan_temp, out_path);
    if (!st.ok()) {
      std::remove(truth_path.c_str());
      std::remove(TruthCsvPathFor(truth_path).c_str());
    }
  }
  if (!st.ok()) {
    std::remove(scan_temp.c_str());
    return FailCommand(kName, st);
  }
  std::cout << (verbose ? summary.FullReport() : summary.BriefReport() + "\n");
  std::cout << "wrote " << out_path << ", " << truth_path << ", " << TruthCsvPathFor(truth_path) << "\n";
  return 0;
}

}  // namespace cadinspect
