// `cadinspect simulate` through the real binary: the demo part (IGES), outputs, determinism,
// bad input (exit codes, messages, nothing written).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "acquisition/scan_io.h"
#include "acquisition/truth_io.h"
#include "cad/cad_reader.h"
#include "cad/projection.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A folder of our own: testing::RunCommand empties MakeTempDir()'s folder on every call.
std::string OutputDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() /
                       ("cadinspect_simulate_" + std::string(info->name()) + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string DemoPart() { return testing::FixturePath("demo/demo_part.igs"); }

testing::CommandResult Simulate(const std::string& args) {
  return testing::RunCommand(testing::CadinspectBinary() + " simulate " + args);
}

// A coarse, quick plan of the demo part (one view, a profile every 2 mm).
std::string QuickSensor(const std::string& dir) {
  const std::string path = dir + "/quick.yaml";
  std::ofstream(path) << "points_per_profile: 200\nprofile_step_mm: 2\n";
  return path;
}

TEST(SimulateCommand, HelpNamesTheFlags) {
  const auto r = Simulate("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--cad", "--sensor", "--defects", "--pose", "--seed", "--out", "--truth"}) {
    EXPECT_THAT(r.out, HasSubstr(flag));
  }
}

TEST(SimulateCommand, DemoPartPointsLieOnTheCad) {
  const std::string dir = OutputDir();
  const auto r = Simulate("--cad " + DemoPart() + " --sensor " + QuickSensor(dir) +
                          " --pose 10,5,-3,2,-4,40 --outlier-fraction 0.2 --seed 5 --out " + dir +
                          "/s.ply --truth " + dir + "/t.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Scan scan;
  ASSERT_TRUE(ReadScan(dir + "/s.ply", {}, &scan, nullptr).ok());
  ScanTruth truth;
  const Status st = ReadScanTruth(dir + "/t.json", &truth);
  ASSERT_TRUE(st.ok()) << st.ToString();
  ASSERT_EQ(truth.points.size(), scan.size());
  ASSERT_GT(scan.size(), 5000u);
  // The requested pose: scan_from_cad = T(10, 5, -3) Rz(40) Ry(-4) Rx(2).
  const RigidTransform pose = RigidTransform::FromTranslationEulerDeg({10, 5, -3}, {2, -4, 40});
  EXPECT_THAT(truth.cad_from_scan.Matrix(), EigenNear(pose.Inverse().Matrix(), 1e-12));
  // Binomial sampling over > 5000 points: standard error < 0.006; 0.03 is 5 of them.
  EXPECT_NEAR(truth.OutlierFraction(), 0.2, 0.03);

  CadModel model;
  CadReadSummary read_summary;
  ASSERT_TRUE(ReadCadModel(DemoPart(), {}, &model, &read_summary).ok());
  Status status;
  const auto projector = CadProjector::Build(model, {}, &status);
  ASSERT_TRUE(projector) << status.ToString();
  int checked = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    const PointTruth& t = truth.points[i];
    if (t.kind != PointKind::kSurface) continue;
    const SurfaceProjection p = projector->Project(truth.cad_from_scan * scan.points[i], 1.0);
    ASSERT_TRUE(p.found()) << i;
    // Distance to the exact NURBS vs the truth's noisy deviation: both are the distance of the
    // written point from the nominal face, equal up to the CSV's 6 decimals (5e-7 mm) and
    // Newton's convergence (1e-10 mm), except within the noise of a face boundary where the
    // nearest face may be the neighbour.
    if (p.face_id == t.face_id && !p.on_boundary) {
      ASSERT_NEAR(p.signed_distance_mm, t.measured_deviation_mm, 1e-6) << "point " << i << " face " << t.face_id;
      ++checked;
    }
  }
  EXPECT_GT(checked, static_cast<int>(0.9 * truth.CountKind(PointKind::kSurface)));
}

TEST(SimulateCommand, SameSeedGivesIdenticalFiles) {
  const std::string dir = OutputDir();
  const std::string common = "--cad " + DemoPart() + " --sensor " + QuickSensor(dir) + " --pose random --outlier-fraction 0.3";
  for (const char* run : {"a", "b"}) {
    const auto r = Simulate(common + " --seed 11 --out " + dir + "/" + run + ".ply --truth " + dir + "/" + run + ".json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ASSERT_EQ(Simulate(common + " --seed 12 --out " + dir + "/c.ply --truth " + dir + "/c.json").exit_code, 0);
  EXPECT_EQ(testing::ReadFile(dir + "/a.ply"), testing::ReadFile(dir + "/b.ply"));
  EXPECT_EQ(testing::ReadFile(dir + "/a.csv"), testing::ReadFile(dir + "/b.csv"));
  // The JSONs differ only in the name of their CSV.
  std::string a = testing::ReadFile(dir + "/a.json"), b = testing::ReadFile(dir + "/b.json");
  a.replace(a.find("\"a.csv\""), 7, "\"x.csv\"");
  b.replace(b.find("\"b.csv\""), 7, "\"x.csv\"");
  EXPECT_EQ(a, b);
  EXPECT_NE(testing::ReadFile(dir + "/a.ply"), testing::ReadFile(dir + "/c.ply"));
}

void ExpectNothingWritten(const std::string& dir) {
  for (const char* f : {"/s.ply", "/t.json", "/t.csv"}) EXPECT_FALSE(fs::exists(dir + f)) << f;
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST(SimulateCommand, BadSensorYamlIsInvalidInput) {
  const std::string dir = OutputDir();
  std::ofstream(dir + "/bad.yaml") << "standoff_mm: 150\nstandof_mm: 3\n";
  const auto r = Simulate("--cad " + DemoPart() + " --sensor " + dir + "/bad.yaml --out " + dir + "/s.ply --truth " + dir + "/t.json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml: line 2: unknown key 'standof_mm'"));
  std::ofstream(dir + "/range.yaml") << "outlier_fraction: 0.95\n";
  const auto range = Simulate("--cad " + DemoPart() + " --sensor " + dir + "/range.yaml --out " + dir + "/s.ply --truth " + dir + "/t.json");
  EXPECT_EQ(range.exit_code, 3);
  EXPECT_THAT(range.err, HasSubstr("outlier_fraction = 0.95, must be in [0, 0.8]"));
  ExpectNothingWritten(dir);
}

TEST(SimulateCommand, DefectOnMissingFaceIsInvalidInput) {
  const std::string dir = OutputDir();
  std::ofstream(dir + "/d.yaml") << "defects: [{face: 99, type: bump, height_mm: 0.3, radius_mm: 5}]\n";
  const auto r = Simulate("--cad " + DemoPart() + " --sensor " + QuickSensor(dir) + " --defects " + dir +
                          "/d.yaml --out " + dir + "/s.ply --truth " + dir + "/t.json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("face 99: no such face, the model has faces 1..19"));
  ExpectNothingWritten(dir);
}

TEST(SimulateCommand, UsageErrorsExit2) {
  const std::string dir = OutputDir();
  const std::string outputs = " --out " + dir + "/s.ply --truth " + dir + "/t.json";
  auto r = Simulate("--cad " + DemoPart() + " --pose 1,2,3" + outputs);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--pose '1,2,3'"));
  r = Simulate("--cad " + DemoPart() + " --outlier-fraction 0.9" + outputs);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("must be in [0, 0.8]"));
  r = Simulate("--cad " + DemoPart() + " --out " + dir + "/s.obj --truth " + dir + "/t.json");
  EXPECT_EQ(r.exit_code, 2);
  r = Simulate("--cad " + DemoPart() + " --out " + dir + "/s.ply");  // --truth missing
  EXPECT_EQ(r.exit_code, 2);
  ExpectNothingWritten(dir);
}

TEST(SimulateCommand, MissingCadIsInvalidInput) {
  const std::string dir = OutputDir();
  const auto r = Simulate("--cad " + dir + "/none.igs --out " + dir + "/s.ply --truth " + dir + "/t.json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("none.igs"));
  ExpectNothingWritten(dir);
}

}  // namespace
}  // namespace cadinspect
