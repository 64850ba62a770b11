// libFuzzer target: the defect list parser and the displacement field it builds on a box. Any
// input must end in a spec whose field is refused naming the face or gives finite
// displacements, or in a kInvalidInput naming the source; the spec's YAML reads back.
#include <cmath>
#include <string>

#include "acquisition/defect_spec.h"
#include "cad/analytic_faces.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return cadinspect::fuzz::Quiet(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cadinspect;
  static const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 2);
  const std::string text(reinterpret_cast<const char*>(data), size);
  DefectSpec spec;
  const Status status = ParseDefectSpec(text, "fuzz.yaml", &spec, /*max_defects=*/64);
  if (!status.ok()) {
    fuzz::CheckRefusal("fuzz.yaml", status, StatusCode::kInvalidInput);
    return 0;
  }
  std::string error;
  if (!spec.Check(&error)) fuzz::Broken("a parsed spec fails its Check: " + error);
  DefectField field;
  if (DefectField::Build(spec, box, &field).ok()) {
    for (const Face& face : box.faces) {
      const double d = field.Displacement(face.id, face.bbox.center());
      if (!std::isfinite(d) || std::abs(d) > field.MaxAbsDisplacementMm() * (1 + 1e-12) + 1e-12) {
        fuzz::Broken("displacement " + std::to_string(d) + " on face " + std::to_string(face.id));
      }
    }
  }
  DefectSpec back;
  const Status reread = ParseDefectSpec(DefectSpecToYaml(spec), "again.yaml", &back, 64);
  if (!reread.ok()) fuzz::Broken("the spec's own YAML does not read back: " + reread.message());
  return 0;
}
