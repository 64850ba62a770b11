#include "common/utf8_text.h"

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(ValidUtf8, WellFormedTextIsKept) {
  for (const std::string good : {std::string(""), std::string("demo part rev A"), std::string("caf\xc3\xa9"),
                                 std::string("\xe2\x82\xac 10"), std::string("\xf0\x9f\x94\xa7"),
                                 std::string("\xf4\x8f\xbf\xbf")}) {
    bool replaced = false;
    EXPECT_EQ(ValidUtf8(good, &replaced), good);
    EXPECT_FALSE(replaced) << good;
  }
}

// Latin-1, a cut sequence, an overlong '/', a surrogate, beyond U+10FFFF, a stray continuation
// byte: each invalid byte becomes one U+FFFD, the rest is kept.
TEST(ValidUtf8, InvalidBytesBecomeReplacementCharacters) {
  const std::string r = "\xef\xbf\xbd";
  const std::pair<std::string, std::string> cases[] = {
      {"caf\xe9 rev A", "caf" + r + " rev A"},
      {"a\xc3", "a" + r},
      {"\xc0\xaf", r + r},
      {"\xed\xa0\x80", r + r + r},
      {"\xf4\x90\x80\x80", r + r + r + r},
      {"x\x80y", "x" + r + "y"},
  };
  for (const auto& [bad, expected] : cases) {
    bool replaced = false;
    EXPECT_EQ(ValidUtf8(bad, &replaced), expected);
    EXPECT_TRUE(replaced) << expected;
  }
}

}  // namespace
}  // namespace cadinspect
