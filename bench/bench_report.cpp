// PDF report speed: a 55-face part (50 top tiles + 5) with 1 M inspected points,
// A4, every face section. Target: <= 2 s on 2 cores. The PDF of the last run is left at
// $TMPDIR/cadinspect_bench_report.pdf for looking at.

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <filesystem>

#include "reports/pdf_report.h"
#include "tests/reports/synthetic_result.h"

namespace cadinspect {
namespace {

const testing::SyntheticPart& Part() {
  static const testing::SyntheticPart part = testing::MakeSyntheticPart(10, 5, 1000000);
  return part;
}

// CPU seconds of the whole process (all threads): on a loaded machine wall time says little,
// CPU time / 2 + the serial part bounds the time on two idle cores.
double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string OutputPath() { return (std::filesystem::temp_directory_path() / "cadinspect_bench_report.pdf").string(); }

void BM_RenderReportImages(benchmark::State& state) {
  const testing::SyntheticPart& part = Part();
  double cpu = 0.0;
  for (auto _ : state) {
    const double c0 = ProcessCpuSeconds();
    ReportImages images;
    const Status s = RenderReportImages(part.result, &part.model.mesh, ReportImageOptions(), &images);
    if (!s.ok()) state.SkipWithError(s.message().c_str());
    benchmark::DoNotOptimize(images.faces.size());
    cpu += ProcessCpuSeconds() - c0;
  }
  state.counters["cpu_s_all_threads"] = cpu / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RenderReportImages)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WritePdfReport(benchmark::State& state) {
  const testing::SyntheticPart& part = Part();
  PdfReportOptions options;
  options.creation_time_utc = 0;
  PdfReportSummary summary;
  double cpu = 0.0;
  for (auto _ : state) {
    const double c0 = ProcessCpuSeconds();
    summary = WritePdfReport(part.result, &part.model.mesh, options, OutputPath());
    cpu += ProcessCpuSeconds() - c0;
    if (!summary.ok()) state.SkipWithError(summary.message.c_str());
  }
  state.counters["cpu_s_all_threads"] = cpu / static_cast<double>(state.iterations());
  state.counters["pages"] = summary.pages;
  state.counters["faces"] = static_cast<double>(part.result.faces.size());
  state.counters["points"] = static_cast<double>(part.result.points.size());
  state.counters["render_s"] = summary.render_seconds;
  state.counters["pdf_s"] = summary.pdf_seconds;
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(OutputPath())) / 1e6;
}
BENCHMARK(BM_WritePdfReport)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cadinspect
