// memory_tuning.h without the tuning, for the sanitizer build (CADINSPECT_FUZZ): there the
// allocator is AddressSanitizer's, whose operator new must not be replaced.
#include "common/memory_tuning.h"

namespace cadinspect {

void TuneProcessMemory() {}

void AdviseHugePages(void*, size_t) {}

}  // namespace cadinspect
