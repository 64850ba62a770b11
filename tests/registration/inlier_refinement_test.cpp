#include "registration/inlier_refinement.h"

#include <cmath>

#include "registration/icp.h"
#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(InlierRefinementOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(InlierRefinementOptions().Check(&error)) << error;
  InlierRefinementOptions bad;
  bad.max_rounds_per_pass = 0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_EQ(error, "InlierRefinementOptions::max_rounds_per_pass = 0, must be >= 1");
}

// The bracket (exact distances) with 30 % clutter, sigma 0.025 mm, 20 k points, from a start
// 0.05 deg / 0.05 mm off the truth (identity) with the LMedS stage's kind of scale.
struct Case {
  testing::AnalyticSurface part = testing::MakeBracket();
  Scan scan;
  RigidTransform start;
  Case() {
    testing::ScanSpec spec;
    spec.outlier_fraction = 0.3;
    Rng& rng = testing::TestRng();
    scan = MakeScan(part, spec, &rng);
    start = testing::RandomPerturbation(0.05, 0.05, &rng);
  }
};

// Largest motion of the scan's points between two poses: centre shift + turn x RMS radius.
double Motion(const RigidTransform& a, const RigidTransform& b, const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  const PoseError e = ComparePoses(a, b, c);
  return e.translation_mm + e.rotation_deg * M_PI / 180.0 * SampleScale(points);
}

// With exact distances the estimator's spread is sigma / sqrt(14 k inliers) ~ 2e-4 mm at the
// centre, and for the turn about the long axis (lever: the 80 x 40 mm section, RMS radius
// ~25 mm) ~7e-6 rad ~ 4e-4 deg: 1e-3 mm and 2e-3 deg are ~5 sigma.
// s estimates the noise: within 5 % of sigma (Rousseeuw's scale on 14 k points is good to ~1 %;
// the 2.5 s cut trims the Gaussian tails, which lowers s by a few per cent at most).
TEST(InlierRefinement, RecoversThePoseWithClutter) {
  const Case c;
  const InlierRefinementResult r =
      RefineOnInliers(InlierRefinementOptions(), c.part, c.part, c.scan.points, c.start, 0.05);
  ASSERT_TRUE(r.converged);
  const PoseError e = ComparePoses(r.cad_from_scan, RigidTransform(), Eigen::Vector3d::Zero());
  EXPECT_LT(e.translation_mm, 1e-3);
  EXPECT_LT(e.rotation_deg, 2e-3);
  EXPECT_NEAR(r.scale_mm, 0.025, 0.05 * 0.025);
}

// The linearised rounds between passes change how fast the refinement gets there, not where:
// against one step per pass (re-projecting every round), both run to a settling distance of
// 1e-4 s, the poses agree to 1e-3 s (1e-3 s ~ 3e-5 mm here, ~0.15 of the estimator's spread),
// with fewer closest-point passes.
TEST(InlierRefinement, LinearisedRoundsReachTheSamePoseWithFewerPasses) {
  const Case c;
  InlierRefinementOptions linearised;
  linearised.fine_settle_fraction = 1e-4;
  InlierRefinementOptions one_step = linearised;
  one_step.max_rounds_per_pass = 1;
  one_step.max_passes = 200;
  const InlierRefinementResult a = RefineOnInliers(linearised, c.part, c.part, c.scan.points, c.start, 0.05);
  const InlierRefinementResult b = RefineOnInliers(one_step, c.part, c.part, c.scan.points, c.start, 0.05);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(b.converged);
  EXPECT_LT(Motion(a.cad_from_scan, b.cad_from_scan, c.scan.points), 1e-3 * a.scale_mm);
  EXPECT_NEAR(a.scale_mm, b.scale_mm, 1e-3 * a.scale_mm);
  EXPECT_LT(a.passes, b.passes);
}

// The hits handed back are those of a new pass at the returned pose (the registration's
// final residuals reuse them instead of projecting the refinement set again), on the second
// surface when there are two.
TEST(InlierRefinement, ReturnsTheHitsOfItsPose) {
  const Case c;
  const testing::AnalyticSurface fine = testing::MakeBracket();
  const InlierRefinementResult r =
      RefineOnInliers(InlierRefinementOptions(), c.part, fine, c.scan.points, c.start, 0.05);
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.hits.size(), c.scan.points.size());
  EXPECT_GT(r.search_radius_mm, 0.0);
  std::vector<Eigen::Vector3d> moved;
  for (const auto& p : c.scan.points) moved.push_back(r.cad_from_scan * p);
  std::vector<SurfacePoint> again;
  fine.Closest(moved, r.search_radius_mm, &again);
  size_t found = 0;
  for (size_t i = 0; i < again.size(); ++i) {
    ASSERT_EQ(again[i].found, r.hits[i].found) << i;
    if (!again[i].found) continue;
    ++found;
    EXPECT_EQ(again[i].distance_mm, r.hits[i].distance_mm) << i;
  }
  EXPECT_GT(found, c.scan.points.size() / 2);
}

}  // namespace
}  // namespace cadinspect
