#include "acquisition/scan_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A scan with every optional field, random values over many magnitudes.
Scan RandomScan(size_t n, Rng& rng) {
  Scan scan;
  for (size_t i = 0; i < n; ++i) {
    scan.points.emplace_back(rng.Normal(0, 100), rng.Normal(0, 1e-3), rng.Uniform(-1e4, 1e4));
    scan.normals.push_back(Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized());
    scan.intensity.push_back(static_cast<float>(rng.Uniform(0, 4096)));
    scan.sensor_origins.emplace_back(0.0, -500.0, rng.Uniform(900, 1100));
    scan.extra["confidence"].push_back(rng.Uniform());
  }
  return scan;
}

// Exact equality (NaN == NaN) of every field.
void ExpectSameScan(const Scan& a, const Scan& b) {
  ASSERT_EQ(a.size(), b.size());
  auto same = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    for (int k = 0; k < 3; ++k) {
      if (!(p[k] == q[k] || (std::isnan(p[k]) && std::isnan(q[k])))) return false;
    }
    return true;
  };
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.intensity, b.intensity);
  ASSERT_EQ(a.sensor_origins.size(), b.sensor_origins.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(same(a.points[i], b.points[i])) << i;
    if (!a.normals.empty()) ASSERT_TRUE(same(a.normals[i], b.normals[i])) << i;
    if (!a.sensor_origins.empty()) ASSERT_TRUE(same(a.sensor_origins[i], b.sensor_origins[i])) << i;
  }
  EXPECT_EQ(a.extra, b.extra);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
}

Scan Read(const std::string& path, ScanReadInfo* info = nullptr, LengthUnit units = LengthUnit::kMillimetre) {
  Scan scan;
  ScanReadOptions options;
  options.units = units;
  const Status s = ReadScan(path, options, &scan, info);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return scan;
}

Status ReadError(const std::string& path) {
  Scan scan;
  const Status s = ReadScan(path, ScanReadOptions(), &scan, nullptr);
  EXPECT_FALSE(s.ok()) << path;
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.ToString();
  EXPECT_THAT(s.message(), HasSubstr(path));  // every message names the file
  EXPECT_EQ(scan.size(), 0u);
  return s;
}

TEST(ScanReadOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ScanReadOptions().Check(&error)) << error;
}

TEST(ScanFormat, StringsRoundTrip) {
  for (ScanFormat f : {ScanFormat::kPlyBinary, ScanFormat::kPlyAscii, ScanFormat::kPcdBinary, ScanFormat::kPcdAscii,
                       ScanFormat::kXyz}) {
    ScanFormat back;
    ASSERT_TRUE(FromString(ToString(f), &back));
    EXPECT_EQ(back, f);
  }
  ScanFormat f;
  EXPECT_TRUE(ScanFormatFromPath("a/b.CSV", &f));
  EXPECT_EQ(f, ScanFormat::kXyz);
  EXPECT_FALSE(ScanFormatFromPath("a/b.stl", &f));
}

TEST(ScanIo, EveryFormatRoundTripsExactly) {
  const std::string dir = testing::MakeTempDir();
  const Scan scan = RandomScan(500, testing::TestRng());
  const struct {
    const char* name;
    ScanFormat format;
    ScanWriteOptions options;
    const char* read_format;
  } cases[] = {{"le.ply", ScanFormat::kPlyBinary, {}, "ply-binary-le"},
               {"be.ply", ScanFormat::kPlyBinary, {false, true}, "ply-binary-be"},
               {"a.ply", ScanFormat::kPlyAscii, {}, "ply-ascii"},
               {"b.pcd", ScanFormat::kPcdBinary, {}, "pcd-binary"},
               {"a.pcd", ScanFormat::kPcdAscii, {}, "pcd-ascii"},
               {"s.xyz", ScanFormat::kXyz, {}, "xyz"},
               {"c.csv", ScanFormat::kXyz, {}, "xyz"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir + "/" + c.name;
    ASSERT_TRUE(WriteScan(path, scan, c.format, c.options).ok());
    ScanReadInfo info;
    const Scan back = Read(path, &info);
    EXPECT_EQ(info.format, c.read_format);
    EXPECT_EQ(info.dropped_non_finite, 0u);
    ExpectSameScan(scan, back);
  }
}

TEST(ScanIo, SinglePrecisionStoresFloat32Values) {
  const std::string path = testing::MakeTempDir() + "/f.ply";
  const Scan scan = RandomScan(50, testing::TestRng());
  ASSERT_TRUE(WriteScan(path, scan, ScanFormat::kPlyBinary, {true, false}).ok());
  const Scan back = Read(path);
  ASSERT_EQ(back.size(), scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      // Exactly the float32 rounding of the double: nothing else is lost.
      ASSERT_EQ(back.points[i][k], static_cast<double>(static_cast<float>(scan.points[i][k])));
      ASSERT_EQ(back.normals[i][k], static_cast<double>(static_cast<float>(scan.normals[i][k])));
    }
  }
  EXPECT_EQ(back.extra, scan.extra);  // extras stay float64
}

TEST(ScanIo, OrganisedGridKeepsInvalidCellsInPlyAndPcd) {
  const std::string dir = testing::MakeTempDir();
  Scan grid;
  grid.rows = 3;
  grid.cols = 5;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 5; ++c) grid.points.emplace_back(c, r, (r * 5 + c) % 4 == 0 ? kNaN : 100.0 + r);
  }
  for (ScanFormat f : {ScanFormat::kPlyBinary, ScanFormat::kPlyAscii, ScanFormat::kPcdBinary, ScanFormat::kPcdAscii}) {
    SCOPED_TRACE(ToString(f));
    const std::string path = dir + "/grid" + (f == ScanFormat::kPcdBinary || f == ScanFormat::kPcdAscii ? ".pcd" : ".ply");
    ASSERT_TRUE(WriteScan(path, grid, f).ok());
    ScanReadInfo info;
    const Scan back = Read(path, &info);
    EXPECT_EQ(info.dropped_non_finite, 0u);
    ExpectSameScan(grid, back);
  }
}

TEST(ScanIo, UnitsScaleCoordinatesAndSensorOriginsOnly) {
  const std::string path = testing::MakeTempDir() + "/u.ply";
  Scan scan;
  scan.points = {{1.5, -2.0, 0.25}};
  scan.normals = {{0.0, 0.6, 0.8}};
  scan.sensor_origins = {{0.0, 0.0, -3.0}};
  ASSERT_TRUE(WriteScan(path, scan, ScanFormat::kPlyBinary).ok());
  const Scan cm = Read(path, nullptr, LengthUnit::kCentimetre);
  EXPECT_EQ(cm.points[0], Eigen::Vector3d(15.0, -20.0, 2.5));
  EXPECT_EQ(cm.normals[0], scan.normals[0]);  // directions are unitless
  EXPECT_EQ(cm.sensor_origins[0], Eigen::Vector3d(0.0, 0.0, -30.0));
  const Scan in = Read(path, nullptr, LengthUnit::kInch);
  EXPECT_EQ(in.points[0], Eigen::Vector3d(1.5 * 25.4, -2.0 * 25.4, 0.25 * 25.4));
}

// The fixtures written by fixtures/make_io_fixtures.py: values asserted as written there.
const Eigen::Vector3d kFixturePoints[] = {{1.5, -2.25, 10.0}, {0, 0, 0}, {-7.125, 3.5, 2.0}, {100, 200, 300}, {0.5, 0.25, -0.125}};

TEST(ScanIoFixtures, BigEndianPlyWithExtraProperties) {
  ScanReadInfo info;
  const Scan scan = Read(testing::FixturePath("scans/cloud_binary_be.ply"), &info);
  EXPECT_EQ(info.format, "ply-binary-be");
  ASSERT_EQ(scan.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(scan.points[i], kFixturePoints[i]);
    EXPECT_EQ(scan.extra.at("quality")[i], 10.0 + static_cast<double>(i));
    EXPECT_EQ(scan.extra.at("confidence")[i], 0.25 * static_cast<double>(i));
  }
  Scan without;
  ScanReadOptions options;
  options.keep_extra_properties = false;
  ASSERT_TRUE(ReadScan(testing::FixturePath("scans/cloud_binary_be.ply"), options, &without, nullptr).ok());
  EXPECT_TRUE(without.extra.empty());
}

TEST(ScanIoFixtures, OrganisedPcdKeepsTheNaNCell) {
  const Scan scan = Read(testing::FixturePath("scans/grid_organised.pcd"));
  ASSERT_EQ(scan.rows, 3);
  ASSERT_EQ(scan.cols, 4);
  ASSERT_EQ(scan.size(), 12u);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d& p = scan.points[static_cast<size_t>(r * 4 + c)];
      if (r == 1 && c == 2) {
        EXPECT_TRUE(std::isnan(p.x()));
      } else {
        EXPECT_EQ(p, Eigen::Vector3d(2.0 * c, 2.0 * r, 100.0 + r + 0.5 * c));
        EXPECT_EQ(scan.intensity[static_cast<size_t>(r * 4 + c)], 10.0f * r + c);
      }
    }
  }
}

TEST(ScanIoFixtures, TextFormatsCrLfSemicolonAndCommentHeader) {
  const Scan normals = Read(testing::FixturePath("scans/points_normals_crlf.xyz"));
  ASSERT_EQ(normals.size(), 5u);
  ASSERT_EQ(normals.normals.size(), 5u);
  EXPECT_EQ(normals.points[2], kFixturePoints[2]);
  EXPECT_EQ(normals.normals[4], Eigen::Vector3d(0.6, 0.8, 0.0));

  ScanReadInfo info;
  const Scan semicolon = Read(testing::FixturePath("scans/points_semicolon.csv"), &info);
  ASSERT_EQ(semicolon.size(), 5u);  // the "nan;1;2" row is dropped and counted
  EXPECT_EQ(info.dropped_non_finite, 1u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(semicolon.points[i], kFixturePoints[i]);

  const Scan intensity = Read(testing::FixturePath("scans/points_intensity.asc"));
  ASSERT_EQ(intensity.intensity.size(), 5u);
  EXPECT_EQ(intensity.intensity[3], 3.0f);
  EXPECT_EQ(intensity.points[3], kFixturePoints[3]);
}

TEST(ScanIo, LargeAsciiFilesParseInParallelAndStillNameTheLine) {
  // 70000 items: above the parallel threshold of the ascii PLY reader, and many XYZ chunks.
  const std::string dir = testing::MakeTempDir();
  Scan scan;
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 70000; ++i) scan.points.emplace_back(rng.Normal(), rng.Normal(), rng.Normal());
  for (const char* name : {"big.ply", "big.xyz"}) {
    const std::string path = dir + "/" + name;
    ASSERT_TRUE(WriteScan(path, scan, name[4] == 'p' ? ScanFormat::kPlyAscii : ScanFormat::kXyz).ok());
    ExpectSameScan(scan, Read(path));
    // Break one number: the error names its line whichever chunk it falls in.
    std::string text = testing::ReadFile(path);
    const size_t header_lines = name[4] == 'p' ? 7 : 0;  // ply, format, comment, element, 3 properties
    size_t at = 0;
    for (size_t l = 0; l < header_lines + 65432; ++l) at = text.find('\n', at) + 1;
    text.insert(at, "x");
    WriteBytes(path, text);
    EXPECT_THAT(ReadError(path).message(), HasSubstr(path + ": line " + std::to_string(header_lines + 65433) + ":"));
  }
  // Irregular but valid ascii PLY (two items on one line, a blank line) falls back to tokens.
  std::string irregular = "ply\nformat ascii 1.0\nelement vertex 70000\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n1 2 3 4 5 6\n\n";
  for (int i = 2; i < 70000; ++i) irregular += "7 8 9\n";
  WriteBytes(dir + "/irregular.ply", irregular);
  const Scan back = Read(dir + "/irregular.ply");
  ASSERT_EQ(back.size(), 70000u);
  EXPECT_EQ(back.points[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(back.points[69999], Eigen::Vector3d(7, 8, 9));
}

TEST(ScanIo, LoneCrAndMixedLineEndings) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/mac.xyz", "1 2 3\r4 5 6\r");
  const Scan mac = Read(dir + "/mac.xyz");
  ASSERT_EQ(mac.size(), 2u);
  EXPECT_EQ(mac.points[1], Eigen::Vector3d(4, 5, 6));
  WriteBytes(dir + "/mixed.xyz", "1 2 3\n4 5 6\r7 8 9\n");
  EXPECT_THAT(ReadError(dir + "/mixed.xyz").message(), HasSubstr("line 2: a carriage return inside a line"));
}

TEST(ScanIo, HeaderlessColumnCountsFollowTheDocumentedRule) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/4.xyz", "1 2 3 7\n4 5 6 8\n");
  EXPECT_EQ(Read(dir + "/4.xyz").intensity, (std::vector<float>{7, 8}));
  WriteBytes(dir + "/5.txt", "1\t2\t3\t7\t9\n");
  const Scan five = Read(dir + "/5.txt");
  EXPECT_EQ(five.extra.at("column_4")[0], 7.0);
  EXPECT_EQ(five.extra.at("column_5")[0], 9.0);
  WriteBytes(dir + "/7.asc", "1 2 3 0 0 1 42\n");
  const Scan seven = Read(dir + "/7.asc");
  EXPECT_EQ(seven.normals[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(seven.intensity[0], 42.0f);
}

TEST(ScanIoBadInput, EmptyMissingAndDirectory) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/empty.ply", "");
  EXPECT_THAT(ReadError(dir + "/empty.ply").message(), HasSubstr("empty file"));
  EXPECT_THAT(ReadError(dir + "/missing.xyz").message(), HasSubstr("cannot open"));
  std::filesystem::create_directory(dir + "/folder.ply");
  EXPECT_THAT(ReadError(dir + "/folder.ply").message(), HasSubstr("is a directory"));
}

TEST(ScanIoBadInput, TruncatedBinaryPlyNamesTheLineOfTheElement) {
  const std::string path = testing::MakeTempDir() + "/t.ply";
  WriteBytes(path, "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n" + std::string(120, '\0'));
  const Status s = ReadError(path);
  EXPECT_THAT(s.message(), HasSubstr(path + ": line 3: element 'vertex' declares 1000 items"));
  EXPECT_THAT(s.message(), HasSubstr("only 120 bytes follow"));
}

TEST(ScanIoBadInput, AbsurdCountsInPlyAndPcdFailBeforeAllocating) {
  // 10^12 points would need 24 TB: allocating would throw or take the machine down.
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/huge.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
                                "property float y\nproperty float z\nend_header\n1 2 3\n");
  EXPECT_THAT(ReadError(dir + "/huge.ply").message(), HasSubstr("declares 1000000000000 items"));
  WriteBytes(dir + "/huge.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\nDATA binary\n" + std::string(24, '\0'));
  EXPECT_THAT(ReadError(dir + "/huge.pcd").message(), HasSubstr(": line 8: header declares 1000000000000 points"));
}

TEST(ScanIoBadInput, NonNumericTokensNameTheLine) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/bad.xyz", "# comment\n1 2 3\r\n4 five 6\r\n");
  EXPECT_THAT(ReadError(dir + "/bad.xyz").message(),
              HasSubstr(dir + "/bad.xyz: line 3: column 2 (y): expected a number, found 'five'"));
  WriteBytes(dir + "/short.csv", "1,2,3\n4,5\n");
  EXPECT_THAT(ReadError(dir + "/short.csv").message(), HasSubstr("line 2: expected 3 values, found 2"));
  WriteBytes(dir + "/bad.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA ascii\n1 2 3\n4 x 6\n");
  EXPECT_THAT(ReadError(dir + "/bad.pcd").message(), HasSubstr("line 7: point 1, field 'y': expected a number"));
  WriteBytes(dir + "/bad.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\n1 2 zz\n");
  EXPECT_THAT(ReadError(dir + "/bad.ply").message(), HasSubstr("line 8:"));
}

TEST(ScanIoBadInput, NaNAndInfPointsOfAnUnorganisedCloudAreDroppedAndCounted) {
  const std::string path = testing::MakeTempDir() + "/nan.ply";
  Scan scan;
  scan.points = {{1, 2, 3}, {kNaN, 0, 0}, {4, 5, 6}, {0, std::numeric_limits<double>::infinity(), 0}};
  scan.extra["q"] = {1, 2, 3, 4};
  ASSERT_TRUE(WriteScan(path, scan, ScanFormat::kPlyAscii).ok());
  ScanReadInfo info;
  const Scan back = Read(path, &info);
  EXPECT_EQ(info.dropped_non_finite, 2u);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.points[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(back.extra.at("q"), (std::vector<double>{1, 3}));  // extras follow their points
}

TEST(ScanIoBadInput, ContentThatIsNotTheClaimedFormat) {
  const std::string dir = testing::MakeTempDir();
  const std::string stl = "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n";
  WriteBytes(dir + "/mesh.ply", stl);
  EXPECT_THAT(ReadError(dir + "/mesh.ply").message(), HasSubstr("byte 0: not a PLY file"));
  WriteBytes(dir + "/mesh.pcd", stl);
  EXPECT_THAT(ReadError(dir + "/mesh.pcd").message(), HasSubstr("line 1: not a PCD header line"));
  WriteBytes(dir + "/binary.xyz", std::string("\x01\x02\x00\x00", 4));
  EXPECT_THAT(ReadError(dir + "/binary.xyz").message(), HasSubstr("byte 0: binary data"));
  WriteBytes(dir + "/c.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA binary_compressed\n12345678");
  EXPECT_THAT(ReadError(dir + "/c.pcd").message(), HasSubstr("line 5: PCD DATA binary_compressed is not supported"));
}

TEST(ScanIoWrite, FailuresLeaveNoFileBehind) {
  const std::string dir = testing::MakeTempDir();
  Scan scan;
  scan.points = {{1, 2, 3}, {4, 5, 6}};
  scan.normals = {{0, 0, 1}};  // one normal for two points
  const Status s = WriteScan(dir + "/bad.ply", scan, ScanFormat::kPlyBinary);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("1 normals for 2 points"));
  scan.normals.clear();
  scan.extra["two words"] = {1, 2};
  EXPECT_EQ(WriteScan(dir + "/bad.ply", scan, ScanFormat::kPlyBinary).code(), StatusCode::kInvalidArgument);
  scan.extra.clear();
  EXPECT_EQ(WriteScan(dir + "/no/such/dir/x.ply", scan, ScanFormat::kPlyBinary).code(), StatusCode::kInvalidInput);
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // neither the file nor a temporary
}

}  // namespace
}  // namespace cadinspect
