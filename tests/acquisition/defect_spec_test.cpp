#include "acquisition/defect_spec.h"

#include <cmath>
#include <numbers>

#include "cad/analytic_faces.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

Status Parse(const std::string& text, DefectSpec* spec) { return ParseDefectSpec(text, "defects.yaml", spec); }

TEST(DefectSpec, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(DefectSpec().Check(&error)) << error;
}

TEST(DefectSpec, ParsesEveryType) {
  DefectSpec spec;
  const Status st = Parse(
      "defects:\n"
      "  - {face: 5, type: bump, height_mm: 0.3, radius_mm: 8, center_mm: [1, 2, 3]}\n"
      "  - {face: 5, type: dent, depth_mm: 0.3, radius_mm: 8}\n"
      "  - {face: 1, type: offset, offset_mm: -0.1}\n"
      "  - {face: 1, type: flatness, flatness_mm: 0.05}\n"
      "  - {face: 2, type: radius, delta_radius_mm: 0.02}\n"
      "  - {face: 2, type: taper, taper_mm: -0.04}\n"
      "  - {face: 3, type: pocket, depth_mm: 1.0, radius_mm: 4, wall_mm: 0.25}\n",
      &spec);
  ASSERT_TRUE(st.ok()) << st.ToString();
  ASSERT_EQ(spec.defects.size(), 7u);
  EXPECT_EQ(spec.defects[0].type, DefectType::kBump);
  EXPECT_EQ(spec.defects[0].amount_mm, 0.3);
  EXPECT_THAT(*spec.defects[0].center_mm, EigenNear(Eigen::Vector3d(1, 2, 3), 0.0));
  // A dent's and a pocket's depth is material removed: negative along the outward normal.
  EXPECT_EQ(spec.defects[1].amount_mm, -0.3);
  EXPECT_FALSE(spec.defects[1].center_mm.has_value());
  EXPECT_EQ(spec.defects[2].amount_mm, -0.1);
  EXPECT_EQ(spec.defects[5].type, DefectType::kTaper);
  EXPECT_EQ(spec.defects[6].amount_mm, -1.0);
  EXPECT_EQ(spec.defects[6].wall_mm, 0.25);
}

TEST(DefectSpec, BadInputNamesKey) {
  DefectSpec spec;
  EXPECT_THAT(Parse("defects: [{face: 1, type: bump, height_mm: 0.3, radius_mm: 8, sigma: 1}]\n", &spec).message(),
              HasSubstr("unknown key 'defects[0].sigma'"));
  EXPECT_THAT(Parse("defects: [{face: 1, type: bump, height_mm: -0.3, radius_mm: 8}]\n", &spec).message(),
              HasSubstr("defects[0].height_mm = -0.3, must be > 0"));
  EXPECT_THAT(Parse("defects: [{face: 0, type: offset, offset_mm: 0.1}]\n", &spec).message(),
              HasSubstr("defects[0].face = 0, must be in [1,"));
  EXPECT_THAT(Parse("defects: [{face: 1, type: crack, offset_mm: 0.1}]\n", &spec).message(),
              HasSubstr("type = 'crack', must be one of bump, dent"));
  EXPECT_THAT(Parse("defects: [{face: 1, type: dent, depth_mm: 0.3}]\n", &spec).message(),
              HasSubstr("radius_mm is required"));
  EXPECT_THAT(Parse("defects: [{face: 1, type: offset, offset_mm: 0.1, center_mm: [0, 0, 0]}]\n", &spec).message(),
              HasSubstr("unknown key 'defects[0].center_mm'"));
  EXPECT_THAT(Parse("flaws: []\n", &spec).message(), HasSubstr("line 1: unknown key 'flaws'"));
}

TEST(DefectSpec, YamlRoundTrip) {
  DefectSpec spec;
  ASSERT_TRUE(Parse("defects:\n  - {face: 2, type: dent, depth_mm: 0.3, radius_mm: 6, center_mm: [1.25, 0, -3]}\n"
                    "  - {face: 1, type: pocket, depth_mm: 2, radius_mm: 3}\n",
                    &spec)
                  .ok());
  DefectSpec back;
  const Status st = Parse(DefectSpecToYaml(spec), &back);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(DefectSpecToYaml(back), DefectSpecToYaml(spec));
  EXPECT_EQ(back.defects[0].amount_mm, -0.3);
  EXPECT_EQ(back.defects[1].wall_mm, 0.5);
}

// Box 40 x 40 x 20: face 5 is the +z top (plane z = 10).
CadModel TestBox() { return MakeBoxModel(Eigen::Vector3d(40, 40, 20), 8); }

TEST(DefectField, BumpProfileIsRaisedCosine) {
  const CadModel box = TestBox();
  DefectSpec spec;
  Defect d;
  d.face_id = 5;
  d.type = DefectType::kBump;
  d.amount_mm = 0.3;
  d.radius_mm = 8.0;
  d.center_mm = Eigen::Vector3d(0, 0, 10);
  spec.defects = {d};
  DefectField field;
  ASSERT_TRUE(DefectField::Build(spec, box, &field).ok());
  EXPECT_DOUBLE_EQ(field.Displacement(5, Eigen::Vector3d(0, 0, 10)), 0.3);
  // Half height at half radius: (1 + cos(pi / 2)) / 2 = 1/2.
  EXPECT_NEAR(field.Displacement(5, Eigen::Vector3d(4, 0, 10)), 0.15, 1e-15);
  EXPECT_EQ(field.Displacement(5, Eigen::Vector3d(8.01, 0, 10)), 0.0);
  EXPECT_EQ(field.Displacement(1, Eigen::Vector3d(0, 0, 10)), 0.0);  // other face untouched
  EXPECT_TRUE(field.Affects(5));
  EXPECT_FALSE(field.Affects(1));
  EXPECT_DOUBLE_EQ(field.MaxAbsDisplacementMm(), 0.3);
}

TEST(DefectField, DefaultCentreIsOnTheFace) {
  const CadModel box = TestBox();
  DefectSpec spec;
  ASSERT_TRUE(Parse("defects: [{face: 5, type: dent, depth_mm: 0.2, radius_mm: 5}]\n", &spec).ok());
  DefectField field;
  ASSERT_TRUE(DefectField::Build(spec, box, &field).ok());
  // The 8 x 8 grid has a vertex at the face centre, which is the area centroid.
  EXPECT_DOUBLE_EQ(field.Displacement(5, Eigen::Vector3d(0, 0, 10)), -0.2);
}

TEST(DefectField, FlatnessPocketOffset) {
  const CadModel box = TestBox();
  DefectSpec spec;
  ASSERT_TRUE(Parse("defects:\n  - {face: 5, type: flatness, flatness_mm: 0.05}\n"
                    "  - {face: 6, type: pocket, depth_mm: 1, radius_mm: 3, wall_mm: 1, center_mm: [0, 0, -10]}\n"
                    "  - {face: 1, type: offset, offset_mm: 0.1}\n",
                    &spec)
                  .ok());
  DefectField field;
  ASSERT_TRUE(DefectField::Build(spec, box, &field).ok());
  // Flatness: peak f at the centroid, 0 at the farthest vertex (corner at 20 sqrt 2).
  EXPECT_DOUBLE_EQ(field.Displacement(5, Eigen::Vector3d(0, 0, 10)), 0.05);
  EXPECT_NEAR(field.Displacement(5, Eigen::Vector3d(20, 20, 10)), 0.0, 1e-15);
  EXPECT_NEAR(field.Displacement(5, Eigen::Vector3d(10, 10, 10)), 0.05 * 0.75, 1e-15);
  // Pocket: flat bottom, half depth in the middle of the wall, nothing beyond.
  EXPECT_DOUBLE_EQ(field.Displacement(6, Eigen::Vector3d(2.9, 0, -10)), -1.0);
  EXPECT_NEAR(field.Displacement(6, Eigen::Vector3d(3.5, 0, -10)), -0.5, 1e-15);
  EXPECT_EQ(field.Displacement(6, Eigen::Vector3d(4.0, 0, -10)), 0.0);
  EXPECT_DOUBLE_EQ(field.Displacement(1, Eigen::Vector3d(20, 3, 1)), 0.1);
}

TEST(DefectField, CylinderRadiusAndTaperFollowOutwardNormal) {
  // A bore (outward normal towards the axis) of radius 5, height 0..20 along z.
  CadModel model;
  AnalyticFrame frame;
  AddFace(&model, MakeCylinderFace(frame, 5.0, {0, 2 * std::numbers::pi}, {0, 20}, false));
  TessellateUntrimmedFaces(&model, 16);
  DefectSpec spec;
  ASSERT_TRUE(Parse("defects: [{face: 1, type: radius, delta_radius_mm: 0.02}]\n", &spec).ok());
  DefectField field;
  ASSERT_TRUE(DefectField::Build(spec, model, &field).ok());
  // A larger bore removes material: negative deviation.
  EXPECT_DOUBLE_EQ(field.Displacement(1, Eigen::Vector3d(5, 0, 3)), -0.02);
  ASSERT_TRUE(Parse("defects: [{face: 1, type: taper, taper_mm: 0.04}]\n", &spec).ok());
  ASSERT_TRUE(DefectField::Build(spec, model, &field).ok());
  EXPECT_NEAR(field.Displacement(1, Eigen::Vector3d(5, 0, 20)), -0.02, 1e-15);
  EXPECT_NEAR(field.Displacement(1, Eigen::Vector3d(5, 0, 10)), 0.0, 1e-15);
  EXPECT_NEAR(field.Displacement(1, Eigen::Vector3d(5, 0, 0)), 0.02, 1e-15);
}

TEST(DefectField, RejectsDefectsThatDoNotFitTheModel) {
  const CadModel box = TestBox();
  DefectSpec spec;
  DefectField field;
  ASSERT_TRUE(Parse("defects: [{face: 9, type: offset, offset_mm: 0.1}]\n", &spec).ok());
  Status st = DefectField::Build(spec, box, &field);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("face 9: no such face, the model has faces 1..6"));
  ASSERT_TRUE(Parse("defects: [{face: 2, type: radius, delta_radius_mm: 0.1}]\n", &spec).ok());
  EXPECT_THAT(DefectField::Build(spec, box, &field).message(), HasSubstr("needs a cylinder face"));
  ASSERT_TRUE(Parse("defects: [{face: 5, type: bump, height_mm: 0.1, radius_mm: 2, center_mm: [0, 0, 30]}]\n", &spec).ok());
  EXPECT_THAT(DefectField::Build(spec, box, &field).message(), HasSubstr("center_mm lies 20 mm from the face"));
}

TEST(DefectSpec, KeysGivenTwiceAreErrors) {
  DefectSpec spec;
  const std::string demo = testing::ReadFile(testing::FixturePath("demo/defects_bump.yaml"));
  Status st = ParseDefectSpec(demo + "defects: []\n", "d.yaml", &spec);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("d.yaml: line 5: key 'defects' given twice (first on line 3)"));
  std::string twice = demo;
  twice.insert(twice.find("height_mm"), "height_mm: 0.5, ");
  st = ParseDefectSpec(twice, "d.yaml", &spec);
  EXPECT_THAT(st.message(), HasSubstr("key 'defects[0].height_mm' given twice"));
}

// Every ray evaluates each defect of its face: 20 000 entries made a simulation run for hours.
TEST(DefectSpec, MoreDefectsThanTheLimitAreRefusedUpFront) {
  const std::string demo = testing::ReadFile(testing::FixturePath("demo/defects_bump.yaml"));
  const std::string entry = demo.substr(demo.find("  - {"));
  std::string many = "defects:\n";
  for (int k = 0; k <= kMaxDefects; ++k) many += entry;
  DefectSpec spec;
  Status st = ParseDefectSpec(many, "many.yaml", &spec);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("many.yaml: line 2: defects lists 1001 entries, more than the limit of 1000"));
  EXPECT_TRUE(spec.defects.empty());
  st = ParseDefectSpec(many, "many.yaml", &spec, /*max_defects=*/2000);
  EXPECT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(spec.defects.size(), 1001u);
}

}  // namespace
}  // namespace cadinspect
