// cadinspect-read-cad: the child process that reads one IGES/STEP file for the program that
// starts it (cad_read_child.h), so that a crash or a hang of OpenCASCADE stays in here.
#include "cad/cad_read_child.h"
#include "common/memory_tuning.h"

int main(int argc, char** argv) {
  // As in cadinspect: OpenCASCADE's many large temporary arrays then do not each cost fresh pages.
  cadinspect::TuneProcessMemory();
  return cadinspect::RunCadReadChild(argc, argv);
}
