// `cadinspect batch` through the real binary on small simulated scans of the demo part: bad
// manifest rows reported with their line while the others run, exit code = the worst
// verdict or the error, kill -9 in the middle then a re-run (no duplicate, no partial row),
// four concurrent shards into one SQLite file and into one PostgreSQL database, watch mode.
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "history/history_store.h"
#include "tests/app/small_scans.h"
#include "tests/testing/servers.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Bin() { return testing::CadinspectBinary(); }

// Scans shared by the tests of this executable: nominal parts and parts with a 0.3 mm
// offset of the boss top (REWORK), alternating.
const std::vector<std::string>& Scans() {
  static const std::vector<std::string> scans = [] {
    const std::string dir = fs::temp_directory_path() / ("cadinspect_batch_scans_" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::vector<DefectSpec> defects;
    for (int k = 0; k < 8; ++k) defects.push_back(testing::FaceOffset(18, k % 2 ? 0.3 : 0.0));
    return testing::SimulateDemoScans(dir, "part", defects, 100);
  }();
  return scans;
}

std::string OwnDir(const std::string& name) {
  const std::string dir = testing::MakeTempDir() + "_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<StoredInspection> Stored(const std::string& location) {
  std::unique_ptr<HistoryStore> store;
  std::vector<StoredInspection> list;
  const Status s = HistoryStore::Open(location, {}, &store);
  EXPECT_TRUE(s.ok()) << s.ToString();
  if (s.ok()) EXPECT_TRUE(store->ListInspections(&list).ok());
  return list;
}

// Every stored inspection complete (all 19 face rows), each serial once; the serials.
std::set<std::string> CheckConsistent(const std::vector<StoredInspection>& list) {
  std::set<std::string> serials;
  for (const StoredInspection& i : list) {
    EXPECT_EQ(i.face_count, 19) << i.serial;
    EXPECT_EQ(i.face_rows, 19) << i.serial << ": a partial inspection";
    EXPECT_TRUE(serials.insert(i.serial).second) << i.serial << " stored twice";
  }
  return serials;
}

std::string Verdict(const std::string& result_dir) {
  const std::string text = testing::ReadFile(result_dir + "/result.json");
  if (text.empty()) return "";
  return nlohmann::json::parse(text).at("verdict").get<std::string>();
}

TEST(BatchCommand, BadRowsAreReportedWithTheirLineAndTheOthersRun) {
  const auto& scans = Scans();
  ASSERT_GE(scans.size(), 2u);
  const std::string dir = OwnDir("bad");
  const std::string cad = testing::FixturePath("demo/demo_part.igs"), tol = testing::CoarseScanTolerances();
  const std::string manifest = testing::WriteDemoManifest(
      dir + "/manifest.csv", {scans[0], scans[1]},
      {"no_scan,," + cad + "," + tol,                               // line 4: no scan
       "part1," + scans[2] + "," + cad + "," + tol,                 // line 5: duplicate serial
       "lost," + dir + "/missing.ply," + cad + "," + tol,           // line 6: unreadable scan
       "a/b," + scans[3] + "," + cad + "," + tol});                 // line 7: unusable serial
  const auto r = testing::RunCommand(Bin() + " batch " + manifest + " --out " + dir + "/out --report csv,json");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;  // an unreadable input wins over the verdicts
  EXPECT_THAT(r.err, HasSubstr(manifest + ": line 4: missing scan"));
  EXPECT_THAT(r.err, HasSubstr(manifest + ": line 5: serial 'part1' is already on line 2"));
  EXPECT_THAT(r.err, HasSubstr(manifest + ": line 6: lost: "));
  EXPECT_THAT(r.err, HasSubstr("missing.ply"));
  EXPECT_THAT(r.err, HasSubstr(manifest + ": line 7: serial 'a/b' cannot name a result folder"));
  EXPECT_THAT(r.out, HasSubstr("batch: 6 parts: "));
  EXPECT_THAT(r.out, HasSubstr("4 not inspected"));
  // The good rows ran: result folders (with the QIF file) and database rows.
  for (const char* serial : {"part1", "part2"}) {
    EXPECT_FALSE(Verdict(dir + "/out/" + serial).empty()) << serial;
    EXPECT_TRUE(fs::exists(dir + "/out/" + serial + "/result.qif")) << serial;
  }
  EXPECT_FALSE(fs::exists(dir + "/out/lost"));
  const std::set<std::string> stored = CheckConsistent(Stored(dir + "/out/history.sqlite"));
  EXPECT_EQ(stored, (std::set<std::string>{"part1", "part2"}));
}

TEST(BatchCommand, ExitCodeIsTheWorstVerdictAndResultsMatchInspect) {
  const auto& scans = Scans();
  ASSERT_GE(scans.size(), 2u);
  const std::string dir = OwnDir("exit");
  const std::string manifest = testing::WriteDemoManifest(dir + "/manifest.csv", {scans[0], scans[1]});
  const auto r = testing::RunCommand("SOURCE_DATE_EPOCH=1765530000 " + Bin() + " batch " + manifest + " --out " + dir +
                                     "/out --report csv,json --db none");
  const std::string v1 = Verdict(dir + "/out/part1"), v2 = Verdict(dir + "/out/part2");
  ASSERT_FALSE(v1.empty() || v2.empty()) << r.out << r.err;
  EXPECT_EQ(v2, "REWORK");  // the 0.3 mm offset of the boss top, excess material
  const std::map<std::string, int> code = {{"PASS", 0}, {"REWORK", 10}, {"FAIL", 20}, {"INCONCLUSIVE", 30}};
  const std::map<std::string, int> rank = {{"PASS", 0}, {"REWORK", 1}, {"INCONCLUSIVE", 2}, {"FAIL", 3}};
  EXPECT_EQ(r.exit_code, code.at(rank.at(v1) > rank.at(v2) ? v1 : v2)) << r.out << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out/history.sqlite"));  // --db none
  // The batch's files are inspect's files, byte for byte (the serial aside, which inspect
  // writes only when given).
  const auto single = testing::RunCommand("SOURCE_DATE_EPOCH=1765530000 " + Bin() + " inspect --cad " +
                                          testing::FixturePath("demo/demo_part.igs") + " --scan " + scans[1] +
                                          " --tolerances " + testing::CoarseScanTolerances() +
                                          " --serial part2 --db " + dir + "/single.sqlite --out " + dir +
                                          "/single --report csv,json");
  EXPECT_EQ(single.exit_code, 10) << single.err;
  for (const char* name : {"result.json", "faces.csv", "points.csv", "result.qif"}) {
    EXPECT_EQ(testing::ReadFile(dir + "/out/part2/" + name), testing::ReadFile(dir + "/single/" + name)) << name;
  }
}

TEST(BatchCommand, KilledMidBatchThenRerunLeavesNoDuplicateAndNoPartialRow) {
  const auto& scans = Scans();
  ASSERT_GE(scans.size(), 6u);
  const std::string dir = OwnDir("kill");
  const std::string manifest = testing::WriteDemoManifest(dir + "/manifest.csv", {scans.begin(), scans.begin() + 6});
  const std::string db = dir + "/history.sqlite";
  const std::string run = Bin() + " batch " + manifest + " --out " + dir + "/out --db " + db + " --report csv,json";
  // Started in the background; killed with SIGKILL as soon as one part is stored.
  const auto started = testing::RunCommand("(" + run + " >" + dir + "/first.log 2>&1 & echo $!)");
  const pid_t pid = std::stoi(started.out);
  // (The main file of a WAL database may stay empty until a checkpoint: ask the database.)
  ASSERT_TRUE(testing::WaitUntil("test -e " + db + " && sqlite3 " + db +
                                     " 'SELECT COUNT(*) FROM inspections' 2>/dev/null | grep -qv '^0$'",
                                 120.0))
      << testing::ReadFile(dir + "/first.log");
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  testing::WaitUntil("! kill -0 " + std::to_string(pid) + " 2>/dev/null", 30.0);
  const std::set<std::string> first = CheckConsistent(Stored(db));
  EXPECT_GE(first.size(), 1u);
  EXPECT_LT(first.size(), 6u) << "the kill came too late to test anything";
  // The re-run stores every part once; those stored before are replaced, not duplicated.
  const auto rerun = testing::RunCommand(run);
  EXPECT_THAT(rerun.out, HasSubstr("batch: 6 parts: ")) << rerun.err;
  const std::set<std::string> all = CheckConsistent(Stored(db));
  EXPECT_EQ(all.size(), 6u);
}

// Four shards of one manifest running at once into one database.
void RunFourConcurrentShards(const std::string& dir, const std::string& db) {
  const auto& scans = Scans();
  ASSERT_GE(scans.size(), 8u);
  const std::string manifest = testing::WriteDemoManifest(dir + "/manifest.csv", scans);
  std::string command;
  for (int i = 0; i < 4; ++i) {
    command += Bin() + " batch " + manifest + " --out " + dir + "/out --db '" + db + "' --report csv,json --shard " +
               std::to_string(i) + "/4 >" + dir + "/shard" + std::to_string(i) + ".log 2>&1 & ";
  }
  const auto r = testing::RunCommand("(" + command + "wait)");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> expected;
  for (const std::string& scan : scans) expected.insert(fs::path(scan).stem().string());
  std::string logs;
  for (int i = 0; i < 4; ++i) logs += testing::ReadFile(dir + "/shard" + std::to_string(i) + ".log");
  EXPECT_EQ(CheckConsistent(Stored(db)), expected) << logs;
  for (int i = 0; i < 4; ++i) {
    EXPECT_THAT(testing::ReadFile(dir + "/shard" + std::to_string(i) + ".log"), HasSubstr("batch: 2 parts: ")) << i;
  }
}

TEST(BatchCommand, FourConcurrentShardsIntoSqliteLoseNoRow) {
  const std::string dir = OwnDir("sqlite4");
  RunFourConcurrentShards(dir, dir + "/history.sqlite");
}

TEST(BatchCommand, FourConcurrentShardsIntoPostgresLoseNoRow) {
  testing::PostgresServer server;
  CADINSPECT_START_OR_SKIP(server);
  std::string url, why;
  ASSERT_TRUE(server.CreateDatabase("plant", &url, &why)) << why;
  RunFourConcurrentShards(OwnDir("pg4"), url);
}

TEST(BatchCommand, WatchInspectsScansAsTheyAppear) {
  const auto& scans = Scans();
  ASSERT_GE(scans.size(), 2u);
  const std::string dir = OwnDir("watch");
  fs::create_directories(dir + "/incoming");
  fs::copy_file(scans[0], dir + "/incoming/early.ply");  // there before the watch starts
  // The second scan arrives while the batch waits: written under a temporary name, renamed.
  const auto r = testing::RunCommand(
      "(" + Bin() + " batch --watch " + dir + "/incoming --cad " + testing::FixturePath("demo/demo_part.igs") +
      " --tolerances " + testing::CoarseScanTolerances() + " --max-parts 2 --out " + dir +
      "/out --report csv,json & pid=$!; cp " + scans[1] + " " + dir + "/incoming/late.ply.tmp-1 && mv " + dir +
      "/incoming/late.ply.tmp-1 " + dir + "/incoming/late.ply; wait $pid)");
  EXPECT_THAT(r.out, HasSubstr("batch: 2 parts: ")) << r.err;
  EXPECT_EQ(CheckConsistent(Stored(dir + "/out/history.sqlite")), (std::set<std::string>{"early", "late"}));
}

TEST(BatchCommand, UsageErrors) {
  const std::string dir = OwnDir("usage");
  auto r = testing::RunCommand(Bin() + " batch --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("give either a manifest or --watch DIR"));
  std::ofstream(dir + "/m.csv") << "serial,scan,cad,tolerances\n";
  r = testing::RunCommand(Bin() + " batch " + dir + "/m.csv --out " + dir + "/out --shard 4/4");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--shard 4/4: must be i/N with 0 <= i < N"));
  std::ofstream(dir + "/bad.csv") << "serial,scan,model\n";
  r = testing::RunCommand(Bin() + " batch " + dir + "/bad.csv --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("bad.csv: line 1: unknown column 'model'"));
}

}  // namespace
}  // namespace cadinspect
