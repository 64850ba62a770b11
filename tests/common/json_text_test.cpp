#include "common/json_text.h"

#include <nlohmann/json.hpp>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(DumpJson, ValidTextIsDumpedAsIs) {
  const nlohmann::json j = {{"name", "Fläche 3 — boss"}, {"n", 2}};
  bool replaced = false;
  EXPECT_EQ(DumpJson(j, -1, &replaced), j.dump());
  EXPECT_FALSE(replaced);
  EXPECT_EQ(DumpJson(j, 2), j.dump(2));
}

// A name read from a file may be Latin-1 or garbage: its invalid bytes become U+FFFD and the
// caller learns it, where nlohmann's dump would throw.
TEST(DumpJson, InvalidUtf8IsReplacedAndSaid) {
  for (const std::string bad : {std::string("caf\xe9"), std::string("\xff\xfe"), std::string("a\xc3"), std::string("\xed\xa0\x80")}) {
    nlohmann::ordered_json j;
    j["spec_name"] = bad;
    EXPECT_THROW((void)j.dump(), nlohmann::json::type_error);
    bool replaced = false;
    const std::string text = DumpJson(j, -1, &replaced);
    EXPECT_TRUE(replaced) << text;
    EXPECT_NE(text.find("\xef\xbf\xbd"), std::string::npos) << text;
    EXPECT_TRUE(nlohmann::json::accept(text)) << text;
  }
}

}  // namespace
}  // namespace cadinspect
