// cadinspect-read-cad: the child process that reads one IGES/STEP file for the program that
// starts it (cad_read_child.h), so that a crash or a hang of OpenCASCADE stays in here.
#include "cad/cad_read_child.h"

int main(int argc, char** argv) { return cadinspect::RunCadReadChild(argc, argv); }
