#include "common/status.h"

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(Status, DefaultIsOk) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(ExitCodeFor(s), 0);
}

TEST(Status, ExitCodesFollowDesign) {
  EXPECT_EQ(ExitCodeFor(Status::InvalidArgument("x")), 2);
  EXPECT_EQ(ExitCodeFor(Status::InvalidInput("x")), 3);
  EXPECT_EQ(ExitCodeFor(Status::Internal("x")), 4);
  EXPECT_EQ(ExitCodeFor(Status::Cancelled("x")), 4);
}

TEST(Status, ToStringCarriesMessage) {
  const Status s = Status::InvalidInput("scan.ply: line 3: bad number");
  EXPECT_EQ(s.ToString(), "invalid input: scan.ply: line 3: bad number");
}

}  // namespace
}  // namespace cadinspect
