#include "acquisition/truth_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

ScanTruth SampleTruth() {
  ScanTruth t;
  t.cad_from_scan = RigidTransform::FromTranslationEulerDeg({1.5, -2.25, 30.125}, {10, -20, 135});
  t.seed = 42;
  t.cad_path = "part.igs";
  t.defects_yaml = "defects: []\n";
  t.sensor_yaml = "standoff_mm: 150\n";
  PointTruth a;
  a.face_id = 3;
  a.true_deviation_mm = 0.2999994;
  a.measured_deviation_mm = -0.0123456;
  a.foot_in_cad = {12.5, -3.000001, 7.25};
  a.view = 1;
  PointTruth b;  // an outlier: NaN deviations and foot
  b.kind = PointKind::kSpeckle;
  PointTruth c;
  c.kind = PointKind::kClutter;
  t.points = {a, b, c, a};
  return t;
}

TEST(TruthIo, KindNamesRoundTrip) {
  for (PointKind k : {PointKind::kSurface, PointKind::kSpeckle, PointKind::kMultipath, PointKind::kClutter}) {
    PointKind back;
    ASSERT_TRUE(FromString(ToString(k), &back));
    EXPECT_EQ(back, k);
  }
  PointKind k;
  EXPECT_FALSE(FromString("ghost", &k));
}

TEST(TruthIo, RoundTripsPoseAndPoints) {
  const std::string dir = testing::MakeTempDir();
  const ScanTruth t = SampleTruth();
  ASSERT_TRUE(WriteScanTruth(dir + "/truth.json", t).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/truth.csv"));
  ScanTruth back;
  const Status st = ReadScanTruth(dir + "/truth.json", &back);
  ASSERT_TRUE(st.ok()) << st.ToString();
  // The pose is written with shortest round-trip doubles: exact.
  EXPECT_THAT(back.cad_from_scan.Matrix(), EigenNear(t.cad_from_scan.Matrix(), 1e-15));
  EXPECT_EQ(back.seed, 42u);
  EXPECT_EQ(back.cad_path, "part.igs");
  EXPECT_EQ(back.defects_yaml, t.defects_yaml);
  ASSERT_EQ(back.points.size(), 4u);
  EXPECT_EQ(back.points[0].face_id, 3);
  EXPECT_EQ(back.points[0].view, 1);
  // Per-point values carry 6 decimals: a rounding error of at most 0.5 nm.
  EXPECT_NEAR(back.points[0].true_deviation_mm, 0.2999994, 5e-7);
  EXPECT_NEAR(back.points[0].measured_deviation_mm, -0.0123456, 5e-7);
  EXPECT_THAT(back.points[0].foot_in_cad, EigenNear(t.points[0].foot_in_cad, 5e-7));
  EXPECT_EQ(back.points[1].kind, PointKind::kSpeckle);
  EXPECT_EQ(back.points[1].face_id, 0);
  EXPECT_TRUE(std::isnan(back.points[1].true_deviation_mm));
  EXPECT_TRUE(std::isnan(back.points[2].foot_in_cad.x()));
  EXPECT_EQ(back.points[2].kind, PointKind::kClutter);
  EXPECT_DOUBLE_EQ(back.OutlierFraction(), 0.5);
}

TEST(TruthIo, FilesFollowTheOutputContract) {
  const std::string dir = testing::MakeTempDir();
  ASSERT_TRUE(WriteScanTruth(dir + "/t.json", SampleTruth()).ok());
  const std::string json = testing::ReadFile(dir + "/t.json");
  EXPECT_THAT(json, HasSubstr("\"cad_from_scan\": ["));
  EXPECT_THAT(json, HasSubstr("\"points_csv\": \"t.csv\""));
  const std::string csv = testing::ReadFile(dir + "/t.csv");
  EXPECT_THAT(csv, StartsWith("index,face_id,true_deviation_mm,"));
  EXPECT_THAT(csv, HasSubstr("\n0,3,0.299999,-0.012346,surface,12.500000,-3.000001,7.250000,1\n"));
  EXPECT_THAT(csv, HasSubstr("\n1,0,nan,nan,speckle,nan,nan,nan,0\n"));
}

TEST(TruthIo, SameTruthGivesIdenticalBytes) {
  // Two folders: MakeTempDir() is one folder per test (a second call empties it).
  const std::string dir = testing::MakeTempDir(), a = dir + "/a", b = dir + "/b";
  std::filesystem::create_directories(a);
  std::filesystem::create_directories(b);
  ASSERT_TRUE(WriteScanTruth(a + "/truth.json", SampleTruth()).ok());
  ASSERT_TRUE(WriteScanTruth(b + "/truth.json", SampleTruth()).ok());
  EXPECT_EQ(testing::ReadFile(a + "/truth.json"), testing::ReadFile(b + "/truth.json"));
  EXPECT_EQ(testing::ReadFile(a + "/truth.csv"), testing::ReadFile(b + "/truth.csv"));
}

TEST(TruthIo, AcceptsFlatMatrix) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/p.csv") << "index,face_id,true_deviation_mm\n";
  std::ofstream(dir + "/p.json") << R"({"cad_from_scan": [1,0,0,5, 0,1,0,6, 0,0,1,7, 0,0,0,1], "points_csv": "p.csv"})";
  ScanTruth t;
  // A three-column CSV is a valid header but the rows carry nine columns; none here.
  const Status st = ReadScanTruth(dir + "/p.json", &t);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_THAT(t.cad_from_scan.translation(), EigenNear(Eigen::Vector3d(5, 6, 7), 0.0));
  EXPECT_TRUE(t.points.empty());
}

TEST(TruthIo, BadFilesNameFileAndLine) {
  const std::string dir = testing::MakeTempDir();
  ASSERT_TRUE(WriteScanTruth(dir + "/truth.json", SampleTruth()).ok());
  ScanTruth t;
  std::string csv = testing::ReadFile(dir + "/truth.csv");
  csv.replace(csv.find("speckle"), 7, "ghost");
  std::ofstream(dir + "/truth.csv", std::ios::trunc) << csv;
  Status st = ReadScanTruth(dir + "/truth.json", &t);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(st.message(), HasSubstr("truth.csv: line 3: kind must be"));
  std::ofstream(dir + "/bad.json") << R"({"cad_from_scan": [[1,0,0]], "points_csv": "truth.csv"})";
  EXPECT_THAT(ReadScanTruth(dir + "/bad.json", &t).message(), HasSubstr("\"cad_from_scan\" must be a 4x4 matrix"));
  std::ofstream(dir + "/broken.json") << "{\"cad_from_scan\": ";
  EXPECT_THAT(ReadScanTruth(dir + "/broken.json", &t).message(), HasSubstr("broken.json: byte"));
  EXPECT_EQ(WriteScanTruth(dir + "/x.csv", SampleTruth()).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cadinspect
