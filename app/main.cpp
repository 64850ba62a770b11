#include "app/commands.h"

int main(int argc, char** argv) { return cadinspect::RunCadinspect(argc, argv); }
