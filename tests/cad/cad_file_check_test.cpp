#include "cad/cad_file_check.h"

#include <fstream>

#include "cad/cad_reader.h"
#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::string DemoIges() { return testing::ReadFile(testing::FixturePath("demo/demo_part.igs")); }

std::string BoxStep() {
  const std::string path = testing::MakeTempDir() + "/box.stp";
  EXPECT_TRUE(testing::WriteStep(testing::BoxWithHole(), path));
  return testing::ReadFile(path);
}

// The start of line `line` (1-based) of text.
size_t LineStart(const std::string& text, size_t line) {
  size_t pos = 0;
  for (size_t l = 1; l < line; ++l) pos = text.find('\n', pos) + 1;
  return pos;
}

TEST(CheckIgesStructure, TheDemoPartIsWhole) {
  std::vector<std::string> warnings;
  const Status status = CheckIgesStructure("demo.igs", DemoIges(), &warnings);
  EXPECT_TRUE(status.ok()) << status.message();
  EXPECT_THAT(warnings, IsEmpty());
}

TEST(CheckIgesStructure, RealFilesAreWhole) {
  for (const char* file : {"realdata/asi-turbine-blade-iges/blade.igs", "realdata/occt-deflector-iges/occ22470_DEFLETTORE.igs"}) {
    const std::string path = testing::SharedPath(file);
    if (path.empty()) GTEST_SKIP() << "no shared real data";
    std::vector<std::string> warnings;
    const Status status = CheckIgesStructure(path, testing::ReadFile(path), &warnings);
    EXPECT_TRUE(status.ok()) << status.message();
    EXPECT_THAT(warnings, IsEmpty()) << path;
  }
}

// OpenCASCADE reads the first 80 % of the demo part and returns the faces it got; the check
// finds the missing Terminate record.
TEST(CheckIgesStructure, TruncationIsAnErrorNamingTheLine) {
  const std::string text = DemoIges();
  for (const double fraction : {0.8, 0.5, 0.999}) {
    std::vector<std::string> warnings;
    const Status status = CheckIgesStructure("cut.igs", text.substr(0, static_cast<size_t>(fraction * text.size())), &warnings);
    ASSERT_EQ(status.code(), StatusCode::kInvalidInput) << fraction;
    EXPECT_THAT(status.message(), HasSubstr("cut.igs: line "));
    EXPECT_THAT(status.message(), HasSubstr("truncated"));
  }
}

TEST(CheckIgesStructure, StructuralDamageIsAnError) {
  const std::string text = DemoIges();
  struct Case {
    std::string name, text, expected;
  };
  std::vector<Case> cases;
  // Line 7 is the second record of the first directory entry.
  std::string dropped_d = text;
  dropped_d.erase(LineStart(text, 7), LineStart(text, 8) - LineStart(text, 7));
  cases.push_back({"a D record removed", dropped_d, "every entity takes two"});
  std::string letter = text;
  letter[LineStart(text, 100) + 72] = 'X';
  cases.push_back({"a section letter flipped", letter, "line 100: column 73 holds 'X"});
  std::string order = text;
  order[LineStart(text, 3) + 72] = 'P';
  cases.push_back({"a G record marked P", order, "line 4: a G record after the P section"});
  std::string pointer = text;  // the first directory entry points at P record 9999999
  pointer.replace(LineStart(text, 6) + 8, 8, " 9999999");
  cases.push_back({"a parameter pointer past the P section", pointer, "parameters at P records 9999999"});
  cases.push_back({"data after the end", text + text.substr(0, 81), "after the Terminate (T) record"});
  for (const Case& c : cases) {
    std::vector<std::string> warnings;
    const Status status = CheckIgesStructure("bad.igs", c.text, &warnings);
    ASSERT_EQ(status.code(), StatusCode::kInvalidInput) << c.name;
    EXPECT_THAT(status.message(), HasSubstr(c.expected)) << c.name;
  }
}

TEST(CheckIgesStructure, WrongTerminateCountsAreAWarning) {
  std::string text = DemoIges();
  const size_t t = text.rfind("S      1G      4D    418P    830");
  ASSERT_NE(t, std::string::npos);
  text.replace(t, 32, "S      1G      4D    418P    829");
  std::vector<std::string> warnings;
  ASSERT_TRUE(CheckIgesStructure("t.igs", text, &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("line 1254: the Terminate record does not count the 830 P records"));
}

TEST(CheckStepStructure, WrittenAndRealFilesAreWhole) {
  std::vector<std::string> files = {BoxStep()};
  for (const char* file : {"realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp", "realdata/occt-linkrods-step/linkrods.step",
                           "realdata/nist-pmi-ap242/nist_ctc_01_asme1_ap242-e1.stp"}) {
    if (const std::string path = testing::SharedPath(file); !path.empty()) files.push_back(testing::ReadFile(path));
  }
  for (const std::string& text : files) {
    std::vector<std::string> warnings;
    const Status status = CheckStepStructure("part.stp", text, &warnings);
    EXPECT_TRUE(status.ok()) << status.message();
    EXPECT_THAT(warnings, IsEmpty());
  }
}

TEST(CheckStepStructure, TruncationIsAnError) {
  const std::string text = BoxStep();
  for (const double fraction : {0.8, 0.3, 0.99}) {
    std::vector<std::string> warnings;
    const Status status = CheckStepStructure("cut.stp", text.substr(0, static_cast<size_t>(fraction * text.size())), &warnings);
    ASSERT_EQ(status.code(), StatusCode::kInvalidInput) << fraction;
    EXPECT_THAT(status.message(), HasSubstr("cut.stp: line "));
    EXPECT_THAT(status.message(), HasSubstr("truncated"));
  }
}

TEST(CheckStepStructure, DamageIsAnErrorNamingTheLine) {
  const std::string text = BoxStep();
  const size_t data = text.find("DATA;");
  ASSERT_NE(data, std::string::npos);
  const size_t first = text.find("#1 ", data) != std::string::npos ? text.find("#1 ", data) : text.find("#1=", data);
  ASSERT_NE(first, std::string::npos);
  const size_t statement_end = text.find(';', first) + 1;
  std::string twice = text;  // the first instance once more
  twice.insert(statement_end, "\n" + text.substr(first, statement_end - first));
  std::string open_string = text;
  open_string.insert(data + 6, "#0 = X('never closed);\n");
  std::vector<std::pair<std::string, std::string>> cases = {
      {twice, "instance #1 is defined twice"},
      {text + "#5 = JUNK;\n", "data after 'END-ISO-10303-21;'"},
      {"ISO-10303-22;\n" + text.substr(14), "starts with 'ISO-10303-21;'"},
      {open_string, "never closed"},
  };
  for (const auto& [bad, expected] : cases) {
    std::vector<std::string> warnings;
    const Status status = CheckStepStructure("bad.stp", bad, &warnings);
    ASSERT_EQ(status.code(), StatusCode::kInvalidInput) << expected;
    EXPECT_THAT(status.message(), HasSubstr(expected));
    EXPECT_THAT(status.message(), HasSubstr("bad.stp: line "));
  }
}

TEST(CheckStepStructure, DanglingReferencesAreAWarning) {
  std::string text = BoxStep();
  // The first reference in a parameter list now names an instance that does not exist.
  const size_t ref = text.find("(#", text.find("DATA;")) + 1;
  const size_t digits_end = text.find_first_not_of("0123456789", ref + 1);
  text.replace(ref, digits_end - ref, "#9999999");
  std::vector<std::string> warnings;
  ASSERT_TRUE(CheckStepStructure("d.stp", text, &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("1 referenced instance is never defined, e.g. #9999999 (line "));
}

// Through ReadCadModel: a cut file is refused before OpenCASCADE reads it.
TEST(CheckIgesStructure, ReadCadModelRefusesACutFile) {
  const std::string text = DemoIges();
  const std::string path = testing::MakeTempDir() + "/cut.igs";
  std::ofstream(path, std::ios::binary) << text.substr(0, text.size() * 8 / 10);
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadCadModel(path, CadReadOptions{}, &model, &summary);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr(path + ": line "));
  EXPECT_THAT(status.message(), HasSubstr("without a Terminate (T) record: it is truncated"));
  EXPECT_EQ(summary.termination, CadReadTermination::kFailed);
  EXPECT_TRUE(model.faces.empty());
}

}  // namespace
}  // namespace cadinspect
