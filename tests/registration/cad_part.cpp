#include "tests/registration/cad_part.h"

#include "cad/cad_reader.h"
#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect::testing {

std::unique_ptr<Part> LoadPart(const std::string& path) {
  auto part = std::make_unique<Part>();
  CadReadSummary summary;
  Status st = ReadCadModel(path, CadReadOptions(), &part->model, &summary);
  EXPECT_TRUE(st.ok()) << st.ToString();
  if (!st.ok()) return nullptr;
  part->projector = CadProjector::Build(part->model, ProjectionOptions{}, &st);
  EXPECT_TRUE(part->projector) << st.ToString();
  return part->projector ? std::move(part) : nullptr;
}

PoseError RegisterNear(const Part& part, const Scan& scan_in_cad, const RegistrationOptions& options,
                       RegistrationSummary* out) {
  Rng& rng = TestRng();
  const RigidTransform scan_from_cad = RandomPose(300.0, &rng);
  Scan scan;
  for (const auto& p : scan_in_cad.points) scan.points.push_back(scan_from_cad * p);
  const RigidTransform truth = scan_from_cad.Inverse();
  const RigidTransform start = RandomPerturbation(10.0, 5.0, &rng) * truth;
  *out = RunRegistration(options, part.model, part.projector->index(), part.projector.get(), scan, nullptr, start);
  return ComparePoses(out->cad_from_scan, truth, scan_from_cad * part.model.BoundingBox().center());
}

}  // namespace cadinspect::testing
