// Registration speed and accuracy: 1 M points, 30 % clutter outliers, a start
// 10 deg / 5 mm off the truth, on the demo part (fixtures/demo/demo_part.igs). Ours (LMedS-ICP
// on the tessellation, exact-NURBS point-to-plane refinement, coarse stage off and on) side by
// side with Open3D's point-to-plane ICP with a Tukey kernel on the same scan (target: 1 M
// points sampled on the exact CAD with normals, coarse-to-fine correspondence distances).
//
// Scan: points area-sampled on the tessellation, projected onto the exact NURBS, moved by
// N(0, 0.025 mm) along the normal; clutter as in the tests (fixture plate, an object beside
// the part, uniform). Every run reports rotation_deg / translation_mm errors at the part
// centre as counters.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include "cad/cad_reader.h"
#include "cad/closest_point.h"
#include "cad/projection.h"
#include "common/logging.h"
#include "registration/registration.h"
#include "registration/surface_model.h"
#include "tests/registration/analytic_part.h"

#ifdef CADINSPECT_HAVE_OPEN3D
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/RobustKernel.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#endif

namespace cadinspect {
namespace {

constexpr size_t kPoints = 1000000;
constexpr double kOutlierFraction = 0.3;
constexpr double kSigmaMm = 0.025;

struct Data {
  CadModel model;
  std::unique_ptr<CadProjector> projector;
  Scan scan;
  RigidTransform truth_cad_from_scan;
  RigidTransform start;
  Eigen::Vector3d centre_in_scan;
  std::vector<Eigen::Vector3d> cad_points, cad_normals;  // Open3D target
};

Data* Load() {
  static Data* data = [] {
    auto* d = new Data;
    CadReadSummary rs;
    Status st = ReadCadModel(CADINSPECT_FIXTURE_DIR "/demo/demo_part.igs", CadReadOptions(), &d->model, &rs);
    if (!st.ok()) {
      std::cerr << st.ToString() << "\n";
      std::exit(1);
    }
    d->projector = CadProjector::Build(d->model, ProjectionOptions{}, &st);
    Rng rng(5);
    const Scan cad = testing::SampleExactScan(*d->projector, static_cast<size_t>(kPoints * (1.0 - kOutlierFraction)),
                                              kSigmaMm, kOutlierFraction, &rng, kPoints, &d->cad_points,
                                              &d->cad_normals);
    const RigidTransform scan_from_cad = RigidTransform::FromTranslationEulerDeg({250, -40, 180}, {15, -20, 70});
    for (const auto& p : cad.points) d->scan.points.push_back(scan_from_cad * p);
    d->truth_cad_from_scan = scan_from_cad.Inverse();
    d->centre_in_scan = scan_from_cad * d->model.BoundingBox().center();
    d->start = testing::RandomPerturbation(10.0, 5.0, &rng) * d->truth_cad_from_scan;
    return d;
  }();
  return data;
}

void Report(benchmark::State& state, const Data& d, const RigidTransform& pose) {
  const PoseError e = ComparePoses(pose, d.truth_cad_from_scan, d.centre_in_scan);
  state.counters["rotation_deg"] = e.rotation_deg;
  state.counters["translation_mm"] = e.translation_mm;
}

void BM_Ours(benchmark::State& state, CoarseAlignmentMode mode) {
  SetLogLevel(LogLevel::kWarning);
  Data& d = *Load();
  RegistrationOptions options;
  options.coarse_alignment = mode;
  RegistrationSummary s;
  for (auto _ : state) {
    s = RunRegistration(options, d.model, d.projector->index(), d.projector.get(), d.scan, nullptr, d.start);
  }
  Report(state, d, s.cad_from_scan);
  state.counters["reliable"] = s.reliable();
  state.counters["inlier_fraction"] = s.inlier_fraction;
  state.counters["sigma_rot_deg"] = s.rotation_sigma_deg;
  state.counters["sigma_trans_mm"] = s.translation_sigma_mm;
  state.counters["lmeds_s"] = s.lmeds_seconds;
  state.counters["refine_s"] = s.refine_seconds;
  state.counters["coarse_s"] = s.coarse_seconds;
  state.counters["finish_s"] = s.finish_seconds;
}
BENCHMARK_CAPTURE(BM_Ours, lmeds_icp_coarse_never, CoarseAlignmentMode::kNever)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Ours, lmeds_icp_coarse_auto, CoarseAlignmentMode::kAuto)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

#ifdef CADINSPECT_HAVE_OPEN3D
// Open3D point-to-plane with a Tukey kernel; the correspondence distance and the kernel width
// shrink 10 -> 1 -> 0.1 mm (30 iterations each), its usual coarse-to-fine use from a 10 deg start.
void BM_Open3dTukey(benchmark::State& state) {
  using namespace open3d::pipelines::registration;
  Data& d = *Load();
  open3d::geometry::PointCloud source, target;
  source.points_ = d.scan.points;
  target.points_ = d.cad_points;
  target.normals_ = d.cad_normals;
  Eigen::Matrix4d pose = d.start.Matrix();
  for (auto _ : state) {
    pose = d.start.Matrix();
    for (double dist : {10.0, 1.0, 0.1}) {
      const auto kernel = std::make_shared<TukeyLoss>(dist);
      const RegistrationResult r = RegistrationICP(source, target, dist, pose,
                                                   TransformationEstimationPointToPlane(kernel),
                                                   ICPConvergenceCriteria(1e-9, 1e-9, 30));
      pose = r.transformation_;
    }
  }
  Report(state, d, RigidTransform::FromMatrix(pose));
}
BENCHMARK(BM_Open3dTukey)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
#endif

}  // namespace
}  // namespace cadinspect
