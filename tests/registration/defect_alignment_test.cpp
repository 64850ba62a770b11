// Defect-aware registration on a real model (the deflector of ../shared/realdata, a curved
// sheet whose outer face carries ~40 % of the points): the simulator's scan with 10 % clutter
// and one large face offset along its normal. A translation fitting the offset face leaves only
// a few small faces off, more points fitting than at the truth: the defect model must see
// that the truth explains everything else. The pose must be the rest's, within 3 reported
// sigma of the truth, with that face alone left out of the fit at its offset.
#include <algorithm>
#include <map>

#include "acquisition/sensor_options.h"
#include "acquisition/simulator.h"
#include "registration/registration.h"
#include "tests/registration/analytic_part.h"
#include "tests/registration/cad_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr const char* kDeflector = "realdata/occt-deflector-iges/occ22470_DEFLETTORE.igs";

struct Simulated {
  Scan scan;
  ScanTruth truth;
};

Simulated Simulate(const testing::Part& part, const DefectSpec& defects, uint64_t seed) {
  SimulationOptions sim;
  EXPECT_TRUE(LoadSensorOptions(testing::FixturePath("demo/sensor.yaml"), &sim.sensor).ok());
  sim.sensor.outlier_fraction = 0.1;
  sim.scan_from_cad = RigidTransform::FromTranslationEulerDeg({10, -5, 0}, {3, -2, 30});
  sim.defects = defects;
  sim.seed = seed;
  Simulated out;
  const SimulationSummary ss = RunSimulation(sim, part.model, &out.scan, &out.truth);
  EXPECT_TRUE(ss.ok()) << ss.message;
  return out;
}

// The faces by how many surface points the scan has on them, most first.
std::vector<int> FacesByPoints(const ScanTruth& truth) {
  std::map<int, size_t> count;
  for (const PointTruth& p : truth.points) {
    if (p.kind == PointKind::kSurface) ++count[p.face_id];
  }
  std::vector<std::pair<size_t, int>> order;
  for (const auto& [face, n] : count) order.push_back({n, face});
  std::sort(order.rbegin(), order.rend());
  std::vector<int> out;
  for (const auto& entry : order) out.push_back(entry.second);
  return out;
}

TEST(DefectAlignment, DeflectorLargeFaceOffset) {
  const std::string path = testing::SharedPath(kDeflector);
  if (path.empty()) GTEST_SKIP() << "../shared/realdata not present";
  const auto part = testing::LoadPart(path);
  ASSERT_TRUE(part);
  const std::vector<int> faces = FacesByPoints(Simulate(*part, DefectSpec(), 1).truth);
  ASSERT_GE(faces.size(), 3u);
  const struct {
    int rank;  // 0: the face with the most points
    double offset_mm;
  } cases[] = {{0, -0.3}, {1, 0.3}};
  uint64_t seed = 2;
  for (const auto& c : cases) {
    const int face = faces[static_cast<size_t>(c.rank)];
    DefectSpec defects;
    Defect d;
    d.face_id = face;
    d.type = DefectType::kOffset;
    d.amount_mm = c.offset_mm;
    defects.defects.push_back(d);
    const Simulated sim = Simulate(*part, defects, seed++);
    Rng& rng = testing::TestRng();
    // Within half the sheet's 4 mm thickness of the truth (what the coarse stage gives): from
    // further off, closest points of one side of the sheet lie on the other.
    const RigidTransform start = testing::RandomPerturbation(0.5, 1.0, &rng) * sim.truth.cad_from_scan;
    RegistrationOptions options;
    options.coarse_alignment = CoarseAlignmentMode::kNever;
    const RegistrationSummary s =
        RunRegistration(options, part->model, part->projector->index(), part->projector.get(), sim.scan, nullptr, start);
    const std::string what = "face " + std::to_string(face) + " offset " + std::to_string(c.offset_mm) + ":\n";
    ASSERT_TRUE(s.ok()) << what << s.message;
    const PoseError e = ComparePoses(s.cad_from_scan, sim.truth.cad_from_scan,
                                     sim.truth.cad_from_scan.Inverse() * s.covariance_centre_in_cad);
    EXPECT_TRUE(s.reliable()) << what << s.FullReport();
    EXPECT_LE(e.rotation_deg, 3.0 * s.rotation_sigma_deg) << what << s.FullReport();
    EXPECT_LE(e.translation_mm, 3.0 * s.translation_sigma_mm) << what << s.FullReport();
    ASSERT_EQ(s.excluded_faces.size(), 1u) << what << s.FullReport();
    EXPECT_EQ(s.excluded_faces[0].face_id, face) << what;
    // The median of thousands of points at ~0.03 mm noise is good to ~1e-3 mm.
    EXPECT_NEAR(s.excluded_faces[0].offset_mm, c.offset_mm, 0.005) << what;
  }
}

}  // namespace
}  // namespace cadinspect
