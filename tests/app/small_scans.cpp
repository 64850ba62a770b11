#include "tests/app/small_scans.h"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "acquisition/scan_io.h"
#include "acquisition/sensor_options.h"
#include "acquisition/simulator.h"
#include "cad/cad_reader.h"
#include "tests/testing/testing.h"

namespace cadinspect::testing {

std::vector<std::string> SimulateDemoScans(const std::string& dir, const std::string& prefix,
                                           const std::vector<DefectSpec>& defects, uint64_t first_seed) {
  static CadModel model;
  static bool read = false;
  std::vector<std::string> paths;
  if (!read) {
    CadReadSummary summary;
    const Status s = ReadCadModel(FixturePath("demo/demo_part.igs"), CadReadOptions(), &model, &summary);
    if (!s.ok()) return ADD_FAILURE() << s.ToString(), paths;
    read = true;
  }
  SimulationOptions options;
  if (Status s = LoadSensorOptions(FixturePath("demo/sensor.yaml"), &options.sensor); !s.ok()) {
    return ADD_FAILURE() << s.ToString(), paths;
  }
  // A quarter of the demo's samples: 1 mm along a profile, 3 mm between profiles.
  options.sensor.points_per_profile = 80;
  options.sensor.profile_step_mm = 3.0;
  // The demo's sensor-frame pose: registration has work.
  options.scan_from_cad = RigidTransform::FromTranslationEulerDeg({15, -10, 0}, {3, -2, 30});
  for (size_t k = 0; k < defects.size(); ++k) {
    options.defects = defects[k];
    options.seed = first_seed + k;
    Scan scan;
    ScanTruth truth;
    const SimulationSummary summary = RunSimulation(options, model, &scan, &truth);
    if (!summary.ok()) return ADD_FAILURE() << summary.message, paths;
    const std::string path = dir + "/" + prefix + std::to_string(k + 1) + ".ply";
    if (Status s = WriteScan(path, scan, ScanFormat::kPlyBinary); !s.ok()) return ADD_FAILURE() << s.ToString(), paths;
    paths.push_back(path);
  }
  return paths;
}

std::string CoarseScanTolerances() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("cadinspect_coarse_tolerances_" + std::to_string(getpid()) + ".yaml"))
                              .string();
    std::ofstream out(p);
    out << ReadFile(FixturePath("demo/tolerances.yaml"));
    for (int id = 12; id <= 15; ++id) out << "  - id: " << id << "\n    required: false\n";
    return p;
  }();
  return path;
}

std::string WriteDemoManifest(const std::string& path, const std::vector<std::string>& scans,
                              const std::vector<std::string>& extra_lines) {
  std::ofstream out(path);
  out << "serial,scan,cad,tolerances\n";
  for (const std::string& scan : scans) {
    out << std::filesystem::path(scan).stem().string() << "," << scan << "," << FixturePath("demo/demo_part.igs") << ","
        << CoarseScanTolerances() << "\n";
  }
  for (const std::string& line : extra_lines) out << line << "\n";
  return path;
}

DefectSpec FaceOffset(int face_id, double amount_mm) {
  DefectSpec spec;
  if (amount_mm != 0.0) {
    Defect d;
    d.face_id = face_id;
    d.type = DefectType::kOffset;
    d.amount_mm = amount_mm;
    spec.defects.push_back(d);
  }
  return spec;
}

}  // namespace cadinspect::testing
