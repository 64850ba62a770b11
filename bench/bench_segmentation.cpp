// Segmentation speed: 1 M registered points on a >= 50-face NURBS model, target
// <= 3 s on 2 cores for neighbourhood fits + exact projection + labelling; and the k-d tree
// build / 20-NN query rates of nanoflann (used) against FLANN (benchmark only).
//
//   cmake --build build --target bench_segmentation -j2
//   build/bench/bench_segmentation --benchmark_min_time=0.1

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "cad/analytic_faces.h"
#include "cad/projection.h"
#include "common/knn_index.h"
#include "common/rng.h"
#include "segmentation/labelling.h"

#ifdef CADINSPECT_HAVE_FLANN
// FLANN's GPU index is declared whenever FLANN_USE_CUDA is defined at all (even as 0).
#undef FLANN_USE_CUDA
#include <flann/flann.hpp>
#endif

namespace cadinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 140 x 140 mm plate (face 1) carrying 7 x 7 bosses, each a cylinder R = 6 mm, 8 mm high
// under a hemispherical cap: 99 exact NURBS faces.
const CadModel& BossPlate() {
  static const CadModel model = [] {
    CadModel m;
    m.format = "analytic";
    AddFace(&m, MakePlaneFace(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                              Eigen::Vector3d::UnitY(), {-70, 70}, {-70, 70}));
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) {
        AnalyticFrame f;
        f.origin = Eigen::Vector3d(-60.0 + 20.0 * i, -60.0 + 20.0 * j, 0.0);
        AddFace(&m, MakeCylinderFace(f, 6.0, {0.0, 2.0 * kPi}, {0.0, 8.0}, true));
        AnalyticFrame top = f;
        top.origin.z() = 8.0;
        AddFace(&m, MakeSphereFace(top, 6.0, {0.0, 2.0 * kPi}, {0.0, 0.5 * kPi}, true));
      }
    }
    TessellateUntrimmedFaces(&m, 32);
    return m;
  }();
  return model;
}

// n points: 90 % on the faces (area-uniform, sigma 0.025 mm along the normal), 10 % outliers.
std::vector<Eigen::Vector3d> Cloud(const CadModel& model, size_t n) {
  Rng rng(7);
  double area = 0.0;
  for (const Face& f : model.faces) area += f.area_mm2;
  std::vector<Eigen::Vector3d> points;
  points.reserve(n);
  const size_t surface = n * 9 / 10;
  for (const Face& f : model.faces) {
    const size_t count = static_cast<size_t>(surface * f.area_mm2 / area);
    const Eigen::AlignedBox2d& d = f.uv_domain;
    for (size_t k = 0; k < count; ++k) {
      const SurfaceDerivatives s = f.surface->Derivatives(rng.Uniform(d.min().x(), d.max().x()),
                                                          rng.Uniform(d.min().y(), d.max().y()), 1);
      const Eigen::Vector3d normal = f.OutwardSign() * s.su.cross(s.sv).normalized();
      if (normal.allFinite()) points.push_back(s.p + rng.Normal(0.0, 0.025) * normal);
    }
  }
  const Eigen::AlignedBox3d box = model.BoundingBox();
  while (points.size() < n) {
    points.emplace_back(rng.Uniform(box.min().x(), box.max().x()),
                        rng.Uniform(box.min().y(), box.max().y()),
                        rng.Uniform(box.min().z() - 2.0, box.max().z() + 2.0));
  }
  return points;
}

const std::vector<Eigen::Vector3d>& Million() {
  static const std::vector<Eigen::Vector3d> points = Cloud(BossPlate(), 1000000);
  return points;
}

// The same cloud thinned to every stride-th point (stride 10: 100 000 points, for profiling).
std::vector<Eigen::Vector3d> Thinned(size_t stride) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < Million().size(); i += stride) out.push_back(Million()[i]);
  return out;
}

// Arg: thinning stride of the 1 M cloud (1: the whole cloud, the target's figure).
void BM_Segmentation(benchmark::State& state) {
  const CadModel& model = BossPlate();
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  const std::vector<Eigen::Vector3d> points = Thinned(static_cast<size_t>(state.range(0)));
  SegmentationSummary summary;
  for (auto _ : state) {
    Labelling labelling;
    summary = RunSegmentation(SegmentationOptions(), *projector, points, &labelling);
    benchmark::DoNotOptimize(labelling.labels.data());
  }
  state.counters["faces"] = static_cast<double>(model.faces.size());
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["labelled_pct"] = 100.0 * summary.labelled / std::max(1, summary.points);
  state.counters["index_s"] = summary.index_seconds;
  state.counters["labelling_s"] = summary.labelling_seconds;
  state.counters["coverage_s"] = summary.coverage_seconds;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_Segmentation)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(2);

void BM_NanoflannBuild(benchmark::State& state) {
  const auto& points = Million();
  for (auto _ : state) {
    KnnIndex index(points);
    benchmark::DoNotOptimize(index.size());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_NanoflannBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

// 1 M 20-NN queries on one thread, at the cloud's own points (as segmentation asks them).
void BM_NanoflannKnn20(benchmark::State& state) {
  const auto& points = Million();
  const KnnIndex index(points);
  std::vector<uint32_t> ids;
  std::vector<float> d2;
  for (auto _ : state) {
    size_t sum = 0;
    for (const Eigen::Vector3d& p : points) sum += index.Nearest(p, 20, &ids, &d2);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_NanoflannKnn20)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef CADINSPECT_HAVE_FLANN
// FLANN's exact single k-d tree (the PCL default) over the same float cloud.
std::vector<float> Packed() {
  std::vector<float> data;
  for (const Eigen::Vector3d& p : Million()) {
    data.push_back(static_cast<float>(p.x()));
    data.push_back(static_cast<float>(p.y()));
    data.push_back(static_cast<float>(p.z()));
  }
  return data;
}

void BM_FlannBuild(benchmark::State& state) {
  std::vector<float> data = Packed();
  const flann::Matrix<float> dataset(data.data(), data.size() / 3, 3);
  for (auto _ : state) {
    flann::Index<flann::L2_Simple<float>> index(dataset, flann::KDTreeSingleIndexParams(10));
    index.buildIndex();
    benchmark::DoNotOptimize(index.size());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(dataset.rows));
}
BENCHMARK(BM_FlannBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FlannKnn20(benchmark::State& state) {
  std::vector<float> data = Packed();
  const flann::Matrix<float> dataset(data.data(), data.size() / 3, 3);
  flann::Index<flann::L2_Simple<float>> index(dataset, flann::KDTreeSingleIndexParams(10));
  index.buildIndex();
  std::vector<size_t> ids(20);
  std::vector<float> d2(20);
  flann::SearchParams params(-1);  // exact
  params.cores = 1;
  for (auto _ : state) {
    size_t sum = 0;
    for (size_t i = 0; i < dataset.rows; ++i) {
      flann::Matrix<float> query(&data[3 * i], 1, 3);
      flann::Matrix<size_t> out_ids(ids.data(), 1, 20);
      flann::Matrix<float> out_d2(d2.data(), 1, 20);
      sum += index.knnSearch(query, out_ids, out_d2, 20, params);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(dataset.rows));
}
BENCHMARK(BM_FlannKnn20)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

}  // namespace
}  // namespace cadinspect
