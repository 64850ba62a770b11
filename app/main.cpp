#include "app/commands.h"
#include "common/memory_tuning.h"

int main(int argc, char** argv) {
  cadinspect::TuneProcessMemory();
  return cadinspect::RunCadinspect(argc, argv);
}
