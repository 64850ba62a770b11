#include "common/units.h"

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(Units, RoundTripNames) {
  for (LengthUnit u : {LengthUnit::kMillimetre, LengthUnit::kCentimetre, LengthUnit::kMetre,
                       LengthUnit::kInch}) {
    LengthUnit back;
    ASSERT_TRUE(FromString(ToString(u), &back));
    EXPECT_EQ(back, u);
  }
  LengthUnit u;
  EXPECT_FALSE(FromString("furlong", &u));
}

TEST(Units, ExactFactors) {
  EXPECT_EQ(MillimetresPer(LengthUnit::kInch), 25.4);
  EXPECT_EQ(MillimetresPer(LengthUnit::kMetre), 1000.0);
}

}  // namespace
}  // namespace cadinspect
