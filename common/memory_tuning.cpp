#include "common/memory_tuning.h"

#include <malloc.h>
#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace cadinspect {
namespace {

constexpr size_t kPageBytes = 4096;
constexpr size_t kHugePageBytes = size_t{2} << 20;
// Blocks freed up to this size stay in the heap (glibc's largest mmap threshold).
constexpr int kKeepFreedBytes = 32 << 20;
// The heap top is given back to the kernel only beyond this much free space.
constexpr int kTrimBytes = 1 << 30;

std::atomic<bool> g_tuned{false};

// The first write to every page of [data, data + bytes), one huge page per task.
void FirstTouchInParallel(void* data, size_t bytes) {
  volatile char* p = static_cast<char*>(data);
  // Isolated: while it waits, this thread runs only these tasks, never an outer one that could
  // need a lock the allocating caller holds.
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, (bytes + kPageBytes - 1) / kPageBytes, kHugePageBytes / kPageBytes),
                      [&](const tbb::blocked_range<size_t>& range) {
                        for (size_t k = range.begin(); k != range.end(); ++k) p[k * kPageBytes] = 0;
                      });
  });
}

}  // namespace

void AdviseHugePages(void* data, size_t bytes) {
#ifdef MADV_HUGEPAGE
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHugePageBytes - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

void TuneProcessMemory() {
  if (g_tuned.exchange(true)) return;
  mallopt(M_MMAP_THRESHOLD, kKeepFreedBytes);
  mallopt(M_TRIM_THRESHOLD, kTrimBytes);
}

namespace memory_tuning_internal {

// A block fresh from malloc, made ready for its first fill (see the header).
void* Prepare(void* block, size_t bytes) {
  if (block && bytes >= kHugePageBytes && g_tuned.load(std::memory_order_relaxed)) {
    AdviseHugePages(block, bytes);
    FirstTouchInParallel(block, bytes);
  }
  return block;
}

}  // namespace memory_tuning_internal
}  // namespace cadinspect

// The replaceable global allocation functions ([new.delete]): malloc and free as the
// library's own, plus Prepare. The array and nothrow forms call these.
void* operator new(std::size_t bytes) {
  for (;;) {
    if (void* p = std::malloc(bytes ? bytes : 1)) return cadinspect::memory_tuning_internal::Prepare(p, bytes);
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void* operator new(std::size_t bytes, std::align_val_t alignment) {
  const size_t align = std::max(static_cast<size_t>(alignment), sizeof(void*));
  for (;;) {
    void* p = nullptr;
    if (posix_memalign(&p, align, bytes ? bytes : 1) == 0) {
      return cadinspect::memory_tuning_internal::Prepare(p, bytes);
    }
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
