// `cadinspect info`: the output contract, run through the real binary.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "acquisition/scan_io.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

testing::CommandResult Info(const std::string& args) {
  return testing::RunCommand(testing::CadinspectBinary() + " info " + args);
}

// testing::RunCommand re-creates (empties) MakeTempDir() of the current test for its captured
// output, so input files live in a sibling directory of their own.
std::string DataDir() {
  const std::string dir = testing::MakeTempDir() + "_data";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

Json InfoJson(const std::string& args) {
  const auto r = Info(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(r.out);  // one JSON object and nothing else on stdout
}

TEST(InfoCommand, BinaryStlJsonContract) {
  const Json j = InfoJson(testing::FixturePath("meshes/cube_binary.stl"));
  EXPECT_EQ(j["format"], "stl-binary");
  EXPECT_EQ(j["kind"], "mesh");
  EXPECT_EQ(j["units"], "mm");
  EXPECT_EQ(j["triangles"], 12);
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["bbox_mm"], Json::parse("[[0,0,0],[20,20,20]]"));
}

TEST(InfoCommand, EachFixtureReportsItsFormat) {
  const std::pair<const char*, const char*> cases[] = {
      {"meshes/cube_ascii.stl", "stl-ascii"}, {"meshes/cube_faces_ascii.ply", "ply-ascii"},
      {"meshes/cube_quads.obj", "obj"},       {"scans/cloud_binary_be.ply", "ply-binary-be"},
      {"scans/grid_organised.pcd", "pcd-ascii"}, {"scans/points_normals_crlf.xyz", "xyz"}};
  for (const auto& [file, format] : cases) {
    const Json j = InfoJson(testing::FixturePath(file));
    EXPECT_EQ(j["format"], format) << file;
  }
}

TEST(InfoCommand, ScanJsonHasPointsGridAndDrops) {
  const Json grid = InfoJson(testing::FixturePath("scans/grid_organised.pcd"));
  EXPECT_EQ(grid["kind"], "scan");
  EXPECT_EQ(grid["points"], 12);
  EXPECT_EQ(grid["organised"], true);
  EXPECT_EQ(grid["rows"], 3);
  EXPECT_EQ(grid["cols"], 4);
  EXPECT_EQ(grid["intensity"], true);
  EXPECT_EQ(grid["bbox_mm"], Json::parse("[[0,0,100],[6,4,103.5]]"));  // the NaN cell is left out
  const Json csv = InfoJson(testing::FixturePath("scans/points_semicolon.csv"));
  EXPECT_EQ(csv["points"], 5);
  EXPECT_EQ(csv["dropped_non_finite"], 1);
  const Json ply = InfoJson(testing::FixturePath("scans/cloud_binary_be.ply"));
  EXPECT_EQ(ply["extra_properties"], Json::parse(R"(["confidence","quality"])"));
}

TEST(InfoCommand, UnitsScaleTheBoundingBox) {
  const Json j = InfoJson(testing::FixturePath("meshes/cube_binary.stl") + " --units cm");
  EXPECT_EQ(j["file_units"], "cm");
  EXPECT_EQ(j["bbox_mm"], Json::parse("[[0,0,0],[200,200,200]]"));
  const auto bad = Info(testing::FixturePath("meshes/cube_binary.stl") + " --units furlong");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("mm, cm, m, in"));
}

TEST(InfoCommand, TextOutputIsReadable) {
  const auto r = Info(testing::FixturePath("meshes/cube_binary.stl"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("stl-binary"));
  EXPECT_THAT(r.out, HasSubstr("triangles:"));
  EXPECT_THAT(r.out, HasSubstr("size (20, 20, 20)"));
}

TEST(InfoCommand, PlyMeshOrCloudDecidedByFaces) {
  const std::string dir = DataDir();
  Scan scan;
  scan.points = {{1, 2, 3}, {4, 5, 6}};
  ASSERT_TRUE(WriteScan(dir + "/cloud.ply", scan, ScanFormat::kPlyBinary).ok());
  const Json j = InfoJson(dir + "/cloud.ply");
  EXPECT_EQ(j["kind"], "scan");
  EXPECT_EQ(j["points"], 2);
}

TEST(InfoCommand, UnreadableInputExitsThreeNamingTheFile) {
  const std::string dir = DataDir();
  std::ofstream(dir + "/empty.stl").close();
  std::ofstream(dir + "/trunc.ply", std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nend_header\n";
  std::ofstream(dir + "/words.xyz") << "1 2 3\nfour 5 6\n";
  const std::pair<std::string, std::string> cases[] = {
      {dir + "/empty.stl", "empty file"},
      {dir + "/missing.pcd", "cannot open"},
      {dir, "is a directory"},
      {dir + "/trunc.ply", "line 3: element 'vertex' declares 1000000000000 items"},
      {dir + "/words.xyz", "line 2: column 1 (x): expected a number, found 'four'"}};
  for (const auto& [path, why] : cases) {
    const auto r = Info(path + " --json");
    EXPECT_EQ(r.exit_code, 3) << path;
    EXPECT_THAT(r.err, HasSubstr(path + ": " + why)) << path;
    EXPECT_TRUE(r.out.empty()) << path;  // no half-printed object
  }
}

}  // namespace
}  // namespace cadinspect
