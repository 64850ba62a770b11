// `cadinspect register` end to end: a scan file of the demo part in a sensor frame, pose.json
// out, exit codes.
#include <nlohmann/json.hpp>

#include "acquisition/scan_io.h"
#include "registration/registration_json.h"
#include "tests/registration/analytic_part.h"
#include "tests/registration/cad_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(RegisterCommand, WritesAReliablePoseAndRejectsWrongUnits) {
  const std::string cad = testing::FixturePath("demo/demo_part.igs");
  const auto part = testing::LoadPart(cad);
  ASSERT_TRUE(part);
  Rng& rng = testing::TestRng();
  Scan scan = testing::SampleExactScan(*part->projector, 30000, 0.025, 0.2, &rng);
  const RigidTransform scan_from_cad = RigidTransform::FromTranslationEulerDeg({100, 50, 200}, {3, -2, 30});
  for (auto& p : scan.points) p = scan_from_cad * p;
  const std::string dir = testing::MakeTempDir();
  ASSERT_TRUE(WriteScan(dir + "/scan.ply", scan, ScanFormat::kPlyBinary).ok());
  const std::string bin = testing::CadinspectBinary();
  const testing::CommandResult r = testing::RunCommand(bin + " register --cad " + cad + " --scan " + dir +
                                                       "/scan.ply --out " + dir + "/pose.json --aligned " + dir + "/aligned.ply");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("reliable"), std::string::npos) << r.out;
  RigidTransform pose;
  bool reliable = false;
  ASSERT_TRUE(ReadRegistrationJson(dir + "/pose.json", &pose, &reliable).ok());
  EXPECT_TRUE(reliable);
  // 30 k points, 24 k on the surface: 1-sigma ~0.001 deg / 0.0005 mm; 0.01 / 0.005 is > 5 sigma
  // and far below any wrong pose.
  const PoseError e = ComparePoses(pose, scan_from_cad.Inverse(), scan_from_cad * part->model.BoundingBox().center());
  EXPECT_LT(e.rotation_deg, 0.01);
  EXPECT_LT(e.translation_mm, 0.005);
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(dir + "/pose.json"));
  for (const char* key : {"cad_from_scan", "inlier_fraction", "median_residual_mm", "reliable", "flags"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  Scan aligned;
  ScanReadInfo info;
  ASSERT_TRUE(ReadScan(dir + "/aligned.ply", ScanReadOptions(), &aligned, &info).ok());
  EXPECT_EQ(aligned.size(), scan.size());
  EXPECT_EQ(aligned.extra.count("inlier"), 1u);

  // Millimetres read as metres: 1000x the CAD, a clear message, exit 3, nothing written.
  const testing::CommandResult units = testing::RunCommand(bin + " register --cad " + cad + " --scan " + dir +
                                                           "/scan.ply --units m --out " + dir + "/units.json");
  EXPECT_EQ(units.exit_code, 3);
  EXPECT_NE(units.err.find("check --units"), std::string::npos) << units.err;
  EXPECT_TRUE(testing::ReadFile(dir + "/units.json").empty());
}

}  // namespace
}  // namespace cadinspect
