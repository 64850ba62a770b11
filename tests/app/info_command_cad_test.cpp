// `cadinspect info MODEL`: the CAD-model output contract, run through the binary.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cad/mesh_io.h"
#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

// RunCommand empties MakeTempDir() for its captured output: inputs live in a sibling folder.
std::string DataDir() {
  const std::string dir = testing::MakeTempDir() + "_data";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

Json InfoJson(const std::string& path) {
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " info " + path + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(r.out, nullptr, /*allow_exceptions=*/false);
}

void ExpectFaceContract(const Json& j, size_t faces) {
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["units"], "mm");
  ASSERT_TRUE(j["bbox_mm"].is_array());
  ASSERT_EQ(j["bbox_mm"].size(), 2u);
  EXPECT_EQ(j["bbox_mm"][0].size(), 3u);
  ASSERT_EQ(j["faces"].size(), faces);
  for (size_t i = 0; i < faces; ++i) {
    const Json& f = j["faces"][i];
    EXPECT_EQ(f["id"], i + 1);
    for (const char* key : {"type", "area_mm2", "source_id", "name", "bbox_mm", "evaluation"})
      EXPECT_TRUE(f.contains(key)) << key;
    EXPECT_GT(f["area_mm2"].get<double>(), 0.0);
  }
}

TEST(InfoCad, StepModelListsFacesWithTypesAreasAndEntityIds) {
  const std::string path = DataDir() + "/box.step";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), path));
  const Json j = InfoJson(path);
  ExpectFaceContract(j, 7);
  EXPECT_EQ(j["format"], "step");
  EXPECT_EQ(j["kind"], "cad");
  int cylinders = 0;
  for (const Json& f : j["faces"]) {
    EXPECT_GT(f["source_id"].get<int>(), 0);
    cylinders += f["type"] == "cylinder";
  }
  EXPECT_EQ(cylinders, 1);
  // The part's box, from the tessellation vertices (exact for a box: corners are vertices).
  EXPECT_NEAR(j["bbox_mm"][1][0].get<double>(), testing::kBoxX, 1e-9);
  EXPECT_NEAR(j["bbox_mm"][1][2].get<double>(), testing::kBoxZ, 1e-9);
}

TEST(InfoCad, TextShowsAFaceTable) {
  const std::string path = DataDir() + "/box.igs";
  ASSERT_TRUE(testing::WriteIges(testing::BoxWithHole(), path));
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " info " + path);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("format:"));
  EXPECT_THAT(r.out, HasSubstr("iges"));
  EXPECT_THAT(r.out, HasSubstr("area_mm2"));
  EXPECT_THAT(r.out, HasSubstr("cylinder"));
}

TEST(InfoCad, MeshListsItsRegionsAsFaces) {
  const CadModel cad = testing::ModelOf(testing::BoxWithBoss());
  Mesh plain = cad.mesh;
  plain.triangle_face_id.clear();
  plain.vertex_uv.clear();
  const std::string path = DataDir() + "/boss.stl";
  ASSERT_TRUE(WriteMesh(path, plain, MeshFormat::kStlBinary).ok());
  const Json j = InfoJson(path);
  ExpectFaceContract(j, 8);
  EXPECT_EQ(j["format"], "stl-binary");
}

// A face with no exact NURBS form is measured through OpenCASCADE: said per face, counted, and
// the warning says why.
TEST(InfoCad, SaysWhichFacesOpenCascadeEvaluates) {
  const std::string path = DataDir() + "/offset.step";
  ASSERT_TRUE(testing::WriteStep(testing::OffsetBSplineFace(2.0), path));
  const Json j = InfoJson(path);
  ExpectFaceContract(j, 1);
  EXPECT_EQ(j["faces"][0]["evaluation"], "opencascade");
  EXPECT_EQ(j["opencascade_faces"], 1);
  EXPECT_EQ(j["unsupported_faces"], 0);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_THAT(j["warnings"][0].get<std::string>(), HasSubstr("evaluated by OpenCASCADE"));
  const auto text = testing::RunCommand(testing::CadinspectBinary() + " info " + path);
  EXPECT_THAT(text.out, HasSubstr("evaluation"));
  EXPECT_THAT(text.out, HasSubstr("opencascade"));
}

TEST(InfoCad, RealModelsHaveTheirFaceCounts) {
  const std::string deflector = testing::SharedPath("realdata/occt-deflector-iges/occ22470_DEFLETTORE.igs");
  const std::string nist = testing::SharedPath("realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp");
  if (deflector.empty() || nist.empty()) GTEST_SKIP() << "no shared real data";
  ExpectFaceContract(InfoJson(deflector), 18);
  ExpectFaceContract(InfoJson(nist), 664);
  // The AP242 edition of the same part: every face measurable, each on our NURBS.
  const std::string ap242 = testing::SharedPath("realdata/nist-pmi-ap242/nist_ctc_02_asme1_ap242-e2.stp");
  if (ap242.empty()) return;
  const Json j = InfoJson(ap242);
  ExpectFaceContract(j, 637);
  EXPECT_EQ(j["unsupported_faces"], 0);
  for (const Json& f : j["faces"]) EXPECT_EQ(f["evaluation"], "nurbs") << f["id"];
}

TEST(InfoCad, TruncatedStepIsExit3NamingTheFile) {
  const std::string dir = DataDir();
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), dir + "/box.step"));
  const std::string text = testing::ReadFile(dir + "/box.step");
  std::ofstream(dir + "/cut.step", std::ios::binary) << text.substr(0, text.size() / 2);
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " info " + dir + "/cut.step --json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr(dir + "/cut.step"));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace cadinspect
