#include "inspect/tolerance_spec.h"

#include <fstream>

#include "cad/cad_model.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

// The issue's example, verbatim.
const char* kIssueExample = R"(units: mm
default:            # band for every face not listed
  lower: -0.1
  upper: 0.1
faces:
  - id: 3           # or  name: "boss top"
    lower: -0.05
    upper: 0.02
    flatness: 0.03
  - id: 7
    inspect: false
)";

CadModel ModelWithFaces(int n) {
  CadModel m;
  for (int i = 1; i <= n; ++i) {
    Face f;
    f.id = i;
    f.type = i == 5 ? SurfaceType::kCylinder : SurfaceType::kPlane;
    f.name = i == 2 ? "boss top" : "";
    m.faces.push_back(f);
  }
  return m;
}

TEST(ToleranceSpec, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ToleranceSpec{}.Check(&error)) << error;
}

TEST(ToleranceSpec, ParsesTheIssueExample) {
  ToleranceSpec spec;
  const Status st = ParseToleranceSpec(kIssueExample, "tol.yaml", &spec);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(spec.defaults.lower_mm, -0.1);
  EXPECT_EQ(spec.defaults.upper_mm, 0.1);
  ASSERT_EQ(spec.faces.size(), 2u);
  EXPECT_EQ(spec.faces[0].id, 3);
  EXPECT_EQ(spec.faces[0].lower_mm, -0.05);
  EXPECT_EQ(spec.faces[0].upper_mm, 0.02);
  ASSERT_TRUE(spec.faces[0].form.flatness_mm.has_value());
  EXPECT_EQ(*spec.faces[0].form.flatness_mm, 0.03);
  EXPECT_FALSE(spec.faces[1].inspect);
  EXPECT_EQ(spec.faces[1].lower_mm, -0.1);  // inherited from default
  EXPECT_EQ(spec.name, "tol.yaml");

  std::vector<FaceTolerance> per_face;
  ASSERT_TRUE(spec.Resolve(ModelWithFaces(8), &per_face).ok());
  ASSERT_EQ(per_face.size(), 8u);
  EXPECT_EQ(per_face[2].upper_mm, 0.02);
  EXPECT_FALSE(per_face[6].inspect);
  EXPECT_TRUE(per_face[0].inspect);
  EXPECT_EQ(per_face[0].id, 1);
  EXPECT_FALSE(per_face[0].form.flatness_mm.has_value());
}

TEST(ToleranceSpec, JsonIsAccepted) {
  const char* json = R"({"units": "mm", "default": {"lower": -0.2, "upper": 0.3},
    "faces": [{"name": "boss top", "upper": 0.05, "min_points": 100}],
    "gating": {"form_errors": "strict"}})";
  ToleranceSpec spec;
  const Status st = ParseToleranceSpec(json, "tol.json", &spec);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(spec.defaults.lower_mm, -0.2);  // asymmetric band
  EXPECT_EQ(spec.defaults.upper_mm, 0.3);
  EXPECT_EQ(spec.faces[0].name, "boss top");
  EXPECT_EQ(spec.faces[0].min_points, 100);
  EXPECT_EQ(spec.gating.form_errors, FormErrorPolicy::kStrict);
  std::vector<FaceTolerance> per_face;
  ASSERT_TRUE(spec.Resolve(ModelWithFaces(3), &per_face).ok());
  EXPECT_EQ(per_face[1].upper_mm, 0.05);
  EXPECT_EQ(per_face[0].upper_mm, 0.3);
}

TEST(ToleranceSpec, UnitsScaleEveryLength) {
  ToleranceSpec spec;
  ASSERT_TRUE(ParseToleranceSpec("units: in\noutlier_distance: 0.04\ndefault: {lower: -0.004, upper: 0.002}\n"
                                 "faces:\n  - id: 5\n    cylindricity: 0.001\n    size: {nominal: 0.5, lower: -0.001, upper: 0.001}\n",
                                 "t.yaml", &spec)
                  .ok());
  EXPECT_NEAR(spec.defaults.lower_mm, -0.1016, 1e-12);
  EXPECT_NEAR(spec.defaults.upper_mm, 0.0508, 1e-12);
  EXPECT_NEAR(spec.outlier_distance_mm, 1.016, 1e-12);
  EXPECT_NEAR(*spec.faces[0].form.cylindricity_mm, 0.0254, 1e-12);
  EXPECT_NEAR(*spec.faces[0].size->nominal_mm, 12.7, 1e-12);
  std::vector<FaceTolerance> per_face;
  EXPECT_TRUE(spec.Resolve(ModelWithFaces(6), &per_face).ok());
}

struct BadCase {
  const char* yaml;
  const char* expected;  // substring of the message: the key and what is wrong
};

TEST(ToleranceSpec, ErrorsNameTheKeyAndAreUsageErrors) {
  const BadCase cases[] = {
      {"units: mm\ndefualt: {lower: -1, upper: 1}\n", "unknown key 'defualt'"},
      {"default: {lower: -1, upper: 1, flat: 2}\n", "unknown key 'default.flat'"},
      {"faces:\n  - id: 2\n    uper: 0.1\n", "unknown key 'faces[0].uper'"},
      {"default: {lower: 0.1, upper: 0.1}\n", "lower = 0.1 mm must be < upper = 0.1 mm"},
      {"faces:\n  - id: 2\n    lower: 0.2\n", "faces[0]: lower = 0.2 mm must be < upper = 0.1 mm"},
      {"faces:\n  - lower: 0.2\n", "faces[0].id or faces[0].name is required"},
      {"faces:\n  - id: 2\n    flatness: -0.01\n", "faces[0].flatness = -0.01, must be > 0"},
      {"default: {min_coverage: 1.5}\n", "default.min_coverage = 1.5, must be in [0, 1]"},
      {"units: furlong\n", "units = 'furlong'"},
      {"default: {lower: abc}\n", "default.lower = 'abc' is not a number"},
      {"default: {lower: -0.1\n", "line"},
      {"gating: {form_errors: lenient}\n", "gating.form_errors must be removable or strict"},
      {"faces:\n  - id: 2\n    size: {lower: 0.1}\n", "faces[0].size.lower and faces[0].size.upper are required"},
      {"alignment: [1, 2]\n", "alignment must be a map"},
      {"alignment: {faces: []}\n", "alignment.faces must be a non-empty list of face ids"},
      {"alignment: {faces: [1, 0]}\n", "alignment.faces[1]"},
      {"alignment: {faces: [3, 3]}\n", "alignment.faces[1]: face 3 listed twice"},
      {"alignment: {face: [3]}\n", "unknown key 'alignment.face'"},
  };
  for (const BadCase& c : cases) {
    ToleranceSpec spec;
    const Status st = ParseToleranceSpec(c.yaml, "tol.yaml", &spec);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << c.yaml;
    EXPECT_THAT(st.message(), HasSubstr(c.expected)) << c.yaml;
    EXPECT_THAT(st.message(), HasSubstr("tol.yaml")) << c.yaml;
    EXPECT_EQ(ExitCodeFor(st), 2);
  }
}

TEST(ToleranceSpec, LineNumbersPointAtTheKey) {
  ToleranceSpec spec;
  const Status st = ParseToleranceSpec("units: mm\ndefault:\n  lower: -0.1\n  upper: 0.1\n  colour: red\n", "t.yaml", &spec);
  EXPECT_THAT(st.message(), HasSubstr("line 5"));
}

TEST(ToleranceSpec, ResolveRejectsUnknownDuplicateAndMisappliedFaces) {
  const CadModel model = ModelWithFaces(6);
  struct Case {
    const char* yaml;
    const char* expected;
  } cases[] = {
      {"faces:\n  - id: 9\n", "faces[0] (id 9): no face with id 9 (the model has faces 1..6)"},
      {"faces:\n  - name: \"lid\"\n", "no face named \"lid\""},
      {"faces:\n  - id: 2\n  - name: \"boss top\"\n", "face 2 already set by faces[0]"},
      {"faces:\n  - id: 5\n    flatness: 0.01\n", "flatness does not apply to face 5, a cylinder face"},
      {"faces:\n  - id: 1\n    size: {lower: -0.1, upper: 0.1}\n", "size does not apply to face 1, a plane face"},
      {"alignment: {faces: [2, 7]}\n", "alignment.faces[1]: no face with id 7 (the model has faces 1..6)"},
  };
  for (const Case& c : cases) {
    ToleranceSpec spec;
    ASSERT_TRUE(ParseToleranceSpec(c.yaml, "tol.yaml", &spec).ok()) << c.yaml;
    std::vector<FaceTolerance> per_face;
    const Status st = spec.Resolve(model, &per_face);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << c.yaml;
    EXPECT_THAT(st.message(), HasSubstr(c.expected)) << c.yaml;
  }
}

TEST(ToleranceSpec, YamlRoundTrip) {
  ToleranceSpec spec;
  ASSERT_TRUE(ParseToleranceSpec(std::string(kIssueExample) + "  - id: 5\n    size: {lower: -0.02, upper: 0.01}\n"
                                 "    cylindricity: 0.01\n    required: false\n",
                                 "a.yaml", &spec)
                  .ok());
  ToleranceSpec back;
  const Status st = ParseToleranceSpec(ToleranceSpecToYaml(spec), "a.yaml", &back);
  ASSERT_TRUE(st.ok()) << st.ToString() << "\n" << ToleranceSpecToYaml(spec);
  EXPECT_EQ(ToleranceSpecToYaml(back), ToleranceSpecToYaml(spec));
  ASSERT_EQ(back.faces.size(), 3u);
  EXPECT_TRUE(back.alignment_face_ids.empty());
  EXPECT_FALSE(back.faces[2].required);
  EXPECT_EQ(back.faces[2].size->upper_mm, 0.01);
}

// The datum alignment: the faces the pose is fitted on, in file order, kept by the YAML writer.
TEST(ToleranceSpec, AlignmentFaces) {
  ToleranceSpec spec;
  ASSERT_TRUE(ParseToleranceSpec("alignment: {faces: [4, 1, 2]}\n", "a.yaml", &spec).ok());
  EXPECT_EQ(spec.alignment_face_ids, (std::vector<int>{4, 1, 2}));
  std::vector<FaceTolerance> per_face;
  EXPECT_TRUE(spec.Resolve(ModelWithFaces(6), &per_face).ok());
  ToleranceSpec back;
  ASSERT_TRUE(ParseToleranceSpec(ToleranceSpecToYaml(spec), "a.yaml", &back).ok()) << ToleranceSpecToYaml(spec);
  EXPECT_EQ(back.alignment_face_ids, spec.alignment_face_ids);
}

TEST(ToleranceSpec, LoadReportsMissingFile) {
  ToleranceSpec spec;
  const Status st = LoadToleranceSpec("/nonexistent/tol.yaml", &spec);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("/nonexistent/tol.yaml"));
}

TEST(ToleranceSpec, LoadsFromAFile) {
  const std::string path = testing::MakeTempDir() + "/t.yaml";
  std::ofstream(path) << kIssueExample;
  ToleranceSpec spec;
  ASSERT_TRUE(LoadToleranceSpec(path, &spec).ok());
  EXPECT_EQ(spec.source, path);
  EXPECT_EQ(spec.name, "t.yaml");
}

// YAML keeps the first of two equal keys: `faces:` twice dropped the second list, `units`
// twice with different values used the first. Both are refused.
TEST(ToleranceSpec, KeysGivenTwiceAreErrors) {
  const std::string demo = testing::ReadFile(testing::FixturePath("demo/tolerances.yaml"));
  ToleranceSpec spec;
  Status st = ParseToleranceSpec(demo + "units: in\n", "t.yaml", &spec);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("key 'units' given twice (first on line 4)"));
  st = ParseToleranceSpec(demo + "faces:\n  - {id: 2, lower: -1, upper: 1}\n", "t.yaml", &spec);
  EXPECT_THAT(st.message(), HasSubstr("key 'faces' given twice"));
  st = ParseToleranceSpec("default: {lower: -0.1, upper: 0.1, lower: -5}\n", "t.yaml", &spec);
  EXPECT_THAT(st.message(), HasSubstr("t.yaml: line 1: key 'default.lower' given twice"));
}

TEST(ToleranceSpec, NamesWithQuotesAndBackslashesRoundTrip) {
  ToleranceSpec spec;
  ASSERT_TRUE(ParseToleranceSpec("name: 'bracket \"rev\" B\\2\t'\nfaces:\n  - {name: 'a\"b', lower: -1, upper: 1}\n", "t.yaml", &spec).ok());
  ToleranceSpec back;
  const Status st = ParseToleranceSpec(ToleranceSpecToYaml(spec), "back.yaml", &back);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(back.name, "bracket \"rev\" B\\2\t");
  ASSERT_EQ(back.faces.size(), 1u);
  EXPECT_EQ(back.faces[0].name, "a\"b");
}

// A 10 MB name reached the PDF writer as "libharu error 0x105B".
TEST(ToleranceSpec, AHugeOrMultiLineNameIsRefused) {
  ToleranceSpec spec;
  Status st = ParseToleranceSpec("name: \"" + std::string(10 << 20, 'n') + "\"\n", "t.yaml", &spec);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("t.yaml: line 1: name is 10485760 bytes long, at most 256"));
  st = ParseToleranceSpec("name: \"two\\nlines\"\n", "t.yaml", &spec);
  EXPECT_THAT(st.message(), HasSubstr("name must be one line"));
  st = ParseToleranceSpec("faces:\n  - {name: \"" + std::string(300, 'f') + "\", lower: -1, upper: 1}\n", "t.yaml", &spec);
  EXPECT_THAT(st.message(), HasSubstr("faces[0].name is 300 bytes long"));
  EXPECT_TRUE(ParseToleranceSpec("name: \"" + std::string(kMaxSpecNameBytes, 'n') + "\"\n", "t.yaml", &spec).ok());
}

}  // namespace
}  // namespace cadinspect
