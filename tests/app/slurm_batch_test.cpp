// docs/deploy/slurm_batch.sh as a 4-task Slurm job array on a one-node cluster started for
// the test, all tasks writing into one PostgreSQL database started for the test: the four
// parts are all stored once, with the verdicts a serial run of the same manifest gives.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/app/small_scans.h"
#include "tests/testing/servers.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;

TEST(SlurmBatch, JobArrayOfFourPartsIntoPostgresGivesTheSerialVerdicts) {
  testing::PostgresServer postgres;
  CADINSPECT_START_OR_SKIP(postgres);
  testing::SlurmCluster slurm;
  CADINSPECT_START_OR_SKIP(slurm);
  std::string url, why;
  ASSERT_TRUE(postgres.CreateDatabase("plant", &url, &why)) << why;

  const std::string dir = testing::MakeTempDir() + "_slurm";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Nominal, boss top +0.3 mm (REWORK), nominal, boss top -0.3 mm (FAIL).
  const std::vector<std::string> scans = testing::SimulateDemoScans(
      dir, "sn", {testing::FaceOffset(18, 0), testing::FaceOffset(18, 0.3), testing::FaceOffset(18, 0), testing::FaceOffset(18, -0.3)},
      300);
  ASSERT_EQ(scans.size(), 4u);
  const std::string manifest = testing::WriteDemoManifest(dir + "/manifest.csv", scans);

  const std::string script = testing::FixturePath("../docs/deploy/slurm_batch.sh");
  const auto submitted = testing::RunCommand(
      slurm.Env() + "CADINSPECT_BIN=" + testing::CadinspectBinary() + " CADINSPECT_REPORT=csv,json sbatch --parsable " +
      "--array=0-3 --cpus-per-task=1 --output=" + dir + "/task-%a.log " + script + " " + manifest + " " + dir +
      "/array '" + url + "'");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.out << submitted.err;
  const std::string job = submitted.out.substr(0, submitted.out.find_first_of(";\n"));
  // Done when every task's log ends with its batch summary and squeue lists none of the job's
  // tasks (squeue alone can come back empty while the controller is busy).
  ASSERT_TRUE(testing::WaitUntil("test $(grep -l '^batch: ' " + dir + "/task-*.log 2>/dev/null | wc -l) -eq 4 && " +
                                     slurm.Env() + "squeue -h -j " + job + " >" + dir + "/queue.txt && test ! -s " +
                                     dir + "/queue.txt",
                                 180.0))
      << testing::RunCommand(slurm.Env() + "squeue").out;
  std::string logs;
  for (int i = 0; i < 4; ++i) logs += testing::ReadFile(dir + "/task-" + std::to_string(i) + ".log");
  // Each task ran its one part.
  for (int i = 0; i < 4; ++i) {
    EXPECT_THAT(testing::ReadFile(dir + "/task-" + std::to_string(i) + ".log"), ::testing::HasSubstr("batch: 1 part: "))
        << logs;
  }

  // The serial run of the same manifest, without a database.
  const auto serial = testing::RunCommand(testing::CadinspectBinary() + " batch " + manifest + " --out " + dir +
                                          "/serial --db none --report csv,json");
  ASSERT_THAT(serial.out, ::testing::HasSubstr("batch: 4 parts: ")) << serial.err;
  std::map<std::string, std::string> expected;
  for (const std::string& scan : scans) {
    const std::string sn = fs::path(scan).stem().string();
    expected[sn] = nlohmann::json::parse(testing::ReadFile(dir + "/serial/" + sn + "/result.json")).at("verdict");
  }
  EXPECT_EQ(expected.at("sn2"), "REWORK");
  EXPECT_EQ(expected.at("sn4"), "FAIL");
  // What the array stored: one row per part, complete, with the serial run's verdicts.
  std::map<std::string, std::string> stored;
  const std::string rows = postgres.Psql("plant", "SELECT i.serial || ' ' || i.verdict || ' ' || COUNT(f.face_id) FROM "
                                                  "inspections i JOIN face_results f ON f.inspection_id = i.id GROUP BY "
                                                  "i.id ORDER BY i.serial");
  std::istringstream in(rows);
  std::string sn, verdict;
  int faces = 0;
  while (in >> sn >> verdict >> faces) {
    EXPECT_TRUE(stored.emplace(sn, verdict).second) << sn << " stored twice";
    EXPECT_EQ(faces, 19) << sn;
  }
  EXPECT_EQ(stored, expected) << rows << logs;
}

}  // namespace
}  // namespace cadinspect
