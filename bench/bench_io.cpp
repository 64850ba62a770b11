// Scan file I/O speed: write and read a 5 M-point scan (xyz + normals) as binary
// PLY (float32 and float64), ascii PLY and XYZ. Figures are bytes of file per second.
// Run: build/bench/bench_io [--benchmark_filter=Read]; files go to $TMPDIR (default /tmp).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "acquisition/scan_io.h"
#include "common/rng.h"

namespace cadinspect {
namespace {

constexpr size_t kPoints = 5'000'000;

// A 5 M-point cloud as a laser scanner gives it: coordinates at 1 um resolution over a
// 300 mm part, unit normals at 1e-6, so ascii numbers are as long as a scanner writes them.
const Scan& BenchScan() {
  static const Scan scan = [] {
    Scan s;
    Rng rng(7);
    s.points.resize(kPoints);
    s.normals.resize(kPoints);
    for (size_t i = 0; i < kPoints; ++i) {
      for (int k = 0; k < 3; ++k) s.points[i][k] = std::round(rng.Uniform(-150.0, 150.0) * 1e3) / 1e3;
      const Eigen::Vector3d n = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
      for (int k = 0; k < 3; ++k) s.normals[i][k] = std::round(n[k] * 1e6) / 1e6;
    }
    return s;
  }();
  return scan;
}

std::string BenchPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cadinspect_bench_io_" + name)).string();
}

struct Case {
  const char* name;
  ScanFormat format;
  ScanWriteOptions options;
};
const Case kCases[] = {{"ply_binary_f32.ply", ScanFormat::kPlyBinary, {true, false}},
                       {"ply_binary_f64.ply", ScanFormat::kPlyBinary, {false, false}},
                       {"ply_ascii.ply", ScanFormat::kPlyAscii, {}},
                       {"points.xyz", ScanFormat::kXyz, {}}};

void BM_WriteScan(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  const Scan& scan = BenchScan();
  const std::string path = BenchPath(c.name);
  for (auto _ : state) {
    const Status s = WriteScan(path, scan, c.format, c.options);
    if (!s.ok()) state.SkipWithError(s.message().c_str());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * std::filesystem::file_size(path)));
  state.SetLabel(c.name);
}

void BM_ReadScan(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  const std::string path = BenchPath(c.name);
  if (!std::filesystem::exists(path) && !WriteScan(path, BenchScan(), c.format, c.options).ok()) {
    state.SkipWithError("cannot write the input file");
    return;
  }
  for (auto _ : state) {
    Scan scan;
    ScanReadInfo info;
    const Status s = ReadScan(path, ScanReadOptions(), &scan, &info);
    if (!s.ok() || scan.size() != kPoints) state.SkipWithError(s.message().c_str());
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * std::filesystem::file_size(path)));
  state.SetLabel(c.name);
}

BENCHMARK(BM_WriteScan)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_ReadScan)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace cadinspect
