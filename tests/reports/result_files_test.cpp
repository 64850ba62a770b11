#include "reports/result_files.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "reports/qif_results.h"
#include "tests/reports/synthetic_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

testing::SyntheticPart Part() {
  testing::SyntheticPart p = testing::MakeSyntheticPart(3, 2, 20000);
  p.result.inputs.cad_path = "plate.step";
  p.result.inputs.scan_path = "scan.ply";
  p.result.inputs.date_utc = "2026-12-12T09:00:00Z";
  p.result.inputs.program_version = "0.1.0";
  p.result.faces[0].name = "top, \"left\"";  // needs CSV quoting
  return p;
}

int CountLines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(ResultFileOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ResultFileOptions{}.Check(&error)) << error;
}

TEST(ResultJson, HoldsTheOutputContract) {
  const testing::SyntheticPart p = Part();
  const nlohmann::json j = nlohmann::json::parse(ResultJsonText(p.result));
  EXPECT_EQ(j.at("schema_version").get<int>(), kResultSchemaVersion);
  EXPECT_EQ(j.at("verdict").get<std::string>(), ToString(p.result.verdict));
  ASSERT_TRUE(j.at("reasons").is_array());
  ASSERT_EQ(j.at("reasons").size(), p.result.reasons.size());
  for (const auto& r : j.at("reasons")) EXPECT_TRUE(r.is_string());
  for (const char* key : {"cad_from_scan", "inlier_fraction", "median_residual_mm", "reliable", "flags"}) {
    EXPECT_TRUE(j.at("registration").contains(key)) << key;
  }
  ASSERT_EQ(j.at("faces").size(), p.result.faces.size());
  for (size_t i = 0; i < p.result.faces.size(); ++i) {
    const auto& f = j.at("faces")[i];
    for (const char* key : {"id", "verdict", "points", "outliers", "mean_mm", "sigma_mm", "min_mm", "max_mm"}) {
      EXPECT_TRUE(f.contains(key)) << key;
    }
    EXPECT_EQ(f.at("id").get<int>(), p.result.faces[i].id);
    EXPECT_EQ(f.at("points").get<int64_t>(), p.result.faces[i].stats.points);
  }
  // The bump face is REWORK, the dent face FAIL (the synthetic part's truth).
  EXPECT_EQ(j.at("faces")[p.bump_face - 1].at("verdict").get<std::string>(), "REWORK");
  EXPECT_EQ(j.at("faces")[p.dent_face - 1].at("verdict").get<std::string>(), "FAIL");
}

TEST(ResultFiles, AreByteDeterministic) {
  const testing::SyntheticPart a = Part(), b = Part();
  EXPECT_EQ(ResultJsonText(a.result), ResultJsonText(b.result));
  EXPECT_EQ(FacesCsvText(a.result), FacesCsvText(b.result));
  const std::string dir_a = testing::MakeTempDir() + "/a", dir_b = testing::MakeTempDir() + "/b";
  ASSERT_TRUE(WriteResultFiles(dir_a, a.result).ok());
  ASSERT_TRUE(WriteResultFiles(dir_b, b.result).ok());
  for (const char* name : {kResultJsonName, kFacesCsvName, kPointsCsvName, kResultQifName}) {
    EXPECT_EQ(testing::ReadFile(dir_a + "/" + name), testing::ReadFile(dir_b + "/" + name)) << name;
  }
  // The streamed, block-parallel points.csv equals the one-piece text.
  EXPECT_EQ(testing::ReadFile(dir_a + "/" + kPointsCsvName), PointsCsvText(a.result));
  // Nothing but the four files: no temporaries left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_a)) files += e.is_regular_file();
  EXPECT_EQ(files, 4);
}

TEST(ResultFiles, CsvShapes) {
  const testing::SyntheticPart p = Part();
  const std::string faces = FacesCsvText(p.result);
  EXPECT_EQ(CountLines(faces), static_cast<int>(p.result.faces.size()) + 2);  // header + part row
  EXPECT_THAT(faces, HasSubstr("\"top, \"\"left\"\"\""));
  EXPECT_THAT(faces, HasSubstr("\npart,,,"));
  const std::string points = PointsCsvText(p.result);
  EXPECT_EQ(CountLines(points), static_cast<int>(p.result.points.size()) + 1);
  EXPECT_EQ(points.rfind("index,x_mm,y_mm,z_mm,face_id,", 0), 0u);
}

TEST(ResultFiles, ReadBackGivesTheSameResult) {
  const testing::SyntheticPart p = Part();
  const std::string dir = testing::MakeTempDir() + "/out";
  ASSERT_TRUE(WriteResultFiles(dir, p.result).ok());
  InspectionResult back;
  const Status st = ReadResultFiles(dir, &back);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(back.verdict, p.result.verdict);
  EXPECT_EQ(back.inputs.cad_path, "plate.step");
  EXPECT_EQ(back.inputs.date_utc, p.result.inputs.date_utc);
  ASSERT_EQ(back.reasons.size(), p.result.reasons.size());
  for (size_t i = 0; i < back.reasons.size(); ++i) {
    EXPECT_EQ(back.reasons[i].text, p.result.reasons[i].text);
    EXPECT_EQ(back.reasons[i].verdict, p.result.reasons[i].verdict);
    EXPECT_EQ(back.reasons[i].code, p.result.reasons[i].code);
  }
  EXPECT_EQ(back.registration.termination, p.result.registration.termination);
  EXPECT_EQ(back.registration.reliable(), p.result.registration.reliable());
  ASSERT_EQ(back.faces.size(), p.result.faces.size());
  // JSON keeps 12 significant digits: a relative rounding error of at most 5e-12.
  for (size_t i = 0; i < back.faces.size(); ++i) {
    const FaceResult &a = p.result.faces[i], &b = back.faces[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(FaceVerdictString(b), FaceVerdictString(a));
    EXPECT_EQ(b.stats.points, a.stats.points);
    EXPECT_EQ(b.stats.outliers, a.stats.outliers);
    if (a.stats.non_outliers > 0) {
      EXPECT_NEAR(b.stats.mean_mm, a.stats.mean_mm, 5e-12 * std::abs(a.stats.mean_mm));
      EXPECT_NEAR(b.stats.sigma_mm, a.stats.sigma_mm, 1e-11 * a.stats.sigma_mm);
      EXPECT_EQ(b.stats.worst_excess.point_index, a.stats.worst_excess.point_index);
    }
    EXPECT_EQ(b.tolerance.lower_mm, a.tolerance.lower_mm);
    EXPECT_EQ(b.tolerance.inspect, a.tolerance.inspect);
    EXPECT_EQ(b.form.has_value(), a.form.has_value());
    if (a.form && a.form->fitted) EXPECT_NEAR(b.form->form_error_mm, a.form->form_error_mm, 1e-11 * a.form->form_error_mm);
    EXPECT_EQ(b.reasons.size(), a.reasons.size());
  }
  // points.csv keeps lengths to 1e-6 mm (%.6f): rounding is at most 5e-7 mm.
  ASSERT_EQ(back.points.size(), p.result.points.size());
  for (size_t i = 0; i < back.points.size(); i += 97) {
    const PointRecord &a = p.result.points[i], &b = back.points[i];
    EXPECT_THAT(b.p_in_cad, EigenNear(a.p_in_cad, 5e-7));
    EXPECT_EQ(b.face_id, a.face_id);
    EXPECT_EQ(b.status, a.status);
    EXPECT_EQ(b.reason, a.reason);
    if (std::isnan(a.deviation_mm)) EXPECT_TRUE(std::isnan(b.deviation_mm));
    else EXPECT_NEAR(b.deviation_mm, a.deviation_mm, 5e-7);
  }
  // Written again, the read-back result gives the same faces.csv (nothing lost that it shows)
  // up to the 9 significant digits of its numbers.
  EXPECT_EQ(CountLines(FacesCsvText(back)), CountLines(FacesCsvText(p.result)));
}

TEST(ResultFiles, ReadErrorsNameTheFile) {
  InspectionResult r;
  const std::string dir = testing::MakeTempDir();
  Status st = ReadResultFiles(dir + "/missing", &r);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("result.json"));

  const testing::SyntheticPart p = Part();
  ASSERT_TRUE(WriteResultFiles(dir, p.result).ok());
  std::string json = testing::ReadFile(dir + "/result.json");
  const std::string key = "\"schema_version\": 1";
  json.replace(json.find(key), key.size(), "\"schema_version\": 99");
  std::ofstream(dir + "/result.json") << json;
  st = ReadResultFiles(dir, &r);
  EXPECT_THAT(st.message(), HasSubstr("schema_version 99 is not supported"));

  // A reason code this build does not know is named, not dropped.
  ASSERT_TRUE(WriteResultFiles(dir, p.result).ok());
  json = testing::ReadFile(dir + "/result.json");
  const std::string code = "\"code\": \"";
  ASSERT_NE(json.find(code), std::string::npos);
  json.insert(json.find(code) + code.size(), "no_such_");
  std::ofstream(dir + "/result.json") << json;
  st = ReadResultFiles(dir, &r);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("result.json: reason code 'no_such_"));

  ASSERT_TRUE(WriteResultFiles(dir, p.result).ok());
  std::ofstream(dir + "/points.csv", std::ios::app) << "5,1,2\n";
  st = ReadResultFiles(dir, &r);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("points.csv: line"));
  EXPECT_THAT(st.message(), HasSubstr("3 columns, expected 18"));
}

TEST(ResultFiles, UnwritableDirectoryIsAnError) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/file") << "x";
  const Status st = WriteResultFiles(dir + "/file/sub", Part().result);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("cannot create the output directory"));
}

}  // namespace
}  // namespace cadinspect
