// Scan simulator speed: ~1 M simulated points on a 50-face model, target <= 3 s on
// 2 cores. The model is built from exact analytic faces (no OpenCASCADE): a 120 x 120 x 10 mm
// plate (6 planes) carrying 22 pins, each a cylinder (R 5, 15 mm high) capped by a hemisphere:
// 50 faces, planes, cylinders and spheres. One gantry view, 1000 points per profile, a profile
// every 0.18 mm, default error model with 30 % outliers (speckle + multipath), baseline
// occlusion on.

#include <benchmark/benchmark.h>

#include <numbers>

#include "acquisition/simulator.h"
#include "cad/analytic_faces.h"
#include "common/logging.h"

namespace cadinspect {
namespace {

constexpr double kPi = std::numbers::pi;

CadModel PinPlate() {
  CadModel m = MakeBoxModel(Eigen::Vector3d(120, 120, 10), 1);
  m.mesh = Mesh();
  int pins = 0;
  for (int i = 0; i < 5 && pins < 22; ++i) {
    for (int j = 0; j < 5 && pins < 22; ++j) {
      if ((i == 2 && j == 2) || (i == 0 && j == 4) || (i == 4 && j == 0)) continue;
      AnalyticFrame frame;
      frame.origin = Eigen::Vector3d(-44.0 + 22.0 * i, -44.0 + 22.0 * j, 5.0);
      AddFace(&m, MakeCylinderFace(frame, 5.0, {-kPi, kPi}, {0.0, 15.0}, true));
      frame.origin.z() += 15.0;
      AddFace(&m, MakeSphereFace(frame, 5.0, {-kPi, kPi}, {0.0, 0.5 * kPi}, true));
      ++pins;
    }
  }
  TessellateUntrimmedFaces(&m, 24);
  return m;
}

void BM_Simulate1MPoints(benchmark::State& state) {
  SetLogLevel(LogLevel::kWarning);
  const CadModel model = PinPlate();
  SimulationOptions options;
  options.sensor.points_per_profile = 1000;
  options.sensor.profile_step_mm = 0.18;
  options.sensor.table = false;
  options.sensor.outlier_fraction = 0.3;
  options.seed = 3;
  SimulationSummary summary;
  for (auto _ : state) {
    Scan scan;
    ScanTruth truth;
    summary = RunSimulation(options, model, &scan, &truth);
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.counters["faces"] = static_cast<double>(model.faces.size());
  state.counters["triangles"] = static_cast<double>(model.mesh.num_triangles());
  state.counters["rays"] = static_cast<double>(summary.rays);
  state.counters["points"] = static_cast<double>(summary.points);
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(summary.points) * state.iterations(),
                                                      benchmark::Counter::kIsRate);
  if (!summary.ok()) state.SkipWithError(summary.message.c_str());
}
BENCHMARK(BM_Simulate1MPoints)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace cadinspect
