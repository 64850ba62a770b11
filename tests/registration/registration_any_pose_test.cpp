// RunRegistration from any pose on exact analytic parts: the coarse alignment's 24 axis
// permutations (+ flips of the first result), symmetric parts, and the guarantee that an
// unflagged pose is never a wrong one (80 % outliers, a different part).
#include <cmath>
#include <limits>

#include "registration/registration.h"
#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::MakeScan;
using testing::ScanSpec;

PoseError ErrorOf(const RegistrationSummary& s, const RigidTransform& scan_from_cad) {
  return ComparePoses(s.cad_from_scan, scan_from_cad.Inverse(), scan_from_cad * Eigen::Vector3d::Zero());
}

// Issue 5: from any rotation, the true pose (or one equivalent under the part's symmetry) in
// at least 19 of 20 random starts. 20 k points keep the 20 coarse alignments fast; the pose
// tolerance 0.01 deg / 0.01 mm is ~20x the estimator's spread at that size, far below the
// smallest wrong-pose offset (a symmetry-breaking feature is >= 10 mm).
TEST(Registration, ConvergesFromAnyPose) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  Rng& rng = testing::TestRng();
  int converged = 0;
  for (int run = 0; run < 20; ++run) {
    ScanSpec spec;
    spec.surface_points = 20000;
    spec.outlier_fraction = 0.2;
    spec.scan_from_cad = testing::RandomPose(200.0, &rng);
    const Scan scan = MakeScan(part, spec, &rng);
    RegistrationOptions options;
    options.seed = static_cast<uint64_t>(run + 1);
    const RegistrationSummary s = RunRegistration(options, part, nullptr, scan);
    const PoseError e = ErrorOf(s, spec.scan_from_cad);
    const bool ok = s.reliable() && e.rotation_deg < 0.01 && e.translation_mm < 0.01;
    converged += ok;
    // Never a confident wrong pose: an unflagged result is the right one.
    if (s.reliable()) EXPECT_TRUE(ok) << "run " << run << ": " << e.rotation_deg << " deg, " << e.translation_mm << " mm\n" << s.FullReport();
  }
  EXPECT_GE(converged, 19);
}

// The bare block: any of its four proper symmetries is a correct registration.
TEST(Registration, SymmetricPartConvergesToAnEquivalentPose) {
  const testing::AnalyticSurface part = testing::MakeBlock();
  Rng& rng = testing::TestRng();
  const std::vector<RigidTransform> symmetries = {
      RigidTransform(), RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {180, 0, 0}),
      RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {0, 180, 0}),
      RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {0, 0, 180})};
  int converged = 0;
  for (int run = 0; run < 5; ++run) {
    ScanSpec spec;
    spec.surface_points = 20000;
    spec.scan_from_cad = testing::RandomPose(100.0, &rng);
    const Scan scan = MakeScan(part, spec, &rng);
    const RegistrationSummary s = RunRegistration(RegistrationOptions(), part, nullptr, scan);
    double best = std::numeric_limits<double>::infinity();
    for (const RigidTransform& g : symmetries) {
      const PoseError e = ComparePoses(s.cad_from_scan, g * spec.scan_from_cad.Inverse(),
                                       spec.scan_from_cad * Eigen::Vector3d::Zero());
      best = std::min(best, e.rotation_deg + e.translation_mm);
    }
    // Equivalent poses must not be called ambiguous.
    EXPECT_FALSE(s.HasFlag(RegistrationFlag::kAmbiguousPose)) << s.message;
    converged += s.ok() && best < 0.02;
  }
  EXPECT_GE(converged, 5);
}

// 80 % outliers (beyond the median's breakdown point) or a scan of another part: correct, or
// flagged — never an unflagged pose more than 0.05 mm / 0.05 deg off.
TEST(Registration, NeverAConfidentWrongPose) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  Rng& rng = testing::TestRng();
  for (int run = 0; run < 3; ++run) {
    ScanSpec spec;
    spec.surface_points = 5000;
    spec.outlier_fraction = 0.8;
    spec.scan_from_cad = testing::RandomPerturbation(10.0, 5.0, &rng);
    const RegistrationSummary s = RunRegistration(RegistrationOptions(), part, nullptr, MakeScan(part, spec, &rng));
    const PoseError e = ErrorOf(s, spec.scan_from_cad);
    if (s.reliable()) {
      EXPECT_LE(e.rotation_deg, 0.05);
      EXPECT_LE(e.translation_mm, 0.05);
    }
  }
  ScanSpec spec;
  spec.surface_points = 20000;
  const Scan ball = MakeScan(testing::MakeBall(), spec, &rng);
  const RegistrationSummary s = RunRegistration(RegistrationOptions(), part, nullptr, ball);
  EXPECT_FALSE(s.reliable()) << s.FullReport();
}

}  // namespace
}  // namespace cadinspect
