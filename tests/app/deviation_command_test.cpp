// `cadinspect deviation`: the dev.csv contract, run through the real binary on a
// STEP part with known geometry.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

// testing::RunCommand re-creates (empties) MakeTempDir() of the current test for its captured
// output, so input files live in a sibling directory of their own.
std::string DataDir() {
  const std::string dir = testing::MakeTempDir() + "_data";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

testing::CommandResult Deviation(const std::string& args) {
  return testing::RunCommand(testing::CadinspectBinary() + " deviation " + args);
}

struct Row {
  long index = -1;
  int face_id = -1;
  std::string distance;  // empty when no face
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();
};

std::vector<Row> ReadCsv(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    while (f.size() < 8) f.push_back("");
    Row r;
    r.index = std::stol(f[0]);
    r.face_id = std::stoi(f[1]);
    r.distance = f[2];
    if (!f[3].empty()) r.foot = {std::stod(f[3]), std::stod(f[4]), std::stod(f[5])};
    rows.push_back(r);
  }
  return rows;
}

// Box [0,40] x [0,30] x [0,20] with a hole of radius 6 along z at (20, 15). Each point has a
// known nearest face and signed distance (+ outside the material, in the hole too).
struct Probe {
  Eigen::Vector3d p;
  double distance;  // NaN: beyond --max-distance
  Eigen::Vector3d foot;
};

std::vector<Probe> Probes(double scale) {
  const Eigen::Vector3d axis(20, 15, 0);
  std::vector<Probe> probes = {
      {{5, 5, 20.75}, 0.75, {5, 5, 20}},     // above the top face
      {{5, 5, 19.5}, -0.5, {5, 5, 20}},      // inside, under the top face
      {{-0.25, 12, 9}, 0.25, {0, 12, 9}},    // beside the x = 0 face
      {{100, 100, 100}, std::nan(""), {}},   // far away
  };
  for (int k = 0; k < 8; ++k) {  // in the hole (outside the material) and in the wall around it
    const double a = 0.7 * k, d = (k % 2 ? 0.4 : -0.3);
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0);
    probes.push_back({axis + (6 - d) * dir + Eigen::Vector3d(0, 0, 4 + k), d, axis + 6 * dir + Eigen::Vector3d(0, 0, 4 + k)});
  }
  for (Probe& pr : probes) pr.p /= scale;
  return probes;
}

std::string WriteScan(const std::string& dir, const std::vector<Probe>& probes) {
  const std::string path = dir + "/scan.xyz";
  std::ofstream out(path);
  out.precision(17);
  for (const Probe& pr : probes) out << pr.p.x() << " " << pr.p.y() << " " << pr.p.z() << "\n";
  return path;
}

void ExpectMatchesProbes(const std::string& csv, const std::vector<Probe>& probes) {
  std::string header;
  const std::vector<Row> rows = ReadCsv(csv, &header);
  EXPECT_EQ(header, "index,face_id,signed_distance_mm,foot_x,foot_y,foot_z,u,v");
  ASSERT_EQ(rows.size(), probes.size());  // one row per input point, in file order
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].index, static_cast<long>(k));
    if (std::isnan(probes[k].distance)) {
      EXPECT_EQ(rows[k].face_id, 0) << "row " << k;
      EXPECT_TRUE(rows[k].distance.empty()) << "row " << k;
      continue;
    }
    ASSERT_GT(rows[k].face_id, 0) << "row " << k;
    // Planes and the cylinder are exact in STEP; the CSV has 1e-9 mm resolution, the
    // projection is exact to 1e-9 mm and the STEP round trip keeps 15 digits: 1e-8 mm.
    EXPECT_NEAR(std::stod(rows[k].distance), probes[k].distance, 1e-8) << "row " << k;
    EXPECT_THAT(rows[k].foot, EigenNear(probes[k].foot, 1e-8)) << "row " << k;
  }
}

TEST(DeviationCommand, SignedDistancesToAStepPart) {
  const std::string dir = DataDir();
  const std::string step = dir + "/box_with_hole.step";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), step));
  const std::vector<Probe> probes = Probes(1.0);
  const auto r = Deviation("--cad " + step + " --scan " + WriteScan(dir, probes) + " --out " + dir +
                           "/dev.csv --max-distance 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(std::to_string(probes.size()) + " points"));
  ExpectMatchesProbes(dir + "/dev.csv", probes);
}

// With a model cache (what a user's run has, $HOME/.cache/cadinspect by default) the second
// run loads the STEP part from it and writes the same CSV byte for byte.
TEST(DeviationCommand, SecondRunLoadsTheModelFromTheCache) {
  const std::string dir = DataDir();
  const std::string step = dir + "/box_with_hole.step";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), step));
  const std::vector<Probe> probes = Probes(1.0);
  const std::string scan = WriteScan(dir, probes);
  const std::string run = "CADINSPECT_CACHE_DIR=" + dir + "/cache " + testing::CadinspectBinary() +
                          " deviation --cad " + step + " --scan " + scan + " --max-distance 5 --out " + dir;
  const auto first = testing::RunCommand(run + "/first.csv");
  const auto second = testing::RunCommand(run + "/second.csv");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_THAT(first.out, ::testing::Not(HasSubstr("model cache")));
  EXPECT_THAT(second.out, HasSubstr("(model cache)"));
  EXPECT_EQ(testing::ReadFile(dir + "/first.csv"), testing::ReadFile(dir + "/second.csv"));
  ExpectMatchesProbes(dir + "/second.csv", probes);
}

TEST(DeviationCommand, ScanUnitsAreHonoured) {
  const std::string dir = DataDir();
  const std::string step = dir + "/box_with_hole.step";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), step));
  const std::vector<Probe> probes_cm = Probes(10.0);  // coordinates written in cm
  const auto r = Deviation("--cad " + step + " --scan " + WriteScan(dir, probes_cm) + " --out " + dir +
                           "/dev.csv --max-distance 5 --units cm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectMatchesProbes(dir + "/dev.csv", Probes(1.0));
}

TEST(DeviationCommand, BadInputAndUsage) {
  const std::string dir = DataDir();
  auto r = Deviation("--cad " + dir + "/missing.step --scan " + dir + "/missing.xyz --out " + dir + "/dev.csv");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("missing.step"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/dev.csv"));
  r = Deviation("--cad a.step --scan b.xyz --out c.csv --units furlong");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--units"));
  r = Deviation("--cad a.step --scan b.xyz --out c.csv --max-distance -1");
  EXPECT_EQ(r.exit_code, 2);
  r = Deviation("--scan b.xyz --out c.csv");
  EXPECT_EQ(r.exit_code, 2);
  r = Deviation("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("--max-distance"));
  // A readable model with an unreadable scan: still exit 3, nothing written.
  const std::string step = dir + "/box.step";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), step));
  std::ofstream(dir + "/bad.xyz") << "1 2 3\n4 five 6\n";
  r = Deviation("--cad " + step + " --scan " + dir + "/bad.xyz --out " + dir + "/dev.csv");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/dev.csv"));
}

// NaN/Inf points of an unorganised scan are dropped by the reader; their rows stay, so that
// index is still the file position. 70 000 points span more than one round of the writer's
// blocks (8 x 8192 rows), with NaN rows at the start, at block and round boundaries, in a run
// and at the end.
TEST(DeviationCommand, NonFinitePointsKeepTheirRowAndIndex) {
  const std::string dir = DataDir();
  const std::string step = dir + "/box_with_hole.step";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), step));
  constexpr size_t kPoints = 70000;
  std::vector<bool> bad(kPoints, false);
  for (size_t k : {size_t{0}, size_t{8191}, size_t{8192}, size_t{65535}, size_t{65536}, size_t{40000},
                   size_t{40001}, size_t{40002}, kPoints - 1})
    bad[k] = true;
  std::vector<double> offset(kPoints);
  {
    std::ofstream out(dir + "/scan.xyz");
    out.precision(17);
    for (size_t k = 0; k < kPoints; ++k) {
      // Above or below the top face z = 20, away from the hole (x <= 12 < 20 - 6): the nearest
      // face is the top one at distance |offset| (sides are >= 1 mm away, offsets < 0.9 mm).
      const double x = testing::TestRng().Uniform(1, 12), y = testing::TestRng().Uniform(1, 29);
      offset[k] = testing::TestRng().Uniform(-0.9, 0.9);
      if (!bad[k]) out << x << " " << y << " " << 20 + offset[k] << "\n";
      else if (k % 2) out << "nan " << y << " 20\n";
      else out << x << " inf 20\n";
    }
  }
  const auto r = Deviation("--cad " + step + " --scan " + dir + "/scan.xyz --out " + dir + "/dev.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(std::to_string(kPoints) + " points"));
  EXPECT_THAT(r.out, HasSubstr("9 with NaN/Inf coordinates"));
  std::string header;
  const std::vector<Row> rows = ReadCsv(dir + "/dev.csv", &header);
  ASSERT_EQ(rows.size(), kPoints);
  for (size_t k = 0; k < kPoints; ++k) {
    ASSERT_EQ(rows[k].index, static_cast<long>(k));
    if (bad[k]) {
      EXPECT_EQ(rows[k].face_id, 0) << "row " << k;
      EXPECT_TRUE(rows[k].distance.empty()) << "row " << k;
      continue;
    }
    ASSERT_GT(rows[k].face_id, 0) << "row " << k;
    // The plane is exact; 17 digits in the XYZ file, 1e-9 mm in the CSV: 1e-8 mm.
    ASSERT_NEAR(std::stod(rows[k].distance), offset[k], 1e-8) << "row " << k;
  }
}

}  // namespace
}  // namespace cadinspect
