// Manifest and scan setup reading: both formats, paths relative to the manifest, bad rows
// with their lines, whole-file errors.
#include "app/batch_manifest.h"

#include <fstream>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

TEST(BatchManifest, CsvRowsWithQuotesCommentsAndRelativePaths) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/m.csv") << "# parts of shift 1\n"
                                   "scan, serial ,cad,tolerances,setup\n"
                                   "scans/a.ply,SN-1,part.igs,/abs/tol.yaml,\n"
                                   "\n"
                                   "\"scans/b, second.ply\",\"SN \"\"2\"\"\",part.igs,tol.yaml,setup.yaml\r\n"
                                   "scans/c.ply,SN-1,part.igs,tol.yaml,\n"
                                   "scans/d.ply,,part.igs,tol.yaml\n"
                                   "scans/e.ply,SN-5,part.igs,tol.yaml,,extra\n";
  std::vector<ManifestRow> rows;
  std::vector<ManifestProblem> problems;
  ASSERT_TRUE(ReadManifest(dir + "/m.csv", &rows, &problems).ok());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].serial, "SN-1");
  EXPECT_EQ(rows[0].line, 3);
  EXPECT_EQ(rows[0].index, 0);
  EXPECT_EQ(rows[0].scan_path, dir + "/scans/a.ply");
  EXPECT_EQ(rows[0].tolerance_path, "/abs/tol.yaml");
  EXPECT_EQ(rows[0].setup_path, "");
  EXPECT_EQ(rows[1].serial, "SN \"2\"");
  EXPECT_EQ(rows[1].scan_path, dir + "/scans/b, second.ply");
  EXPECT_EQ(rows[1].setup_path, dir + "/setup.yaml");
  EXPECT_EQ(rows[1].index, 1);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].line, 6);
  EXPECT_THAT(problems[0].message, HasSubstr("m.csv: line 6: serial 'SN-1' is already on line 3"));
  EXPECT_EQ(problems[1].line, 7);
  EXPECT_THAT(problems[1].message, HasSubstr("line 7: missing serial"));
  EXPECT_EQ(problems[2].index, 4);
  EXPECT_THAT(problems[2].message, HasSubstr("line 8: 6 fields, the header has 5"));
}

TEST(BatchManifest, YamlRowsKeepTheirLines) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/m.yaml") << "parts:\n"
                                    "  - {serial: A1, scan: a.ply, cad: p.igs, tolerances: t.yaml}\n"
                                    "  - serial: A2\n"
                                    "    scan: b.ply\n"
                                    "    cad: p.igs\n"
                                    "    tolerance: t.yaml\n"
                                    "  - {serial: A3, scan: c.ply, cad: p.igs}\n";
  std::vector<ManifestRow> rows;
  std::vector<ManifestProblem> problems;
  ASSERT_TRUE(ReadManifest(dir + "/m.yaml", &rows, &problems).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].serial, "A1");
  EXPECT_EQ(rows[0].line, 2);
  EXPECT_EQ(rows[0].cad_path, dir + "/p.igs");
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_THAT(problems[0].message, HasSubstr("m.yaml: line 3: unknown key 'tolerance'"));
  EXPECT_THAT(problems[1].message, HasSubstr("m.yaml: line 7: missing tolerances"));
}

TEST(BatchManifest, WholeFileErrors) {
  const std::string dir = testing::MakeTempDir();
  std::vector<ManifestRow> rows;
  std::vector<ManifestProblem> problems;
  Status s = ReadManifest(dir + "/none.csv", &rows, &problems);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), HasSubstr("none.csv"));
  std::ofstream(dir + "/h.csv") << "serial,scan,cad\n";
  s = ReadManifest(dir + "/h.csv", &rows, &problems);
  EXPECT_THAT(s.message(), HasSubstr("h.csv: line 1: the header lacks tolerances"));
  std::ofstream(dir + "/y.yaml") << "parts: [\n";
  s = ReadManifest(dir + "/y.yaml", &rows, &problems);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), HasSubstr("y.yaml"));
}

TEST(BatchManifest, ScanSetup) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/s.yaml") << "units: cm\naligned: true\nseed: 7\n";
  ScanSetup setup;
  ASSERT_TRUE(LoadScanSetup(dir + "/s.yaml", &setup).ok());
  EXPECT_EQ(setup.scan_units, LengthUnit::kCentimetre);
  EXPECT_EQ(setup.cad_units, LengthUnit::kMillimetre);
  EXPECT_TRUE(setup.aligned);
  EXPECT_EQ(setup.seed, 7u);
  std::ofstream(dir + "/bad.yaml") << "units: mm\nunit: cm\n";
  const Status s = LoadScanSetup(dir + "/bad.yaml", &setup);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), HasSubstr("bad.yaml"));
  EXPECT_THAT(s.message(), HasSubstr("unit"));
  EXPECT_FALSE(IsUsableSerial(".."));
  EXPECT_FALSE(IsUsableSerial("a\\b"));
  EXPECT_TRUE(IsUsableSerial("SN 0001-A"));
}

}  // namespace
}  // namespace cadinspect
