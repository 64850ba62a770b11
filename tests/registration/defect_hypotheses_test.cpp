// Which faces are the defects: the paired cost comparison, the faces tried, and a flat plate
// whose two big faces carry equal shares, where either may be the offset one.
#include "registration/defect_hypotheses.h"

#include <cmath>

#include "registration/registration.h"
#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(DefectHypothesisOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(DefectHypothesisOptions().Check(&error)) << error;
  DefectHypothesisOptions bad;
  bad.min_share = 1.0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_EQ(error, "DefectHypothesisOptions::min_share = 1, must be in (0, 1)");
}

TEST(DefectHypotheses, CompareCostsSumsPairedDifferences) {
  // Differences 1, 1, 1, 1: sum 4, no spread. Then 0, 2, 0, 2: sum 4, sample variance 4/3,
  // standard error of the sum sqrt(4 * 4/3).
  EXPECT_DOUBLE_EQ(CompareCosts({1, 2, 3, 4}, {0, 1, 2, 3}).sum, 4.0);
  EXPECT_NEAR(CompareCosts({1, 2, 3, 4}, {0, 1, 2, 3}).standard_error, 0.0, 1e-12);
  const CostDifference d = CompareCosts({0, 2, 0, 2}, {0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(d.sum, 4.0);
  EXPECT_NEAR(d.standard_error, std::sqrt(4.0 * 4.0 / 3.0), 1e-12);
}

TEST(DefectHypotheses, TriesTheLargestFacesNotExcluded) {
  DefectHypothesisOptions o;  // 3 faces of >= 5 %
  const std::vector<FaceOffset> offsets = {{1, 400, 0.0, 0.01, 0.40}, {2, 30, 0.0, 0.01, 0.03},
                                           {3, 200, 0.0, 0.01, 0.20}, {4, 100, 0.3, 0.01, 0.10},
                                           {5, 150, 0.0, 0.01, 0.15}, {6, 90, 0.0, 0.01, 0.09}};
  EXPECT_EQ(CandidateDefectFaces(o, offsets, {}, {}), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(CandidateDefectFaces(o, offsets, {3}, {}), (std::vector<int>{1, 5, 4}));
  EXPECT_EQ(CandidateDefectFaces(o, offsets, {}, FaceMask{0, 0, 1, 1, 1, 0, 1}), (std::vector<int>{3, 4, 6}));
  FaceExclusionOptions exclusion;  // 3 s, >= 30 points
  EXPECT_TRUE(LeavesFacesOff(exclusion, offsets, {}, 0.01));   // face 4 at 30 s
  EXPECT_FALSE(LeavesFacesOff(exclusion, offsets, {}, 0.2));   // nothing beyond 0.6 mm
  EXPECT_TRUE(LeavesFacesOff(exclusion, offsets, {2}, 0.2));   // one excluded
}

// A 120 x 80 x 10 mm plate scanned from both sides (top and bottom 41 % of the points each),
// its top 0.3 mm too deep: fitting the bottom leaves the top off by -0.3 mm, and the plate
// moved down by 0.3 mm leaves the bottom off instead, the sides fitting either way. The scan
// cannot tell which face is off: flagged, never a reliable pose.
TEST(DefectHypotheses, PlateWithEqualFacesIsFlaggedAmbiguous) {
  using V = Eigen::Vector3d;
  using testing::Rect;
  const V x = V::UnitX(), y = V::UnitY(), z = V::UnitZ();
  // The plate between z = -5 and top_z: its top, bottom and four sides.
  auto plate = [&](double top_z) {
    const double h = top_z + 5.0;
    return testing::AnalyticSurface({Rect({-60, -40, top_z}, x, y, 120, 80), Rect({-60, -40, -5}, y, x, 80, 120),
                                     Rect({60, -40, -5}, y, z, 80, h), Rect({-60, -40, -5}, z, y, h, 80),
                                     Rect({-60, 40, -5}, z, x, h, 120), Rect({-60, -40, -5}, x, z, 120, h)});
  };
  const testing::AnalyticSurface nominal = plate(5.0);
  // As made: the top 0.3 mm too deep, the sides 0.3 mm shorter with it.
  const testing::AnalyticSurface made = plate(4.7);
  Rng& rng = testing::TestRng();
  testing::ScanSpec spec;
  spec.surface_points = 30000;
  spec.scan_from_cad = testing::RandomPose(50.0, &rng);
  const Scan scan = testing::MakeScan(made, spec, &rng);
  RegistrationOptions options;
  options.coarse_alignment = CoarseAlignmentMode::kNever;
  const RigidTransform start = testing::RandomPerturbation(2.0, 1.0, &rng) * spec.scan_from_cad.Inverse();
  const RegistrationSummary s = RunRegistration(options, nominal, nullptr, scan, nullptr, start);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(s.HasFlag(RegistrationFlag::kAmbiguousDefect)) << s.FullReport();
  EXPECT_FALSE(s.reliable());
  ASSERT_TRUE(s.has_alternative) << s.FullReport();
  ASSERT_EQ(s.excluded_faces.size(), 1u) << s.FullReport();
  ASSERT_EQ(s.alternative_excluded_faces.size(), 1u) << s.FullReport();
  // One explanation leaves the top out at -0.3 mm, the other the bottom at -0.3 mm (the plate
  // 0.3 mm lower: the bottom's points 0.3 mm inside), 0.3 mm apart along the plate's normal.
  std::vector<int> ids = {s.excluded_faces[0].face_id, s.alternative_excluded_faces[0].face_id};
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<int>{1, 2}));
  EXPECT_NEAR(s.excluded_faces[0].offset_mm, -0.3, 0.005);
  EXPECT_NEAR(s.alternative_excluded_faces[0].offset_mm, -0.3, 0.005);
  const RigidTransform between = s.alternative_cad_from_scan * s.cad_from_scan.Inverse();
  EXPECT_NEAR(std::abs(between.translation().z()), 0.3, 0.005);
}

// A 4 mm sheet (120 x 80 mm) scanned on both sides, its larger side (49 % of the points; the
// other 41 %, the four edges 10 %) 0.3 mm too high: 12 sigma of the noise, twice the +-0.15 mm
// band. The sheet moved up by 0.3 mm would fit the high side and leave the other side off
// instead; only the edges tell the two apart (their points would run 0.3 mm past the lower
// rim). The truth: the high side alone excluded at +0.3 mm and the pose within 3 of its sigma,
// or, if the edges do not tell, the pose flagged; never a reliable pose that calls the other
// side the defect.
TEST(DefectHypotheses, ThinSheetThickerOnOneSideIsFoundOrFlagged) {
  using V = Eigen::Vector3d;
  using testing::Rect;
  const V x = V::UnitX(), y = V::UnitY(), z = V::UnitZ();
  std::vector<testing::Patch> patches = {Rect({-60, -40, 2}, x, y, 120, 80), Rect({-60, -40, -2}, y, x, 80, 120),
                                         Rect({60, -40, -2}, y, z, 80, 4),   Rect({-60, -40, -2}, z, y, 4, 80),
                                         Rect({-60, 40, -2}, z, x, 4, 120),  Rect({-60, -40, -2}, x, z, 120, 4)};
  // Parts of each side hidden (where the sheet rests on its fixture), so that the shares differ.
  patches[0].exclude_centre = V(0, 0, 2);
  patches[0].exclude_radius = 25;
  patches[1].exclude_centre = V(0, 0, -2);
  patches[1].exclude_radius = 32;
  patches[0].offset_mm = 0.3;
  const testing::AnalyticSurface part(patches);
  Rng& rng = testing::TestRng();
  testing::ScanSpec spec;
  spec.surface_points = 30000;
  spec.outlier_fraction = 0.1;
  spec.scan_from_cad = testing::RandomPose(50.0, &rng);
  const Scan scan = testing::MakeScan(part, spec, &rng);
  RegistrationOptions options;
  options.coarse_alignment = CoarseAlignmentMode::kNever;
  const RigidTransform start = testing::RandomPerturbation(2.0, 1.0, &rng) * spec.scan_from_cad.Inverse();
  const RegistrationSummary s = RunRegistration(options, part, nullptr, scan, nullptr, start);
  ASSERT_TRUE(s.ok()) << s.message;
  if (!s.reliable()) {
    EXPECT_TRUE(s.HasFlag(RegistrationFlag::kAmbiguousDefect) || s.HasFlag(RegistrationFlag::kUnexplainedFace))
        << s.FullReport();
    return;
  }
  const RigidTransform& truth = spec.scan_from_cad;
  const PoseError e = ComparePoses(s.cad_from_scan, truth.Inverse(), truth * V::Zero());
  EXPECT_LE(e.rotation_deg, 3.0 * s.rotation_sigma_deg) << s.FullReport();
  EXPECT_LE(e.translation_mm, 3.0 * s.translation_sigma_mm) << s.FullReport();
  ASSERT_EQ(s.excluded_faces.size(), 1u) << s.FullReport();
  EXPECT_EQ(s.excluded_faces[0].face_id, 1);
  // The median of ~15 000 points with noise 0.025 mm: within 0.005 mm.
  EXPECT_NEAR(s.excluded_faces[0].offset_mm, 0.3, 0.005);
}

}  // namespace
}  // namespace cadinspect
