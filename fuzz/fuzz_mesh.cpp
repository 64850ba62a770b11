// libFuzzer target: a mesh reader of CAD meshes (STL, OBJ, PLY: the file extension, fixed at
// build time by CADINSPECT_FUZZ_EXTENSION, picks it). Any input must end in an indexed mesh
// whose indices are in range or in a kInvalidInput naming the file (fuzz/fuzz_check.h).
#include "cad/mesh_io.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return cadinspect::fuzz::Quiet(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cadinspect;
  const std::string path = fuzz::InputFile(data, size, CADINSPECT_FUZZ_EXTENSION);
  Mesh mesh;
  MeshReadInfo info;
  fuzz::CheckMeshRead(path, ReadMesh(path, MeshReadOptions(), &mesh, &info), mesh);
  return 0;
}
