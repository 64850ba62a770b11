#include "acquisition/sensor_options.h"

#include <fstream>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

Status Parse(const std::string& text, SensorOptions* o) { return ParseSensorOptions(text, "sensor.yaml", o); }

TEST(SensorOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(SensorOptions().Check(&error)) << error;
}

TEST(SensorOptions, CheckNamesFieldAndRange) {
  SensorOptions o;
  o.outlier_fraction = 0.9;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, HasSubstr("SensorOptions::outlier_fraction = 0.9, must be in [0, 0.8]"));
  o = SensorOptions();
  o.depth_of_field_mm = 400;  // beyond 2 * standoff: near end of the range behind the sensor
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, HasSubstr("depth_of_field_mm"));
  o = SensorOptions();
  o.views.clear();
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, HasSubstr("views"));
  o = SensorOptions();
  o.speckle_min_mm = 6.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, HasSubstr("speckle_min_mm"));
}

TEST(SensorOptions, RangeSigmaFollowsTriangulationLaw) {
  SensorOptions o;
  o.range_sigma_mm = 0.025;
  o.standoff_mm = 150.0;
  EXPECT_DOUBLE_EQ(RangeSigmaMm(o, 150.0, 1.0), 0.025);
  // sigma ~ z^2: twice the range, four times the sigma.
  EXPECT_DOUBLE_EQ(RangeSigmaMm(o, 300.0, 1.0), 0.1);
  // sigma ~ 1 / cos(incidence) with the default exponent 1.
  EXPECT_DOUBLE_EQ(RangeSigmaMm(o, 150.0, 0.5), 0.05);
}

TEST(SensorOptions, ParsesEveryKey) {
  SensorOptions o;
  const Status st = Parse(
      "points_per_profile: 256\nfield_of_view_deg: 40\nstandoff_mm: 200\ndepth_of_field_mm: 100\n"
      "baseline_mm: 30\nscan_direction_deg: 90\nprofile_step_mm: 0.2\npass_overlap: 0.3\nscan_margin_mm: 2\n"
      "range_sigma_mm: 0.01\nnoise_incidence_exponent: 0.5\nmax_incidence_deg: 60\ndropout_probability: 0.1\n"
      "outlier_fraction: 0.3\nclutter_share: 0.25\nspeckle_min_mm: 1\nspeckle_max_mm: 3\nmultipath_share: 0.5\n"
      "multipath_max_distance_mm: 8\ntable: false\nviews: [{rotation_deg: 0}, {rotation_deg: 180, tilt_deg: 30}]\n"
      "clamps: [{center_mm: [40, 0], size_mm: [10, 20, 15]}]\n",
      &o);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(o.points_per_profile, 256);
  EXPECT_EQ(o.field_of_view_deg, 40);
  EXPECT_EQ(o.standoff_mm, 200);
  EXPECT_EQ(o.noise_incidence_exponent, 0.5);
  EXPECT_EQ(o.outlier_fraction, 0.3);
  EXPECT_EQ(o.clutter_share, 0.25);
  EXPECT_FALSE(o.table);
  ASSERT_EQ(o.views.size(), 2u);
  EXPECT_EQ(o.views[1].rotation_deg, 180);
  EXPECT_EQ(o.views[1].tilt_deg, 30);
  ASSERT_EQ(o.clamps.size(), 1u);
  EXPECT_THAT(o.clamps[0].center_mm, EigenNear(Eigen::Vector2d(40, 0), 0.0));
  EXPECT_THAT(o.clamps[0].size_mm, EigenNear(Eigen::Vector3d(10, 20, 15), 0.0));
}

TEST(SensorOptions, EmptyDocumentGivesDefaults) {
  SensorOptions o;
  o.standoff_mm = 1.0;
  ASSERT_TRUE(Parse("", &o).ok());
  EXPECT_EQ(o.standoff_mm, SensorOptions().standoff_mm);
}

TEST(SensorOptions, UnknownKeyNamesKeyLineAndKnownKeys) {
  SensorOptions o;
  const Status st = Parse("standoff_mm: 150\nstand_off: 3\n", &o);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("sensor.yaml: line 2: unknown key 'stand_off'"));
  EXPECT_THAT(st.message(), HasSubstr("standoff_mm"));
  const Status nested = Parse("views: [{rotation_deg: 0, spin: 1}]\n", &o);
  EXPECT_THAT(nested.message(), HasSubstr("unknown key 'views[0].spin'"));
}

TEST(SensorOptions, OutOfRangeValueNamesKeyAndRange) {
  SensorOptions o;
  Status st = Parse("range_sigma_mm: -0.01\n", &o);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("line 1: range_sigma_mm = -0.01, must be >= 0"));
  st = Parse("max_incidence_deg: 95\n", &o);
  EXPECT_THAT(st.message(), HasSubstr("max_incidence_deg = 95, must be in (0, 90]"));
  st = Parse("points_per_profile: 10.5\n", &o);
  EXPECT_THAT(st.message(), HasSubstr("points_per_profile"));
  st = Parse("views: [{tilt_deg: 75}]\n", &o);
  EXPECT_THAT(st.message(), HasSubstr("views[0].tilt_deg = 75, must be in [-60, 60]"));
  st = Parse("clamps: [{center_mm: [0, 0], size_mm: [1, 0, 1]}]\n", &o);
  EXPECT_THAT(st.message(), HasSubstr("clamps[0].size_mm[1] = 0, must be > 0"));
  // A failed parse leaves the options untouched.
  EXPECT_EQ(o.max_incidence_deg, SensorOptions().max_incidence_deg);
}

TEST(SensorOptions, WrongTypesAndSyntaxAreErrors) {
  SensorOptions o;
  EXPECT_THAT(Parse("standoff_mm: far\n", &o).message(), HasSubstr("standoff_mm = 'far' is not a number"));
  EXPECT_THAT(Parse("table: maybe\n", &o).message(), HasSubstr("table must be true or false"));
  EXPECT_THAT(Parse("standoff_mm: [1\n", &o).message(), HasSubstr("sensor.yaml: line"));
  EXPECT_THAT(Parse("- 1\n- 2\n", &o).message(), HasSubstr("must be a map"));
}

TEST(SensorOptions, YamlRoundTrip) {
  SensorOptions o;
  o.points_per_profile = 123;
  o.range_sigma_mm = 0.0123456789;
  o.views = {{0, 0}, {90, -15}};
  o.clamps = {ClampBox{Eigen::Vector2d(1.5, -2), Eigen::Vector3d(3, 4, 5)}};
  o.table = false;
  SensorOptions back;
  const Status st = Parse(SensorOptionsToYaml(o), &back);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(SensorOptionsToYaml(back), SensorOptionsToYaml(o));
  EXPECT_EQ(back.range_sigma_mm, o.range_sigma_mm);
  EXPECT_EQ(back.views[1].tilt_deg, -15);
  EXPECT_FALSE(back.table);
}

TEST(SensorOptions, LoadNamesMissingFile) {
  SensorOptions o;
  const Status st = LoadSensorOptions(testing::MakeTempDir() + "/none.yaml", &o);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("none.yaml"));
}

// YAML keeps the first of two equal keys and drops the second in silence: refused instead.
TEST(SensorOptions, AKeyGivenTwiceIsAnError) {
  const std::string demo = testing::ReadFile(testing::FixturePath("demo/sensor.yaml"));
  SensorOptions o;
  Status st = Parse(demo + "standoff_mm: 90\n", &o);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("sensor.yaml: line 35: key 'standoff_mm' given twice (first on line 6)"));
  const size_t views = demo.find("  - {rotation_deg: 90");
  st = Parse(demo.substr(0, views) + "  - {rotation_deg: 90, rotation_deg: 45}\n", &o);
  EXPECT_THAT(st.message(), HasSubstr("line 28: key 'views[2].rotation_deg' given twice"));
}

// A stray ',' parses in yaml-cpp 0.7 as an endless run of empty documents (its LoadAll never
// returned): the file is refused, and the read ends.
TEST(SensorOptions, AStrayCommaIsRefusedNotEndless) {
  SensorOptions o;
  for (const char* text : {",\n", "standoff_mm: 150\n,\n", "  ,ron: ]}\n"}) {
    const Status st = Parse(text, &o);
    EXPECT_EQ(st.code(), StatusCode::kInvalidInput) << text;
    EXPECT_THAT(st.message(), HasSubstr("sensor.yaml: line ")) << text;
  }
}

TEST(SensorOptions, ASecondDocumentIsAnError) {
  SensorOptions o;
  const Status st = Parse("standoff_mm: 150\n---\nstandoff_mm: 90\n", &o);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("sensor.yaml: line 3: a second YAML document"));
}

// Noise or speckle beyond the depth of field would write coordinates of any size (1e308 wrote
// non-finite ones); such sensors are refused naming the key.
TEST(SensorOptions, NoiseBeyondTheMeasuringRangeIsRefused) {
  const std::string demo = testing::ReadFile(testing::FixturePath("demo/sensor.yaml"));
  const std::pair<const char*, const char*> cases[] = {
      {"range_sigma_mm: 0.025", "range_sigma_mm: 1e308"},
      {"range_sigma_mm: 0.025", "range_sigma_mm: 80"},
      {"speckle_max_mm: 5", "speckle_max_mm: 81"},
      {"noise_incidence_exponent: 1", "noise_incidence_exponent: 50"},
  };
  for (const auto& [from, to] : cases) {
    std::string yaml = demo;
    yaml.replace(yaml.find(from), std::string(from).size(), to);
    SensorOptions o;
    const Status st = Parse(yaml, &o);
    EXPECT_EQ(st.code(), StatusCode::kInvalidInput) << to;
    EXPECT_THAT(st.message(), HasSubstr(std::string(to).substr(0, std::string(to).find(':')))) << st.message();
  }
}

}  // namespace
}  // namespace cadinspect
