// Defect-aware alignment on the bracket (exact distances): a face machined too deep or too
// high by a large share of the points leaves the fit, and the pose is the rest's.
#include "registration/face_offsets.h"

#include <algorithm>
#include <cmath>

#include "registration/registration.h"
#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::MakeScan;
using testing::ScanSpec;

TEST(FaceExclusionOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(FaceExclusionOptions().Check(&error)) << error;
  FaceExclusionOptions bad;
  bad.readmit_scales = 4.0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_EQ(error, "FaceExclusionOptions::readmit_scales = 4, must be in (0, exclude_scales]");
}

// The bracket's patches as faces 1..9: 1 top (34 % of the scanned area), 3 +x side, 4 -x,
// 5 +y, 6 -y, 7 boss wall, 8 boss top, 9 bump.
constexpr int kTop = 1;
constexpr int kPlusY = 5;

Scan OffsetScan(testing::AnalyticSurface* part, int face, double offset_mm, double outliers,
                const RigidTransform& scan_from_cad, Rng* rng) {
  std::vector<testing::Patch> patches = part->patches();
  patches[static_cast<size_t>(face - 1)].offset_mm = offset_mm;
  const testing::AnalyticSurface offset(patches);
  ScanSpec spec;
  spec.surface_points = 30000;
  spec.outlier_fraction = outliers;
  spec.scan_from_cad = scan_from_cad;
  return MakeScan(offset, spec, rng);
}

TEST(FaceOffsets, MeasuresEachFacesMedian) {
  testing::AnalyticSurface part = testing::MakeBracket();
  const Scan scan = OffsetScan(&part, kTop, -0.3, 0.0, RigidTransform(), &testing::TestRng());
  const std::vector<FaceOffset> offsets = MeasureFaceOffsets(part, scan.points, RigidTransform(), 1.0);
  ASSERT_EQ(offsets.size(), 9u);  // the hidden bottom's points are clutter's plate
  double share = 0.0;
  for (const FaceOffset& f : offsets) {
    share += f.share;
    if (f.face_id == 2) continue;  // the hidden bottom: points of the sides' lower edges
    // The median of >= 1000 points at sigma 0.025 mm is good to ~1e-3 mm.
    EXPECT_NEAR(f.offset_mm, f.face_id == kTop ? -0.3 : 0.0, 0.005) << "face " << f.face_id;
  }
  EXPECT_NEAR(share, 1.0, 1e-9);
}

TEST(FaceOffsets, ExcludesBeyondTheLimitAndReadmitsWithHysteresis) {
  const FaceExclusionOptions o;  // 3 s out, back within 1.5 s, >= 30 points
  const std::vector<FaceOffset> offsets = {{1, 100, -0.3, 0.01, 0.3},
                                           {2, 100, 0.05, 0.015, 0.3},
                                           {3, 10, 1.0, 0.01, 0.01},
                                           {4, 100, 0.02, 0.01, 0.3},
                                           {5, 100, 0.2, 0.05, 0.1}};
  // s = 0.01: face 1 (30 s) and face 2 (5 s) leave; face 3 has too few points to be judged,
  // face 5's points spread too wide for a coherent offset.
  EXPECT_EQ(FacesToExclude(o, offsets, {}, 0.01, {}), (std::vector<int>{1, 2}));
  // Face 4 (2 s) stays out once out; it would not have left.
  EXPECT_EQ(FacesToExclude(o, offsets, {4}, 0.01, {}), (std::vector<int>{1, 2, 4}));
  // Faces outside the fitted set are not judged.
  EXPECT_EQ(FacesToExclude(o, offsets, {}, 0.01, FaceMask{0, 0, 1, 1, 1}), (std::vector<int>{2}));
}

TEST(FaceOffsets, UnexplainedFacesSitOffWithoutSittingTogether) {
  const FaceExclusionOptions o;  // off beyond 3 s, spread beyond 2 s, >= 5 % of the points
  const std::vector<FaceOffset> offsets = {{1, 100, -0.2, 0.3, 0.4},    // off and spread: unexplained
                                           {2, 100, -0.3, 0.01, 0.3},   // one offset: a defect
                                           {3, 100, 0.005, 0.3, 0.2},   // spread about 0: a bump
                                           {4, 100, 0.2, 0.3, 0.04},    // too small a share
                                           {5, 10, 0.2, 0.3, 0.06}};    // too few points
  const auto ids = [](const std::vector<FaceOffset>& faces) {
    std::vector<int> out;
    for (const FaceOffset& f : faces) out.push_back(f.face_id);
    return out;
  };
  EXPECT_EQ(ids(UnexplainedFaces(o, offsets, {}, 0.01, {})), (std::vector<int>{1}));
  // Excluded faces are explained by their offset; faces outside the fitted set are not judged.
  EXPECT_TRUE(UnexplainedFaces(o, offsets, {1}, 0.01, {}).empty());
  EXPECT_TRUE(UnexplainedFaces(o, offsets, {}, 0.01, FaceMask{0, 0, 1, 1, 1}).empty());
}

// RunRegistration with 10 % clutter, the +y side (18 % of the part's points) off by -0.3,
// +0.3 and -1 mm: the pose is the rest's, within 3 of its reported sigma, and the side is
// reported as excluded with its offset. (A shift along y would fit it instead, leaving the -y
// side, and the boss wall and bump on their y-facing halves, off: more faces and points.)
TEST(FaceOffsets, RegistrationIsNotPulledByAnOffsetFace) {
  for (double offset : {-0.3, 0.3, -1.0}) {
    testing::AnalyticSurface part = testing::MakeBracket();
    Rng& rng = testing::TestRng();
    const RigidTransform truth = testing::RandomPose(50.0, &rng);
    const Scan scan = OffsetScan(&part, kPlusY, offset, 0.1, truth, &rng);
    RegistrationOptions options;
    options.coarse_alignment = CoarseAlignmentMode::kNever;
    const RigidTransform start = testing::RandomPerturbation(5.0, 3.0, &rng) * truth.Inverse();
    const RegistrationSummary s = RunRegistration(options, part, nullptr, scan, nullptr, start);
    ASSERT_TRUE(s.ok()) << s.message;
    const PoseError e = ComparePoses(s.cad_from_scan, truth.Inverse(), truth * Eigen::Vector3d::Zero());
    EXPECT_TRUE(s.reliable()) << offset << ": " << s.FullReport();
    EXPECT_LE(e.rotation_deg, 3.0 * s.rotation_sigma_deg) << offset << ": " << s.FullReport();
    EXPECT_LE(e.translation_mm, 3.0 * s.translation_sigma_mm) << offset << ": " << s.FullReport();
    ASSERT_EQ(s.excluded_faces.size(), 1u) << offset << ": " << s.FullReport();
    EXPECT_EQ(s.excluded_faces[0].face_id, kPlusY);
    EXPECT_NEAR(s.excluded_faces[0].offset_mm, offset, 0.005);
    EXPECT_NEAR(s.robust_scale_mm, 0.025, 0.1 * 0.025);
  }
}

// alignment_face_ids: the pose fitted on the sides, boss and bump only (a datum alignment);
// the top, 0.3 mm too deep on 34 % of the points, is measured, not aligned on, and not judged
// for exclusion.
TEST(FaceOffsets, AlignmentFacesAloneHoldThePose) {
  testing::AnalyticSurface part = testing::MakeBracket();
  Rng& rng = testing::TestRng();
  const RigidTransform truth = testing::RandomPose(50.0, &rng);
  const Scan scan = OffsetScan(&part, kTop, -0.3, 0.1, truth, &rng);
  RegistrationOptions options;
  options.coarse_alignment = CoarseAlignmentMode::kNever;
  options.alignment_face_ids = {3, 4, 5, 6, 7, 8, 9};
  const RigidTransform start = testing::RandomPerturbation(5.0, 3.0, &rng) * truth.Inverse();
  const RegistrationSummary s = RunRegistration(options, part, nullptr, scan, nullptr, start);
  ASSERT_TRUE(s.ok()) << s.message;
  const PoseError e = ComparePoses(s.cad_from_scan, truth.Inverse(), truth * Eigen::Vector3d::Zero());
  EXPECT_TRUE(s.reliable()) << s.FullReport();
  EXPECT_LE(e.rotation_deg, 3.0 * s.rotation_sigma_deg) << s.FullReport();
  EXPECT_LE(e.translation_mm, 3.0 * s.translation_sigma_mm) << s.FullReport();
  EXPECT_TRUE(s.excluded_faces.empty()) << s.FullReport();
  EXPECT_EQ(s.alignment_face_ids, options.alignment_face_ids);
  // The top's points are not the pose's inliers.
  const std::vector<FaceOffset> offsets = MeasureFaceOffsets(part, scan.points, s.cad_from_scan, 1.0);
  const auto top = std::find_if(offsets.begin(), offsets.end(), [](const FaceOffset& f) { return f.face_id == kTop; });
  ASSERT_NE(top, offsets.end());
  EXPECT_NEAR(top->offset_mm, -0.3, 0.005);
  EXPECT_LT(s.inlier_fraction, 1.0 - top->share * 0.9);
}

}  // namespace
}  // namespace cadinspect
