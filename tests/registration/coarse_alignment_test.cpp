#include "registration/coarse_alignment.h"

#include <set>

#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(CoarseAlignmentOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(CoarseAlignmentOptions().Check(&error)) << error;
  CoarseAlignmentOptions bad;
  bad.ambiguity_score_ratio = 0.5;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_EQ(error, "CoarseAlignmentOptions::ambiguity_score_ratio = 0.5, must be >= 1");
}

TEST(CoarseAlignment, TwentyFourDistinctProperRotations) {
  const std::vector<Eigen::Matrix3d> rotations = ProperAxisPermutations();
  ASSERT_EQ(rotations.size(), 24u);
  std::set<std::vector<int>> distinct;
  for (const Eigen::Matrix3d& r : rotations) {
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
    EXPECT_THAT(Eigen::Matrix3d(r * r.transpose()), EigenNear(Eigen::Matrix3d::Identity(), 1e-15));
    std::vector<int> key;
    for (int i = 0; i < 9; ++i) key.push_back(static_cast<int>(r.data()[i]));
    distinct.insert(key);
  }
  EXPECT_EQ(distinct.size(), 24u);
}

// Uniform points in a 120 x 80 x 40 box: moments a^2 / 12, axes along x, y, z.
TEST(CoarseAlignment, PrincipalAxesOfABox) {
  Rng& rng = testing::TestRng();
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 50000; ++i) points.emplace_back(rng.Uniform(-60, 60) + 5, rng.Uniform(-40, 40), rng.Uniform(-20, 20));
  Eigen::Vector3d c, m;
  Eigen::Matrix3d a;
  PrincipalAxes(points, &c, &a, &m);
  EXPECT_THAT(c, EigenNear(Eigen::Vector3d(5, 0, 0), 0.6));  // 3 sigma of the mean, 60 / sqrt(3 N)
  EXPECT_NEAR(std::abs(a(0, 0)), 1.0, 1e-3);
  EXPECT_NEAR(std::abs(a(1, 1)), 1.0, 1e-3);
  EXPECT_NEAR(a.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(m(0), 1200.0, 20.0);  // 120^2 / 12, sampling error ~0.6 %
  EXPECT_NEAR(m(2), 133.3, 3.0);
}

TEST(CoarseAlignment, IsSymmetryKnowsTheBlocksTurns) {
  const testing::AnalyticSurface block = testing::MakeBlock();
  const std::vector<Eigen::Vector3d> samples = block.SamplePoints(5000, 3);
  EXPECT_TRUE(IsSymmetry(block, samples, RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {0, 0, 180}), 1e-6));
  EXPECT_TRUE(IsSymmetry(block, samples, RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {180, 0, 0}), 1e-6));
  EXPECT_FALSE(IsSymmetry(block, samples, RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {0, 0, 90}), 0.1));
  const testing::AnalyticSurface bracket = testing::MakeBracket();
  EXPECT_FALSE(IsSymmetry(bracket, bracket.SamplePoints(5000, 3),
                          RigidTransform::FromTranslationEulerDeg({0, 0, 0}, {0, 0, 180}), 0.1));
}

// From an arbitrary rotation the best candidate is within the least-squares refinement's
// reach (0.5 deg / 0.5 mm; the final stages take it to the noise level).
TEST(CoarseAlignment, FindsTheBracketFromAnyRotation) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  Rng& rng = testing::TestRng();
  for (int run = 0; run < 3; ++run) {
    testing::ScanSpec spec;
    spec.surface_points = 10000;
    spec.scan_from_cad = testing::RandomPose(100.0, &rng);
    const Scan scan = MakeScan(part, spec, &rng);
    const CoarseAlignmentResult r = RunCoarseAlignment(CoarseAlignmentOptions(), part, scan.points, RigidTransform(), 11);
    ASSERT_FALSE(r.candidates.empty());
    EXPECT_FALSE(r.ambiguous) << r.ambiguity;
    const PoseError e = ComparePoses(r.candidates.front().cad_from_scan, spec.scan_from_cad.Inverse(),
                                     spec.scan_from_cad * Eigen::Vector3d::Zero());
    EXPECT_LT(e.rotation_deg, 0.5) << run;
    EXPECT_LT(e.translation_mm, 0.5) << run;
  }
}

// Far-off starts stop after the first ICP round; the rest are refined and returned, and the
// best is still the bracket's pose (same bounds as above).
TEST(CoarseAlignment, StopsFarOffStartsEarly) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  Rng& rng = testing::TestRng();
  testing::ScanSpec spec;
  spec.surface_points = 10000;
  spec.outlier_fraction = 0.2;
  spec.scan_from_cad = testing::RandomPose(100.0, &rng);
  const Scan scan = MakeScan(part, spec, &rng);
  const CoarseAlignmentResult r = RunCoarseAlignment(CoarseAlignmentOptions(), part, scan.points, RigidTransform(), 12);
  EXPECT_GE(r.num_starts, 25);  // the initial pose + the 24 axis permutations at least
  EXPECT_GT(r.num_stopped_early, 0);
  EXPECT_GE(r.num_starts - r.num_stopped_early, 8);  // the best quarter, at least 8, go on
  EXPECT_EQ(r.candidates.size(), static_cast<size_t>(r.num_starts - r.num_stopped_early));
  ASSERT_FALSE(r.candidates.empty());
  const PoseError e = ComparePoses(r.candidates.front().cad_from_scan, spec.scan_from_cad.Inverse(),
                                   spec.scan_from_cad * Eigen::Vector3d::Zero());
  EXPECT_LT(e.rotation_deg, 0.5);
  EXPECT_LT(e.translation_mm, 0.5);
}

}  // namespace
}  // namespace cadinspect
