#include "common/memory_tuning.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <memory>
#include <new>
#include <vector>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// Pages of [data, data + bytes) the kernel holds in memory, and how many pages lie wholly inside.
void ResidentPages(const void* data, size_t bytes, size_t* resident, size_t* pages) {
  const uintptr_t page = static_cast<uintptr_t>(sysconf(_SC_PAGESIZE));
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + page - 1) & ~(page - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(page - 1);
  *pages = (end - begin) / page;
  std::vector<unsigned char> in_core(*pages);
  ASSERT_EQ(mincore(reinterpret_cast<void*>(begin), end - begin, in_core.data()), 0);
  *resident = 0;
  for (unsigned char c : in_core) *resident += c & 1;
}

// The test main tunes the process like every executable: a large block comes back from
// operator new with every page already faulted in (first touched from all cores), before the
// caller has written anything.
TEST(MemoryTuning, LargeBlocksArriveFaultedIn) {
  TuneProcessMemory();  // again: does nothing more
  constexpr size_t kBytes = size_t{64} << 20;
  std::unique_ptr<char[]> block(new char[kBytes]);
  size_t resident = 0, pages = 0;
  ResidentPages(block.get(), kBytes, &resident, &pages);
  EXPECT_GT(pages, 0u);
  EXPECT_EQ(resident, pages);

  // The over-aligned form too.
  struct alignas(64) Line {
    char bytes[64];
  };
  std::unique_ptr<Line[]> lines(new Line[kBytes / sizeof(Line)]);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(lines.get()) % 64, 0u);
  ResidentPages(lines.get(), kBytes, &resident, &pages);
  EXPECT_EQ(resident, pages);
}

// Contents are the language's: a value-initialised vector is all zeros, small and large.
TEST(MemoryTuning, ContentsAreUnchanged) {
  for (size_t n : {size_t{10}, size_t{1} << 22}) {
    std::vector<double> v(n);
    size_t nonzero = 0;
    for (double x : v) nonzero += x != 0.0;
    EXPECT_EQ(nonzero, 0u) << n;
    std::vector<int> w(n, 7);
    EXPECT_EQ(w.front(), 7);
    EXPECT_EQ(w.back(), 7);
  }
  std::unique_ptr<int> nothrow(new (std::nothrow) int(3));
  ASSERT_NE(nothrow, nullptr);
  EXPECT_EQ(*nothrow, 3);
}

}  // namespace
}  // namespace cadinspect
