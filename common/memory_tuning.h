#pragma once
// The process's memory tuning for arrays of millions of points, in one place. Every
// executable (cadinspect, cadinspect-view, the tests, the benchmarks) calls
// TuneProcessMemory() first thing in main; algorithm code allocates with plain std::vector
// and new, and knows nothing of pages.
//
// What it changes (Linux with glibc; elsewhere nothing):
// - Freed blocks up to 32 MiB stay in the heap for the next stage instead of going back to
//   the kernel (mallopt M_MMAP_THRESHOLD, M_TRIM_THRESHOLD): every fresh page costs a fault
//   and a clear, and a million-point stage frees and allocates many such blocks.
// - A block of 2 MiB or more (one huge page) is advised to transparent huge pages and its
//   pages are first touched from every core (TBB) before operator new returns it, so the
//   serial fill that usually follows (a vector's resize, a reader's decode) does not take its
//   page faults one at a time.
// Contents and results are unaffected: only where and when pages are faulted in.

#include <cstddef>

namespace cadinspect {

// Applies the tuning above to this process. Call once, at the start of main, before the
// first large allocation; later calls do nothing.
void TuneProcessMemory();

// Advises [data, data + bytes) to transparent huge pages: for a large region not allocated
// through operator new (an mmap), before its first touch. No effect elsewhere.
void AdviseHugePages(void* data, size_t bytes);

}  // namespace cadinspect
