// libFuzzer target: the tolerance specification parser (YAML or JSON). Any input must end in a
// spec that passes its own Check, resolves against a small model or is refused naming the
// source, and writes YAML that reads back to the same spec; or in a kInvalidArgument naming
// the source.
#include <string>

#include "cad/analytic_faces.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_input_file.h"
#include "inspect/tolerance_spec.h"

namespace {

// Six planes of a box; two of them named, so that name selectors can match.
const cadinspect::CadModel& Model() {
  static const cadinspect::CadModel model = [] {
    cadinspect::CadModel m = cadinspect::MakeBoxModel(Eigen::Vector3d(10, 20, 30), 1);
    m.faces[0].name = "top";
    m.faces[1].name = "boss top";
    return m;
  }();
  return model;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return cadinspect::fuzz::Quiet(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cadinspect;
  const std::string text(reinterpret_cast<const char*>(data), size);
  ToleranceSpec spec;
  const Status status = ParseToleranceSpec(text, "fuzz.yaml", &spec);
  if (!status.ok()) {
    fuzz::CheckRefusal("fuzz.yaml", status, StatusCode::kInvalidArgument);
    return 0;
  }
  std::string error;
  if (!spec.Check(&error)) fuzz::Broken("a parsed spec fails its Check: " + error);
  std::vector<FaceTolerance> per_face;
  const Status resolved = spec.Resolve(Model(), &per_face);
  if (!resolved.ok()) fuzz::CheckRefusal("fuzz.yaml", resolved, StatusCode::kInvalidArgument);
  else if (per_face.size() != Model().faces.size()) fuzz::Broken("Resolve gave the wrong number of faces");
  ToleranceSpec back;
  const Status reread = ParseToleranceSpec(ToleranceSpecToYaml(spec), "again.yaml", &back);
  if (!reread.ok()) fuzz::Broken("the spec's own YAML does not read back: " + reread.message());
  if (back.faces.size() != spec.faces.size() || back.name != spec.name) fuzz::Broken("the YAML round trip changed the spec");
  return 0;
}
