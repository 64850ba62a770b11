// RunRegistration against exact analytic parts: accuracy from a nearby start with clutter,
// any-pose convergence, unreliability flags, bad input.
#include "registration/registration.h"

#include <cmath>
#include <limits>

#include "registration/lmeds_icp.h"
#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::MakeScan;
using testing::ScanSpec;

// Pose error measured at the part's centre (the CAD origin of the test parts), which
// ComparePoses takes in the source (scan) frame.
PoseError ErrorOf(const RegistrationSummary& s, const RigidTransform& scan_from_cad) {
  return ComparePoses(s.cad_from_scan, scan_from_cad.Inverse(), scan_from_cad * Eigen::Vector3d::Zero());
}

TEST(RegistrationOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(RegistrationOptions().Check(&error)) << error;
}

TEST(RegistrationOptions, CheckNamesTheField) {
  RegistrationOptions o;
  o.reliability.min_inlier_fraction = 1.2;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_EQ(error,
            "RegistrationOptions::reliability: RegistrationReliabilityOptions::min_inlier_fraction = 1.2, "
            "must be in [0, 1]");
}

TEST(RegistrationOptions, CheckReachesEveryStage) {
  std::string error;
  RegistrationOptions lmeds;
  lmeds.lmeds.icp.max_iterations = 0;
  EXPECT_FALSE(lmeds.Check(&error));
  EXPECT_EQ(error, "RegistrationOptions::lmeds: LmedsOptions::icp: IcpOptions::max_iterations = 0, must be >= 1");
  RegistrationOptions inlier_icp;
  inlier_icp.inlier_icp.convergence_tolerance = -1.0;
  EXPECT_FALSE(inlier_icp.Check(&error));
  EXPECT_EQ(error.rfind("RegistrationOptions::inlier_icp: IcpOptions::convergence_tolerance", 0), 0u) << error;
  RegistrationOptions refinement;
  refinement.refinement.max_passes = 0;
  EXPECT_FALSE(refinement.Check(&error));
  EXPECT_EQ(error, "RegistrationOptions::refinement: InlierRefinementOptions::max_passes = 0, must be >= 1");
  RegistrationOptions coarse;
  coarse.coarse.sample_size = 3;
  EXPECT_FALSE(coarse.Check(&error));
  EXPECT_EQ(error, "RegistrationOptions::coarse: CoarseAlignmentOptions::sample_size = 3, must be >= 6");
  RegistrationOptions extent;
  extent.max_extent_ratio = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(extent.Check(&error));
  EXPECT_EQ(error, "RegistrationOptions::max_extent_ratio = inf, must be finite and > 1");
}

TEST(RegistrationEnums, RoundTrip) {
  for (int i = 0; i <= static_cast<int>(RegistrationFlag::kUnexplainedFace); ++i) {
    RegistrationFlag f;
    ASSERT_TRUE(FromString(ToString(static_cast<RegistrationFlag>(i)), &f));
    EXPECT_EQ(static_cast<int>(f), i);
  }
  using Termination = RegistrationSummary::Termination;
  for (int i = 0; i <= static_cast<int>(Termination::kCancelled); ++i) {
    Termination t;
    ASSERT_TRUE(FromString(ToString(static_cast<Termination>(i)), &t));
    EXPECT_EQ(static_cast<int>(t), i);
  }
  CoarseAlignmentMode m;
  EXPECT_TRUE(FromString("never", &m));
  EXPECT_EQ(m, CoarseAlignmentMode::kNever);
  EXPECT_FALSE(FromString("sometimes", &m));
}

class NearStart : public ::testing::TestWithParam<double> {};

// Issue 5 accuracy: 200 k points, sigma 0.025 mm, start within 10 deg / 5 mm, 0/30/50 %
// outliers: <= 0.0005 deg and <= 0.0005 mm at the centre. With exact distances the estimator's
// own spread is sigma / sqrt(N) ~ 6e-5 mm and ~1e-4 deg over a ~70 mm radius, so the bound
// holds with margin; the error must also agree with the reported 1-sigma (<= 6 sigma).
TEST_P(NearStart, RecoversPoseWithClutter) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  Rng& rng = testing::TestRng();
  ScanSpec spec;
  spec.surface_points = static_cast<size_t>(200000 * (1.0 - GetParam()));
  spec.outlier_fraction = GetParam();
  spec.scan_from_cad = RigidTransform::FromTranslationEulerDeg({400, -50, 300}, {20, -35, 110});
  const Scan scan = MakeScan(part, spec, &rng);
  const RigidTransform start = testing::RandomPerturbation(10.0, 5.0, &rng) * spec.scan_from_cad.Inverse();
  RegistrationOptions options;
  options.coarse_alignment = CoarseAlignmentMode::kNever;
  const RegistrationSummary s = RunRegistration(options, part, nullptr, scan, nullptr, start);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(s.reliable()) << s.FullReport();
  const PoseError e = ErrorOf(s, spec.scan_from_cad);
  EXPECT_LE(e.rotation_deg, 0.0005) << s.FullReport();
  EXPECT_LE(e.translation_mm, 0.0005) << s.FullReport();
  EXPECT_LE(e.rotation_deg, 6.0 * s.rotation_sigma_deg);
  // Translation error is measured at the origin, the covariance at the inlier centroid; both
  // are within ~25 mm, which adds at most 25 mm * rotation error ~ 2e-4 mm.
  EXPECT_LE(e.translation_mm, 6.0 * s.translation_sigma_mm + 25.0 * e.rotation_deg * M_PI / 180.0);
  // Inliers: the surface points within 2.5 s (98.8 % of a 1-D Gaussian for the normal
  // component) plus the few outliers that happen to lie that close to the surface.
  EXPECT_NEAR(s.inlier_fraction, (1.0 - GetParam()) * 0.988, 0.01 + 0.02 * GetParam());
  EXPECT_NEAR(s.rms_residual_mm, 0.025, 0.004);  // sigma of the normal component, truncated at 2.5 s
}
INSTANTIATE_TEST_SUITE_P(Outliers, NearStart, ::testing::Values(0.0, 0.3, 0.5));

// A plane-only scan leaves 3 DOF free (2 shifts, the turn about the normal), a cylinder-only
// scan 2 (the shift along and the turn about the axis): near-zero eigenvalues, flagged.
TEST(Registration, FlagsUnobservableDegreesOfFreedom) {
  for (const auto& [part, free_dof] : {std::pair{testing::MakePlaneOnly(), 3}, std::pair{testing::MakeCylinderOnly(), 2}}) {
    ScanSpec spec;
    spec.surface_points = 20000;
    const Scan scan = MakeScan(part, spec, &testing::TestRng());
    RegistrationOptions options;
    options.coarse_alignment = CoarseAlignmentMode::kNever;
    const RegistrationSummary s = RunRegistration(options, part, nullptr, scan);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_FALSE(s.reliable());
    EXPECT_TRUE(s.HasFlag(RegistrationFlag::kUnobservableDof)) << s.FullReport();
    // Exactly free_dof eigenvalues vanish (up to round-off); the others are O(1).
    for (int k = 0; k < 6; ++k) {
      if (k < free_dof) EXPECT_LT(s.relative_eigenvalues(k), 1e-6) << k;
      else EXPECT_GT(s.relative_eigenvalues(k), 0.05) << k;
    }
    EXPECT_TRUE(std::isinf(s.rotation_sigma_deg) || std::isinf(s.translation_sigma_mm));
  }
}

TEST(Registration, BadInputEndsWithoutAPose) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  auto run = [&](const Scan& scan) { return RunRegistration(RegistrationOptions(), part, nullptr, scan); };
  const RegistrationSummary empty = run(Scan());
  EXPECT_EQ(empty.termination, RegistrationSummary::Termination::kBadInput);
  EXPECT_EQ(empty.message, "the scan is empty");
  Scan tiny;
  tiny.points.assign(30, Eigen::Vector3d(1, 2, 3));
  const RegistrationSummary few = run(tiny);
  EXPECT_EQ(few.termination, RegistrationSummary::Termination::kBadInput);
  EXPECT_NE(few.message.find("30 finite points"), std::string::npos) << few.message;
  Scan nan;
  nan.points.assign(5000, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  const RegistrationSummary all_nan = run(nan);
  EXPECT_EQ(all_nan.termination, RegistrationSummary::Termination::kBadInput);
  EXPECT_NE(all_nan.message.find("no finite point"), std::string::npos) << all_nan.message;
  // The same scan in micrometres read as millimetres: 1000x the CAD.
  ScanSpec spec;
  spec.surface_points = 5000;
  Scan big = MakeScan(part, spec, &testing::TestRng());
  for (auto& p : big.points) p *= 1000.0;
  const RegistrationSummary units = run(big);
  EXPECT_EQ(units.termination, RegistrationSummary::Termination::kBadInput);
  EXPECT_FALSE(units.reliable());
  EXPECT_EQ(units.message, "scan extent " + std::to_string(std::lround(units.scan_extent_mm)) + " mm vs CAD " +
                               std::to_string(std::lround(units.cad_extent_mm)) + " mm: check --units");
  EXPECT_NEAR(units.scan_extent_mm / units.cad_extent_mm, 1000.0, 20.0);
  RegistrationOptions bad;
  bad.lmeds.num_trials = 0;
  EXPECT_EQ(RunRegistration(bad, part, nullptr, big).termination, RegistrationSummary::Termination::kBadInput);
}

TEST(Registration, CancelledBeforeStartEndsCancelled) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  ScanSpec spec;
  spec.surface_points = 5000;
  const Scan scan = MakeScan(part, spec, &testing::TestRng());
  Progress progress;
  progress.Cancel();
  const RegistrationSummary s = RunRegistration(RegistrationOptions(), part, nullptr, scan, &progress);
  EXPECT_EQ(s.termination, RegistrationSummary::Termination::kCancelled);
  EXPECT_FALSE(s.reliable());
}

}  // namespace
}  // namespace cadinspect
