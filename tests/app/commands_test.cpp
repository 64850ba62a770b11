#include "app/commands.h"

#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

// The flags of every command (its interface: scripts and the docs call them): its --help must
// list each one.
// A command added to Commands() or a flag added to a command belongs here too.
const std::map<std::string, std::vector<std::string>>& DocumentedFlags() {
  static const std::map<std::string, std::vector<std::string>> kFlags = {
      {"help", {}},
      {"version", {}},
      {"info", {"--json", "--units"}},
      {"deviation", {"--cad", "--scan", "--out", "--units", "--cad-units", "--chord-tolerance", "--max-distance"}},
      {"simulate",
       {"--cad", "--sensor", "--out", "--truth", "--defects", "--pose", "--seed", "--outlier-fraction",
        "--chord-tolerance", "--float32", "--sensor-origins", "--random-shift", "--random-tilt", "--verbose"}},
      {"register",
       {"--cad", "--scan", "--out", "--aligned", "--initial-pose", "--coarse", "--units", "--seed", "--trials",
        "--sample-size", "--inlier-factor", "--tau", "--max-rms", "--no-exact", "--scene", "--setup", "--crop-box",
        "--crop-sphere", "--crop-cylinder", "--crop-frame", "--support-plane", "--outliers", "--clusters", "--sigma",
        "--verbose"}},
      {"segment",
       {"--cad", "--scan", "--out", "--pose", "--aligned", "--register", "--units", "--neighbours", "--radius",
        "--window", "--sigma", "--outlier-distance", "--max-angle", "--k-tol", "--h-tol", "--ambiguity",
        "--max-median", "--coverage-cell", "--verbose"}},
      {"inspect",
       {"--cad", "--scan", "--tolerances", "--out", "--report", "--serial", "--db", "--units", "--cad-units",
        "--chord-tolerance", "--seed", "--aligned", "--verbose"}},
      {"report",
       {"--result", "--cad", "--out", "--paper", "--organisation", "--images", "--max-image-points",
        "--no-face-pages", "--whisker-factor"}},
      {"batch",
       {"--watch", "--cad", "--tolerances", "--setup", "--max-parts", "--idle-exit", "--out", "--db", "--shard",
        "--report", "--chord-tolerance", "--verbose"}},
      {"spc", {"--db", "--characteristic", "--statistic", "--last", "--baseline", "--subgroup", "--trend", "--out"}},
      {"view",
       {"--result", "--cad", "--scan", "--tolerances", "--no-cad", "--mode", "--lower", "--upper", "--threshold",
        "--segments", "--face", "--worst", "--hide-outliers", "--magnify", "--measure-frames", "--view", "--db",
        "--width", "--height", "--screenshot", "--screenshot-view"}},
  };
  return kFlags;
}

// The flags named in a help text: "--" followed by [a-z0-9-], as whole words ("--cad" is not
// found inside "--cad-units").
std::set<std::string> FlagsIn(const std::string& text) {
  std::set<std::string> flags;
  for (size_t pos = text.find("--"); pos != std::string::npos; pos = text.find("--", pos + 2)) {
    size_t end = pos + 2;
    while (end < text.size() && ((text[end] >= 'a' && text[end] <= 'z') || (text[end] >= '0' && text[end] <= '9') ||
                                 text[end] == '-')) {
      ++end;
    }
    if (end > pos + 2) flags.insert(text.substr(pos, end - pos));
    pos = end - 2;
  }
  return flags;
}

TEST(Cadinspect, HelpListsEveryCommand) {
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " help");
  EXPECT_EQ(r.exit_code, 0);
  // One line per command: its name at the start (after the indent), then its description.
  for (const Command& c : Commands()) {
    EXPECT_THAT(r.out, HasSubstr("\n  " + std::string(c.name) + " ")) << c.name;
    EXPECT_THAT(r.out, HasSubstr(c.summary)) << c.name;
  }
}

TEST(Cadinspect, EveryCommandsHelpListsItsFlags) {
  std::set<std::string> commands;
  for (const Command& c : Commands()) commands.insert(c.name);
  std::set<std::string> documented;
  for (const auto& [name, flags] : DocumentedFlags()) documented.insert(name);
  EXPECT_EQ(commands, documented) << "Commands() and this test's table differ";

  for (const Command& c : Commands()) {
    const auto r = testing::RunCommand(testing::CadinspectBinary() + " " + c.name + " --help");
    EXPECT_EQ(r.exit_code, 0) << c.name;
    EXPECT_FALSE(r.out.empty()) << c.name;
    const auto it = DocumentedFlags().find(c.name);
    if (it == DocumentedFlags().end()) continue;
    const std::set<std::string> listed = FlagsIn(r.out);
    for (const std::string& flag : it->second) EXPECT_TRUE(listed.count(flag)) << c.name << " --help lacks " << flag;
    // And nothing undocumented: a new flag is added to the table above.
    const std::set<std::string> known(it->second.begin(), it->second.end());
    for (const std::string& flag : listed) {
      EXPECT_TRUE(flag == "--help" || known.count(flag)) << c.name << " --help lists " << flag << ", not in this test's table";
    }
  }
}

TEST(Cadinspect, UnknownCommandSaysWhatExists) {
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown command 'frobnicate'"));
  EXPECT_THAT(r.err, HasSubstr("info"));
}

TEST(Cadinspect, UnknownFlagIsUsageError) {
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " info --bogus x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--bogus"));
}

TEST(Cadinspect, VersionPrintsNumber) {
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("cadinspect 0."));
}

}  // namespace
}  // namespace cadinspect
