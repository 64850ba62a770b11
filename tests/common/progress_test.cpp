#include "common/progress.h"

#include <cstdio>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(Progress, CancelIsObserved) {
  Progress p;
  EXPECT_FALSE(p.IsCancelled());
  p.Cancel();
  EXPECT_TRUE(p.IsCancelled());
}

TEST(TerminalProgress, PlainLinesWhenNotATty) {
  const std::string path = testing::MakeTempDir() + "/progress.txt";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  {
    TerminalProgress progress(f);
    for (int i = 0; i <= 100; ++i) progress.Update("reading", i / 100.0);
  }
  std::fclose(f);
  EXPECT_EQ(testing::ReadFile(path), "reading: 0%\nreading: 25%\nreading: 50%\nreading: 75%\nreading: 100%\n");
}

}  // namespace
}  // namespace cadinspect
