#include <malloc.h>

#include "app/commands.h"

int main(int argc, char** argv) {
  // Freed blocks up to 32 MiB (glibc's largest mmap threshold) stay in the heap for the next
  // stage instead of going back to the kernel: a million-point stage allocates many of them,
  // and fresh pages cost a fault and a clear each (0.4 s of system time per NIST inspection).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  return cadinspect::RunCadinspect(argc, argv);
}
