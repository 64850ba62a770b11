// Test main: reseeds the shared test RNG before every test so tests do not depend on order.
#include <gtest/gtest.h>

#include "common/logging.h"
#include "common/memory_tuning.h"
#include "tests/testing/testing.h"

namespace {
class ReseedListener : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo&) override { cadinspect::testing::TestRng().Seed(20261212); }
};
}  // namespace

int main(int argc, char** argv) {
  cadinspect::TuneProcessMemory();
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new ReseedListener);
  cadinspect::SetLogLevel(cadinspect::LogLevel::kWarning);
  return RUN_ALL_TESTS();
}
