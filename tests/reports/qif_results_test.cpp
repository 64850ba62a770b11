// result.qif: the characteristics and statuses of a synthetic part with known verdicts, and
// schema validity (QIF 3.0 in ../shared/qif, xmllint) of that part, of the demo part's
// inspection through the real binary and of a NIST CTC-02 inspection (664 faces).
#include "reports/qif_results.h"

#include <filesystem>
#include <fstream>
#include <regex>

#include "acquisition/simulator.h"
#include "cad/cad_reader.h"
#include "cad/projection.h"
#include "inspect/inspection.h"
#include "inspect/tolerance_spec.h"
#include "tests/reports/synthetic_result.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// xmllint's verdict on the document at path against QIFDocument.xsd; "" when the schema is
// not present (skip).
std::string Validate(const std::string& path, bool* validated) {
  const std::string xsd = testing::SharedPath("qif/xsd/QIFApplications/QIFDocument.xsd");
  *validated = !xsd.empty();
  if (xsd.empty()) return "";
  // The schema's includes are relative to its folder.
  const auto r = testing::RunCommand("cd " + fs::path(xsd).parent_path().string() +
                                     " && xmllint --noout --schema QIFDocument.xsd " + path);
  return r.exit_code == 0 ? "valid" : r.err;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t pos = 0; (pos = text.find(what, pos)) != std::string::npos; pos += what.size()) ++n;
  return n;
}

TEST(QifResults, SyntheticPartCharacteristicsAndStatuses) {
  testing::SyntheticPart part = testing::MakeSyntheticPart(3, 2, 30000);
  part.result.inputs.serial = "SN <7> & co";
  part.result.inputs.spec_name = "caf\xe9 rev A";  // Latin-1 from a tolerance file: not UTF-8
  part.result.inputs.cad_path = "plate.stp";
  part.result.inputs.date_utc = "2025-12-12T09:00:00Z";
  const std::string qif = QifResultsText(part.result);
  EXPECT_EQ(qif, QifResultsText(part.result));  // deterministic
  const int faces = static_cast<int>(part.result.faces.size());
  // One feature and one band characteristic per face.
  EXPECT_EQ(Count(qif, "<OtherSurfaceFeatureItem "), faces);
  EXPECT_EQ(Count(qif, "band</Name>"), faces);
  EXPECT_THAT(qif, HasSubstr("<SerialNumber>SN &lt;7&gt; &amp; co</SerialNumber>"));
  EXPECT_THAT(qif, HasSubstr("<ModelNumber>caf\xef\xbf\xbd rev A</ModelNumber>"));  // U+FFFD, as in result.json
  EXPECT_THAT(qif, HasSubstr("<OtherDigitalModelFormat>STEP</OtherDigitalModelFormat>"));
  // The bump tile's band says REWORK, the dent's FAIL, the bottom (not inspected) NOT_ANALYZED;
  // the part's status is the verdict.
  auto band_status = [&](int face_id) {
    const std::regex item("<SurfaceProfileCharacteristicItem id=\"(\\d+)\"><Name>face " + std::to_string(face_id) + " band<");
    std::smatch m;
    if (!std::regex_search(qif, m, item)) return std::string("no item");
    const std::regex meas("<CharacteristicStatusEnum>([A-Z_]+)</CharacteristicStatusEnum></Status><CharacteristicItemId>" +
                          m[1].str() + "<");
    return std::regex_search(qif, m, meas) ? m[1].str() : std::string("no measurement");
  };
  EXPECT_EQ(band_status(part.bump_face), "REWORK");
  EXPECT_EQ(band_status(part.dent_face), "FAIL");
  EXPECT_EQ(band_status(faces), "NOT_ANALYZED");
  EXPECT_EQ(band_status(1), "PASS");
  EXPECT_THAT(qif, HasSubstr("<InspectionStatusEnum>" + std::string(ToString(part.result.verdict)) + "</InspectionStatusEnum>"));
  const std::string path = testing::MakeTempDir() + "/synthetic.qif";
  std::ofstream(path) << qif;
  bool validated = false;
  const std::string verdict = Validate(path, &validated);
  if (validated) EXPECT_EQ(verdict, "valid");
  if (!validated) GTEST_SKIP() << "../shared/qif not present: schema not checked";
}

TEST(QifResults, DemoInspectionValidates) {
  const std::string scan = testing::FixturePath("demo/scan_bump.ply");
  if (!fs::exists(scan)) GTEST_SKIP() << "fixtures/demo/regenerate.sh has not been run";
  const std::string dir = testing::MakeTempDir() + "_demo";
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " inspect --cad " +
                                     testing::FixturePath("demo/demo_part.igs") + " --scan " + scan + " --tolerances " +
                                     testing::FixturePath("demo/tolerances.yaml") + " --out " + dir +
                                     " --report csv,json --serial DEMO-1 --db " + dir + ".sqlite");
  ASSERT_EQ(r.exit_code, 10) << r.err;
  const std::string qif = testing::ReadFile(dir + "/result.qif");
  EXPECT_THAT(qif, HasSubstr("<SerialNumber>DEMO-1</SerialNumber>"));
  EXPECT_THAT(qif, HasSubstr("<InspectionStatusEnum>REWORK</InspectionStatusEnum>"));
  EXPECT_THAT(qif, HasSubstr("<FlatnessCharacteristicItem"));
  EXPECT_THAT(qif, HasSubstr("<CylindricityCharacteristicItem"));
  bool validated = false;
  const std::string verdict = Validate(dir + "/result.qif", &validated);
  if (validated) EXPECT_EQ(verdict, "valid");
  if (!validated) GTEST_SKIP() << "../shared/qif not present: schema not checked";
}

// NIST CTC-02 (664 faces) seen from above by a coarse sensor: a real result with many faces,
// most of them not covered.
TEST(QifResults, NistInspectionValidates) {
  const std::string path = testing::SharedPath("realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp");
  if (path.empty()) GTEST_SKIP() << "../shared/realdata not present";
  CadModel model;
  CadReadSummary read;
  ASSERT_TRUE(ReadCadModel(path, CadReadOptions(), &model, &read).ok());
  SimulationOptions sim;
  sim.sensor.points_per_profile = 200;
  sim.sensor.field_of_view_deg = 30;
  sim.sensor.standoff_mm = 1500;
  sim.sensor.depth_of_field_mm = 900;
  sim.sensor.profile_step_mm = 6;
  sim.sensor.max_incidence_deg = 80;
  Scan scan;
  ScanTruth truth;
  const SimulationSummary simulated = RunSimulation(sim, model, &scan, &truth);
  ASSERT_TRUE(simulated.ok()) << simulated.message;
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  ASSERT_TRUE(projector) << status.ToString();
  ToleranceSpec spec;
  InspectionResult result;
  const InspectionSummary summary = RunInspection(InspectionOptions(), model, *projector, scan, spec, &result);
  ASSERT_TRUE(summary.has_verdict()) << summary.message;
  ASSERT_EQ(result.faces.size(), 664u);
  result.inputs.cad_path = path;
  result.inputs.date_utc = "2025-12-12T09:00:00Z";
  const std::string qif = QifResultsText(result);
  EXPECT_EQ(Count(qif, "<OtherSurfaceFeatureItem "), 664);
  const std::string out = testing::MakeTempDir() + "/nist.qif";
  std::ofstream(out) << qif;
  bool validated = false;
  const std::string verdict = Validate(out, &validated);
  if (validated) EXPECT_EQ(verdict, "valid");
  if (!validated) GTEST_SKIP() << "../shared/qif not present: schema not checked";
}

}  // namespace
}  // namespace cadinspect
