// Scan files whose header disagrees with the bytes present (an edited count, inserted or
// appended data, a repeated header line or field): each is refused naming the place, instead
// of reading garbage or ignoring data. Every input is a fixture edited here.
#include <filesystem>
#include <fstream>

#include "acquisition/scan_io.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

std::string Fixture(const std::string& name) { return testing::ReadFile(testing::FixturePath("scans/" + name)); }

// Writes bytes to a fresh file of the test and returns its path.
std::string Write(const std::string& name, const std::string& bytes) {
  const std::string path = testing::MakeTempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// text with its first `from` replaced by `to`.
std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The read fails naming the file and `where`, and leaves the scan empty.
void ExpectRefused(const std::string& path, const std::string& where) {
  Scan scan;
  const Status s = ReadScan(path, ScanReadOptions(), &scan, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << path;
  EXPECT_EQ(s.message().rfind(path + ": ", 0), 0u) << s.message();  // names the file first
  EXPECT_THAT(s.message(), HasSubstr(where));
  EXPECT_EQ(scan.size(), 0u);
}

TEST(ScanIoHostile, TheFixturesReadCleanly) {
  for (const char* name : {"cloud_binary_be.ply", "grid_organised.pcd", "points_semicolon.csv", "points_intensity.asc"}) {
    Scan scan;
    const Status s = ReadScan(testing::FixturePath(std::string("scans/") + name), ScanReadOptions(), &scan, nullptr);
    EXPECT_TRUE(s.ok()) << s.ToString();
    EXPECT_GT(scan.size(), 0u) << name;
  }
}

// The 5-point binary PLY: a 194-byte header and 5 records of 21 bytes (float x y z, uchar,
// double).
TEST(ScanIoHostile, BinaryPlyWithDataBeyondItsCounts) {
  const std::string ply = Fixture("cloud_binary_be.ply");
  const size_t body = ply.find("end_header\n") + 11;
  // Bytes inserted after the header: without the check they shift every coordinate.
  ExpectRefused(Write("inserted.ply", ply.substr(0, body) + std::string(1000, 'x') + ply.substr(body)),
                "byte " + std::to_string(ply.size()) + ": 1000 bytes of data follow element 'vertex'");
  ExpectRefused(Write("appended.ply", ply + "trailing"), "byte " + std::to_string(ply.size()) + ": 8 bytes of data follow");
  // A count edited to 0 (or down) with the data still there.
  ExpectRefused(Write("zero.ply", Edit(ply, "element vertex 5", "element vertex 0")), "byte " + std::to_string(body) + ": 105 bytes");
  ExpectRefused(Write("four.ply", Edit(ply, "element vertex 5", "element vertex 4")), "bytes of data follow element 'vertex'");
}

// No points at all (count 0, no data): an empty scan, its fields decoded into nothing (a
// sanitizer finding: the decoder was pointed at an offset from a null array).
TEST(ScanIoHostile, PlyWithoutPointsReadsEmpty) {
  const std::string ply = Fixture("cloud_binary_be.ply");
  const std::string header = ply.substr(0, ply.find("end_header\n") + 11);
  Scan scan;
  const Status s = ReadScan(Write("none.ply", Edit(header, "element vertex 5", "element vertex 0")), ScanReadOptions(), &scan, nullptr);
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(scan.size(), 0u);
}

TEST(ScanIoHostile, PlyHeaderRepeats) {
  const std::string ply = Fixture("cloud_binary_be.ply");
  ExpectRefused(Write("twice.ply", Edit(ply, "property float y\n", "property float x\n")),
                "line 6: property 'x' of element 'vertex' declared twice");
  ExpectRefused(Write("alias.ply", Edit(Edit(ply, "uchar quality", "uchar nx"), "double confidence", "double normal_x")),
                "line 4: element 'vertex': field 'normal_x' (number 5) repeats 'nx', the same field");
  ExpectRefused(Write("format.ply", Edit(ply, "comment five", "format ascii 1.0\ncomment five")), "line 3: a second 'format' line");
}

// A mesh read as a scan: `element face 0` with the faces still in the file is refused, not
// read as a point cloud with its faces ignored.
TEST(ScanIoHostile, AsciiPlyWithRowsBeyondItsCounts) {
  const std::string mesh = testing::ReadFile(testing::FixturePath("meshes/cube_faces_ascii.ply"));
  ExpectRefused(Write("faces0.ply", Edit(mesh, "element face 6", "element face 0")),
                "line 20: 72 bytes of data follow element 'face'");
  Scan scan;  // the untouched mesh reads as the cloud of its 8 vertices
  ASSERT_TRUE(ReadScan(Write("cube.ply", mesh), ScanReadOptions(), &scan, nullptr).ok());
  EXPECT_EQ(scan.size(), 8u);
}

TEST(ScanIoHostile, PcdCountsAgainstTheBytesPresent) {
  const std::string pcd = Fixture("grid_organised.pcd");
  // COUNT 1111111111 would build a table of a billion values before the size check.
  ExpectRefused(Write("count.pcd", Edit(pcd, "COUNT 1 1 1 1", "COUNT 1 1 1 1111111111")),
                "line 6: one point has 1111111114 values");
  ExpectRefused(Write("overflow.pcd", Edit(Edit(pcd, "COUNT 1 1 1 1", "COUNT 1 1 1 18446744073709551615"), "SIZE 4 4 4 4", "SIZE 4 4 4 8")),
                "line 6: PCD field 'intensity': COUNT 18446744073709551615 overflows");
  ExpectRefused(Write("width0.pcd", Edit(Edit(pcd, "WIDTH 4", "WIDTH 0"), "POINTS 12", "POINTS 0")),
                "line 10: the header declares 0 points (WIDTH 0, HEIGHT 3) but");
  ExpectRefused(Write("rows.pcd", pcd + "8 8 8 8\n"), "line 24: data after the 12 points the header declares: '8'");
  ExpectRefused(Write("height.pcd", Edit(Edit(pcd, "HEIGHT 3", "HEIGHT 2"), "POINTS 12", "POINTS 8")),
                "line 20: data after the 8 points");
}

TEST(ScanIoHostile, PcdHeaderRepeats) {
  const std::string pcd = Fixture("grid_organised.pcd");
  ExpectRefused(Write("fields.pcd", Edit(pcd, "SIZE", "FIELDS a b c d\nSIZE")), "line 4: a second FIELDS line (the first is line 3)");
  ExpectRefused(Write("width.pcd", Edit(pcd, "HEIGHT 3", "WIDTH 4\nHEIGHT 3")), "line 8: a second WIDTH line (the first is line 7)");
  ExpectRefused(Write("x.pcd", Edit(pcd, "FIELDS x y z intensity", "FIELDS x y z x")), "line 3: PCD FIELDS: field 'x' (number 4) repeats field 1");
}

TEST(ScanIoHostile, BinaryPcdWithBytesBeyondItsPoints) {
  Scan scan;
  ASSERT_TRUE(ReadScan(testing::FixturePath("scans/grid_organised.pcd"), ScanReadOptions(), &scan, nullptr).ok());
  const std::string path = testing::MakeTempDir() + "/binary.pcd";
  ASSERT_TRUE(WriteScan(path, scan, ScanFormat::kPcdBinary).ok());
  const std::string pcd = testing::ReadFile(path);
  ExpectRefused(Write("appended.pcd", pcd + std::string(7, '\0')), "byte " + std::to_string(pcd.size()) + ": 7 bytes of data follow the 12 points");
}

TEST(ScanIoHostile, XyzHeaderRepeats) {
  const std::string asc = Fixture("points_intensity.asc");
  ExpectRefused(Write("y.asc", Edit(asc, "//X,Y,Z,Intensity", "//X,Y,Z,y")), "line 2: header: field 'y' (number 4) repeats 'Y', the same field");
  ExpectRefused(Write("h.csv", "x;y;z;x\n1;2;3;4\n"),
                "line 1: header: field 'x' (number 4) repeats field 1");
}

}  // namespace
}  // namespace cadinspect
