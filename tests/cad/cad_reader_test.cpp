#include "cad/cad_reader.h"

#include <filesystem>
#include <fstream>

#include "cad/mesh_io.h"
#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

TEST(CadReadOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(CadReadOptions{}.Check(&error)) << error;
}

TEST(CadReadOptions, BadFeatureAngleNamesTheField) {
  CadReadOptions options;
  options.feature_angle_deg = -5.0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_THAT(error, HasSubstr("CadReadOptions::feature_angle_deg = -5"));
  CadModel model;
  EXPECT_EQ(ReadCadModel("x.stp", options, &model, nullptr).code(), StatusCode::kInvalidArgument);
}

TEST(CadReadTermination, NamesRoundTrip) {
  for (auto t : {CadReadTermination::kNotRun, CadReadTermination::kSuccess,
                 CadReadTermination::kPartial, CadReadTermination::kFailed,
                 CadReadTermination::kCancelled}) {
    CadReadTermination back = CadReadTermination::kNotRun;
    ASSERT_TRUE(FromString(ToString(t), &back));
    EXPECT_EQ(back, t);
  }
}

TEST(SurfaceType, NamesRoundTrip) {
  for (int i = 0; i <= static_cast<int>(SurfaceType::kOther); ++i) {
    const auto t = static_cast<SurfaceType>(i);
    SurfaceType back = SurfaceType::kOther;
    ASSERT_TRUE(FromString(ToString(t), &back)) << ToString(t);
    EXPECT_EQ(back, t);
  }
  SurfaceType t;
  EXPECT_FALSE(FromString("nurbs-ish", &t));
}

TEST(CadReader, DetectsStepAndIgesByContentWhateverTheExtension) {
  const std::string dir = testing::MakeTempDir();
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), dir + "/part.dat"));
  ASSERT_TRUE(testing::WriteIges(testing::BoxWithHole(), dir + "/part.txt"));
  for (const auto& [name, format] : {std::pair{"part.dat", "step"}, std::pair{"part.txt", "iges"}}) {
    CadModel model;
    CadReadSummary summary;
    const Status status = ReadCadModel(dir + "/" + name, CadReadOptions{}, &model, &summary);
    ASSERT_TRUE(status.ok()) << status.ToString();
    EXPECT_EQ(model.format, format);
    EXPECT_EQ(summary.format, format);
    EXPECT_EQ(model.faces.size(), 7u);
    EXPECT_EQ(summary.num_faces, 7);
    EXPECT_EQ(summary.termination, CadReadTermination::kSuccess);
    EXPECT_THAT(summary.BriefReport(), HasSubstr("7 faces"));
    EXPECT_GT(model.chord_tolerance_mm, 0.0);
  }
}

TEST(CadReader, MeshBecomesFacesByRegionGrowing) {
  const CadModel cad = testing::ModelOf(testing::BoxWithBoss());
  const std::string path = testing::MakeTempDir() + "/boss.stl";
  Mesh plain = cad.mesh;
  plain.triangle_face_id.clear();
  plain.vertex_uv.clear();
  ASSERT_TRUE(WriteMesh(path, plain, MeshFormat::kStlBinary).ok());
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadCadModel(path, CadReadOptions{}, &model, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(model.format, "stl-binary");
  // Float rounding of the STL (6e-8 relative) stays far below the fit tolerance (1e-4 of
  // the diagonal), so the primitives are found as in the exact mesh.
  ASSERT_EQ(model.faces.size(), 8u) << summary.FullReport();
  int cylinders = 0;
  for (const Face& f : model.faces) cylinders += f.type == SurfaceType::kCylinder;
  EXPECT_EQ(cylinders, 1);
}

TEST(CadReader, RealAsciiStlReads) {
  const std::string path = testing::SharedPath("realdata/occt-shape-stl-ascii/shape_ascii.stl");
  if (path.empty()) GTEST_SKIP() << "no shared real data";
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadCadModel(path, CadReadOptions{}, &model, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(model.format, "stl-ascii");
  EXPECT_EQ(model.mesh.num_triangles(), 494u);  // README: 494 facets, none degenerate
  EXPECT_GT(model.faces.size(), 1u);
  double area = 0.0;
  for (const Face& f : model.faces) area += f.area_mm2;
  double mesh_area = 0.0;
  for (size_t t = 0; t < model.mesh.num_triangles(); ++t) mesh_area += model.mesh.TriangleArea(t);
  EXPECT_NEAR(area, mesh_area, 1e-9 * mesh_area);
}

TEST(CadReader, UnreadableInputsAreInvalidInputNamingTheFile) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/notes.txt") << "hello\n";
  const std::string missing = dir + "/missing.step";
  for (const std::string& path : {dir + "/notes.txt", missing}) {
    CadModel model;
    CadReadSummary summary;
    const Status status = ReadCadModel(path, CadReadOptions{}, &model, &summary);
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput) << path;
    EXPECT_THAT(status.message(), HasSubstr(path));
    EXPECT_EQ(summary.termination, CadReadTermination::kFailed);
  }
}

}  // namespace
}  // namespace cadinspect
