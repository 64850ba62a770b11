// libFuzzer target: what the calling process does with an IGES/STEP file and with what comes
// back from the reader's child process (cad/cad_read_child.h): the structure checks of
// cad/cad_file_check.h on the file's text, and the model decoding (the child's answer and the
// model cache's entries share it) on the same bytes. OpenCASCADE itself runs in the child,
// where its crashes are contained, and is not fuzzed here.
#include <string>
#include <vector>

#include "cad/cad_file_check.h"
#include "cad/model_cache.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return cadinspect::fuzz::Quiet(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cadinspect;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> warnings;
  const Status iges = CheckIgesStructure("fuzz.igs", text, &warnings);
  if (!iges.ok()) fuzz::CheckRefusal("fuzz.igs", iges, StatusCode::kInvalidInput);
  const Status step = CheckStepStructure("fuzz.stp", text, &warnings);
  if (!step.ok()) fuzz::CheckRefusal("fuzz.stp", step, StatusCode::kInvalidInput);
  CadModel model;
  CadReadSummary summary;
  std::string why;
  if (DecodeCadModel(text, &model, &summary, &why)) {
    if (static_cast<int>(model.faces.size()) != summary.num_faces) fuzz::Broken("decoded faces disagree");
    for (const Eigen::Vector3i& t : model.mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        if (t[k] < 0 || static_cast<size_t>(t[k]) >= model.mesh.vertices.size()) fuzz::Broken("a decoded index out of range");
      }
    }
  }
  return 0;
}
