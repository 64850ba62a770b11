#include "app/commands.h"

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

TEST(Cadinspect, HelpListsEveryCommand) {
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " help");
  EXPECT_EQ(r.exit_code, 0);
  for (const Command& c : Commands()) EXPECT_THAT(r.out, HasSubstr(c.name));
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

TEST(Cadinspect, EveryCommandHasHelp) {
  for (const Command& c : Commands()) {
    const auto r = testing::RunCommand(testing::CadinspectBinary() + " " + c.name + " --help");
    EXPECT_EQ(r.exit_code, 0) << c.name;
    EXPECT_FALSE(r.out.empty()) << c.name;
  }
}

TEST(Cadinspect, VersionPrintsNumber) {
  const auto r = testing::RunCommand(testing::CadinspectBinary() + " version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("cadinspect 0."));
}

}  // namespace
}  // namespace cadinspect
