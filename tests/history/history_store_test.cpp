// The history store on both engines: SQLite (a file) and PostgreSQL (a real server started
// for this test, tests/testing/servers.h). Round trip, idempotent re-store, series order,
// concurrent writers losing no row.
#include "history/history_store.h"

#include <atomic>
#include <cmath>
#include <thread>

#include "tests/testing/servers.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

enum class Engine { kSqlite, kPostgres };

testing::PostgresServer& Server() {
  static testing::PostgresServer server;
  return server;
}

InspectionRecord MakeRecord(const std::string& serial, const std::string& scan_digest, double mean_mm, int faces) {
  InspectionRecord r;
  r.serial = serial;
  r.scan_sha256 = scan_digest;
  r.cad_sha256 = "cad";
  r.tolerance_sha256 = "tol";
  r.cad_path = "part.igs";
  r.scan_path = serial + ".ply";
  r.tolerance_path = "tol.yaml";
  r.spec_name = "spec, \"rev\" A\ttab";  // text that needs quoting in COPY and SQL
  r.date_utc = "2026-01-01T00:00:00Z";
  r.program_version = "0.1.0";
  r.verdict = "PASS";
  r.registration_reliable = true;
  for (int i = 0; i < 16; ++i) r.cad_from_scan[static_cast<size_t>(i)] = i % 5 == 0 ? 1.0 : 0.0;
  r.inlier_fraction = 0.98;
  r.rms_residual_mm = 0.021;
  r.scan_points = 60000;
  r.result_dir = "out/" + serial;
  for (int id = 1; id <= faces; ++id) {
    FaceRecord f;
    f.face_id = id;
    f.name = id == 2 ? "boss\\top\nline" : "";
    f.type = "plane";
    f.verdict = "PASS";
    f.inspected = id != 3;
    f.points = 100 * id;
    f.non_outliers = 99 * id;
    f.mean_mm = mean_mm + 0.001 * id;
    f.sigma_mm = id == 3 ? FaceRecord::kNaN : 0.025;  // not inspected: no value
    f.lower_mm = -0.15;
    f.upper_mm = 0.15;
    r.faces.push_back(f);
  }
  return r;
}

class HistoryStoreTest : public ::testing::TestWithParam<Engine> {
 protected:
  // A fresh database of the engine under test.
  std::string NewLocation() {
    if (GetParam() == Engine::kSqlite) return testing::MakeTempDir() + "/history" + std::to_string(counter_++) + ".sqlite";
    std::string url, why;
    const std::string name = "h" + std::to_string(getpid()) + "_" + std::to_string(counter_++);
    EXPECT_TRUE(Server().CreateDatabase(name, &url, &why)) << why;
    return url;
  }
  void SetUp() override {
    if (GetParam() == Engine::kPostgres) CADINSPECT_START_OR_SKIP(Server());
  }
  static inline int counter_ = 0;  // database names unique across the tests of this process
};

TEST_P(HistoryStoreTest, StoresAndListsOneTransactionPerInspection) {
  std::unique_ptr<HistoryStore> store;
  const std::string location = NewLocation();
  ASSERT_TRUE(HistoryStore::Open(location, {}, &store).ok());
  EXPECT_EQ(store->schema_version(), 1);
  StoreOutcome outcome;
  ASSERT_TRUE(store->Store(MakeRecord("SN1", "scan-a", 0.01, 4), &outcome).ok());
  EXPECT_EQ(outcome, StoreOutcome::kInserted);
  std::vector<StoredInspection> list;
  ASSERT_TRUE(store->ListInspections(&list).ok());
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].serial, "SN1");
  EXPECT_EQ(list[0].verdict, "PASS");
  EXPECT_EQ(list[0].face_count, 4);
  EXPECT_EQ(list[0].face_rows, 4);
  std::vector<SeriesPoint> series;
  ASSERT_TRUE(store->FaceSeries(2, "mean_mm", 0, &series).ok());
  ASSERT_EQ(series.size(), 1u);
  EXPECT_DOUBLE_EQ(series[0].value, 0.012);  // 17 significant digits survive the round trip
  EXPECT_DOUBLE_EQ(series[0].upper_mm, 0.15);
  // NaN is stored as NULL: face 3 has no sigma, so no point.
  ASSERT_TRUE(store->FaceSeries(3, "sigma_mm", 0, &series).ok());
  EXPECT_TRUE(series.empty());
  const Status bad = store->FaceSeries(1, "mean_mm; DROP TABLE inspections", 0, &series);
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.message(), ::testing::HasSubstr("mean_mm, sigma_mm"));
  // Reopening migrates nothing and keeps the data.
  store.reset();
  ASSERT_TRUE(HistoryStore::Open(location, {}, &store).ok());
  ASSERT_TRUE(store->ListInspections(&list).ok());
  EXPECT_EQ(list.size(), 1u);
}

TEST_P(HistoryStoreTest, SameSerialAndScanReplacesInsteadOfDuplicating) {
  std::unique_ptr<HistoryStore> store;
  ASSERT_TRUE(HistoryStore::Open(NewLocation(), {}, &store).ok());
  ASSERT_TRUE(store->Store(MakeRecord("SN1", "scan-a", 0.01, 5)).ok());
  StoreOutcome outcome;
  // The same part and scan, stored again (a re-run) with fewer faces: one record, the new one.
  ASSERT_TRUE(store->Store(MakeRecord("SN1", "scan-a", 0.02, 3), &outcome).ok());
  EXPECT_EQ(outcome, StoreOutcome::kReplaced);
  // A new scan of the same part is a new inspection.
  ASSERT_TRUE(store->Store(MakeRecord("SN1", "scan-b", 0.03, 3), &outcome).ok());
  EXPECT_EQ(outcome, StoreOutcome::kInserted);
  std::vector<StoredInspection> list;
  ASSERT_TRUE(store->ListInspections(&list).ok());
  ASSERT_EQ(list.size(), 2u);
  for (const StoredInspection& i : list) EXPECT_EQ(i.face_rows, 3) << i.scan_sha256;
  std::vector<SeriesPoint> series;
  ASSERT_TRUE(store->FaceSeries(1, "mean_mm", 0, &series).ok());
  ASSERT_EQ(series.size(), 2u);
  EXPECT_DOUBLE_EQ(series[0].value, 0.021);
  EXPECT_DOUBLE_EQ(series[1].value, 0.031);
}

TEST_P(HistoryStoreTest, SeriesIsOldestFirstAndLastNKeepsTheNewest) {
  std::unique_ptr<HistoryStore> store;
  ASSERT_TRUE(HistoryStore::Open(NewLocation(), {}, &store).ok());
  for (int k = 0; k < 6; ++k) {
    InspectionRecord r = MakeRecord("SN" + std::to_string(k), "scan", 0.1 * k, 2);
    r.date_utc = "2026-01-0" + std::to_string(6 - k / 2) + "T00:00:00Z";  // dates fall: 6 6 5 5 4 4
    ASSERT_TRUE(store->Store(r).ok());
  }
  std::vector<SeriesPoint> series;
  ASSERT_TRUE(store->FaceSeries(1, "mean_mm", 0, &series).ok());
  std::vector<std::string> serials;
  for (const SeriesPoint& p : series) serials.push_back(p.serial);
  // By date, then in storage order within a date.
  EXPECT_EQ(serials, (std::vector<std::string>{"SN4", "SN5", "SN2", "SN3", "SN0", "SN1"}));
  ASSERT_TRUE(store->FaceSeries(1, "mean_mm", 3, &series).ok());
  serials.clear();
  for (const SeriesPoint& p : series) serials.push_back(p.serial);
  EXPECT_EQ(serials, (std::vector<std::string>{"SN3", "SN0", "SN1"}));
}

TEST_P(HistoryStoreTest, ConcurrentWritersLoseNoRow) {
  const std::string location = NewLocation();
  {
    std::unique_ptr<HistoryStore> store;  // the schema first, as a batch's first open does
    ASSERT_TRUE(HistoryStore::Open(location, {}, &store).ok());
  }
  constexpr int kWriters = 4, kEach = 15;
  std::atomic<int> failures{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      std::unique_ptr<HistoryStore> store;  // one connection each, as separate processes have
      if (!HistoryStore::Open(location, {}, &store).ok()) return void(++failures);
      for (int k = 0; k < kEach; ++k) {
        if (!store->Store(MakeRecord("W" + std::to_string(w) + "-" + std::to_string(k), "scan", 0.0, 20)).ok()) ++failures;
      }
    });
  }
  for (std::thread& t : writers) t.join();
  EXPECT_EQ(failures.load(), 0);
  std::unique_ptr<HistoryStore> store;
  ASSERT_TRUE(HistoryStore::Open(location, {}, &store).ok());
  std::vector<StoredInspection> list;
  ASSERT_TRUE(store->ListInspections(&list).ok());
  EXPECT_EQ(list.size(), size_t{kWriters * kEach});
  for (const StoredInspection& i : list) EXPECT_EQ(i.face_rows, 20) << i.serial;
}

TEST_P(HistoryStoreTest, UnusableLocationsSayWhere) {
  std::unique_ptr<HistoryStore> store;
  const std::string location = GetParam() == Engine::kSqlite
                                   ? testing::MakeTempDir() + "/no/such/dir/h.sqlite"
                                   : "postgresql://postgres@127.0.0.1:" + std::to_string(testing::FreeLocalPort()) + "/none";
  const Status s = HistoryStore::Open(location, {}, &store);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), ::testing::HasSubstr(GetParam() == Engine::kSqlite ? "h.sqlite" : "127.0.0.1"));
}

INSTANTIATE_TEST_SUITE_P(Engines, HistoryStoreTest, ::testing::Values(Engine::kSqlite, Engine::kPostgres),
                         [](const ::testing::TestParamInfo<Engine>& info) {
                           return std::string(info.param == Engine::kSqlite ? "Sqlite" : "Postgres");
                         });

}  // namespace
}  // namespace cadinspect
