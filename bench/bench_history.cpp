// The history database's two speed goals: storing one inspection of a 664-face part (NIST
// CTC-02's face count) in one transaction, and SPC of one face over 1 000 stored parts
// (`cadinspect spc`: the query, the statistics and rules, the PNG/PDF/CSV outputs).
//   bench_history [--benchmark_filter=...]
// SQLite in $TMPDIR always; PostgreSQL too when CADINSPECT_BENCH_POSTGRES names a database
// URL (postgresql://user@host:port/db; the benchmark creates and drops its tables' rows).

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "history/history_store.h"
#include "history/spc.h"
#include "history/spc_charts.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;

InspectionRecord Record(const std::string& serial, int faces, double shift_mm) {
  InspectionRecord r;
  r.serial = serial;
  r.scan_sha256 = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
  r.cad_sha256 = r.tolerance_sha256 = r.scan_sha256;
  r.cad_path = "nist_ctc_02_asme1_rc.stp";
  r.scan_path = serial + ".ply";
  r.tolerance_path = "tolerances.yaml";
  r.date_utc = "2026-12-12T09:00:00Z";
  r.program_version = "0.1.0";
  r.verdict = "PASS";
  r.scan_points = 1000000;
  r.result_dir = "results/" + serial;
  for (int id = 1; id <= faces; ++id) {
    FaceRecord f;
    f.face_id = id;
    f.name = "face " + std::to_string(id);
    f.type = "plane";
    f.verdict = "PASS";
    f.inspected = true;
    f.points = f.non_outliers = 1500;
    f.mean_mm = shift_mm + 1e-4 * (id % 7);
    f.sigma_mm = 0.025;
    f.min_mm = -0.09, f.max_mm = 0.09, f.median_mm = f.mean_mm, f.rms_mm = 0.025;
    f.p1_mm = -0.06, f.p99_mm = 0.06, f.percent_in_band = 100, f.coverage = 0.9;
    f.lower_mm = -0.1, f.upper_mm = 0.1, f.form_error_mm = 0.2;
    r.faces.push_back(f);
  }
  return r;
}

std::unique_ptr<HistoryStore> Open(const std::string& location) {
  std::unique_ptr<HistoryStore> store;
  const Status s = HistoryStore::Open(location, {}, &store);
  if (!s.ok()) return nullptr;
  return store;
}

std::string SqlitePath(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cadinspect_bench_" + name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(p.string() + suffix);
  return p.string();
}

void StoreInspection(benchmark::State& state, const std::string& location) {
  auto store = Open(location);
  if (!store) return state.SkipWithError(("cannot open " + location).c_str());
  const InspectionRecord base = Record("bench", 664, 0.0);
  int k = 0;
  for (auto _ : state) {
    InspectionRecord r = base;
    r.serial = "bench-" + std::to_string(k++);
    if (!store->Store(r).ok()) return state.SkipWithError("store failed");
  }
  state.counters["faces"] = 664;
}

void BM_Store664FacesSqlite(benchmark::State& state) { StoreInspection(state, SqlitePath("store")); }
BENCHMARK(BM_Store664FacesSqlite)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Store664FacesPostgres(benchmark::State& state) {
  const char* url = std::getenv("CADINSPECT_BENCH_POSTGRES");
  if (!url) return state.SkipWithError("CADINSPECT_BENCH_POSTGRES is not set");
  StoreInspection(state, url);
}
BENCHMARK(BM_Store664FacesPostgres)->Unit(benchmark::kMillisecond)->UseRealTime();

// SPC of face 12 over 1 000 parts of 664 faces each (the database is filled once).
void BM_Spc1000Parts(benchmark::State& state) {
  const std::string path = SqlitePath("spc");
  auto store = Open(path);
  if (!store) return state.SkipWithError("cannot open the database");
  for (int k = 0; k < 1000; ++k) {
    if (!store->Store(Record("p" + std::to_string(k), 664, 1e-3 * std::sin(0.1 * k))).ok()) {
      return state.SkipWithError("filling failed");
    }
  }
  const std::string out = (fs::temp_directory_path() / "cadinspect_bench_spc").string();
  fs::create_directories(out);
  for (auto _ : state) {
    std::vector<SeriesPoint> points;
    if (!store->FaceSeries(12, "mean_mm", 0, &points).ok() || points.size() != 1000) {
      return state.SkipWithError("query failed");
    }
    std::vector<double> values;
    for (const SeriesPoint& p : points) values.push_back(p.value);
    const SpcSummary summary = RunSpc(SpcOptions(), values, points.back().lower_mm, points.back().upper_mm);
    SpcChartInfo info{"face:12 mean_mm", "mm", path};
    if (!WriteSpcOutputs(out + "/face12_mean_mm", summary, points, info, 0).ok()) return state.SkipWithError("outputs");
  }
}
BENCHMARK(BM_Spc1000Parts)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace
}  // namespace cadinspect
