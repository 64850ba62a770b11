// CSV writing speed: the number formatters of common/number_format.h against std::to_chars
// (the text they replace), and points.csv of a 1 M-point inspection (reports/result_files.h,
// WriteRowsInParallel), which `cadinspect inspect` writes after every run.
//   bench_result_files [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/number_format.h"
#include "common/rng.h"
#include "reports/result_files.h"
#include "tests/reports/synthetic_result.h"

namespace cadinspect {
namespace {

// CPU seconds of the whole process (all threads): on a loaded machine wall time says little.
double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// 100 k values of the magnitudes a CSV meets: coordinates (fixed) or curvatures/angles
// (general), both signs.
const std::vector<double>& Values(bool coordinates) {
  static const auto make = [](bool coords) {
    Rng rng(11);
    std::vector<double> v(100000);
    for (double& x : v)
      x = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * (coords ? rng.Uniform(0.0, 400.0) : std::pow(10.0, rng.Uniform(-6.0, 2.3)));
    return v;
  };
  static const std::vector<double> coords = make(true), others = make(false);
  return coordinates ? coords : others;
}

// Formats every value into one string per iteration; format(text, v) appends one.
template <class Format>
void FormatValues(benchmark::State& state, const std::vector<double>& values, Format format) {
  std::string text;
  for (auto _ : state) {
    text.clear();
    for (double v : values) format(&text, v);
    benchmark::DoNotOptimize(text.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * values.size()));
}

void AppendToChars(std::string* text, double v, std::chars_format format, int precision) {
  char buffer[64];
  text->append(buffer, std::to_chars(buffer, buffer + sizeof(buffer), v, format, precision).ptr);
}

// Arg 0: std::to_chars, 1: AppendFixed. 9 decimals (dev.csv) / 6 (points.csv).
template <int kDecimals>
void BM_FixedDecimals(benchmark::State& state) {
  const bool ours = state.range(0) == 1;
  FormatValues(state, Values(true), [ours](std::string* text, double v) {
    ours ? AppendFixed(text, v, kDecimals) : AppendToChars(text, v, std::chars_format::fixed, kDecimals);
  });
}
BENCHMARK(BM_FixedDecimals<9>)->Arg(0)->Arg(1);
BENCHMARK(BM_FixedDecimals<6>)->Arg(0)->Arg(1);

// Arg 0: std::to_chars(general, 9), 1: AppendGeneral (the same text).
void BM_GeneralNineDigits(benchmark::State& state) {
  const bool ours = state.range(0) == 1;
  FormatValues(state, Values(false), [ours](std::string* text, double v) {
    ours ? AppendGeneral(text, v, 9) : AppendToChars(text, v, std::chars_format::general, 9);
  });
}
BENCHMARK(BM_GeneralNineDigits)->Arg(0)->Arg(1);

// points.csv alone (no result.json / faces.csv) of a synthetic 1 M-point, 55-face result.
void BM_WritePointsCsv(benchmark::State& state) {
  static const testing::SyntheticPart part = testing::MakeSyntheticPart(10, 5, 1000000);
  const std::string dir = (std::filesystem::temp_directory_path() / "cadinspect_bench_result_files").string();
  ResultFileOptions options;
  options.write_json = false;
  options.write_faces_csv = false;
  options.write_qif = false;
  double cpu = 0.0;
  for (auto _ : state) {
    const double c0 = ProcessCpuSeconds();
    const Status s = WriteResultFiles(dir, part.result, options);
    cpu += ProcessCpuSeconds() - c0;
    if (!s.ok()) state.SkipWithError(s.message().c_str());
  }
  state.counters["cpu_s_all_threads"] = cpu / static_cast<double>(state.iterations());
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(dir + "/" + kPointsCsvName)) / 1e6;
  state.counters["points"] = static_cast<double>(part.result.points.size());
}
BENCHMARK(BM_WritePointsCsv)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cadinspect
