// The main of every Google Benchmark executable: the process memory tuning of the program
// (common/memory_tuning.h), so figures are those of `cadinspect`.
#include <benchmark/benchmark.h>

#include "common/memory_tuning.h"

int main(int argc, char** argv) {
  cadinspect::TuneProcessMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
