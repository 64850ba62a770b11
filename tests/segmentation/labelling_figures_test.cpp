// The accuracy-figure helpers against closed forms: the distance to a face's boundary (a
// cylinder's seam and a hemisphere's pole are no boundary) and the figures' bookkeeping.
#include "tests/segmentation/labelling_figures.h"

#include <cmath>
#include <limits>

#include "cad/analytic_faces.h"
#include "tests/segmentation/test_parts.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The result is the nearest 0.1 mm sample of the tessellated boundary lowered by 0.05 mm, so
// it lies within 0.05 mm of the distance to the tessellated boundary; a 48-gon's chords lie
// inside an R = 8 mm circle by at most R (1 - cos(pi / 48)) = 0.017 mm.
constexpr double kBoundaryToleranceMm = 0.05 + 0.017 + 1e-9;

TEST(FaceBoundaryDistances, ShaftSeamAndPoleAreNoBoundary) {
  const CadModel shaft = testing::MakeCappedShaft();  // cylinder R 8, z in [0, 20]; cap above
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> feet;
  std::vector<double> expected;
  for (double angle : {0.0, 1e-3, 1.0, kPi, 2.0 * kPi - 1e-3}) {
    for (double z : {0.5, 5.0, 10.0, 17.0}) {
      ids.push_back(1);
      feet.emplace_back(8.0 * std::cos(angle), 8.0 * std::sin(angle), z);
      expected.push_back(std::min(z, 20.0 - z));  // to the end circles, never to the seam
    }
  }
  for (double latitude : {0.1, 0.7, 0.5 * kPi}) {
    for (double angle : {0.0, 2.0}) {
      ids.push_back(2);
      feet.emplace_back(8.0 * std::cos(latitude) * std::cos(angle),
                        8.0 * std::cos(latitude) * std::sin(angle), 20.0 + 8.0 * std::sin(latitude));
      expected.push_back(2.0 * 8.0 * std::sin(0.5 * latitude));  // chord to the rim at z = 20
    }
  }
  ids.push_back(0);  // an outlier
  feet.emplace_back(0.0, 0.0, 100.0);
  expected.push_back(std::numeric_limits<double>::infinity());

  const std::vector<double> d = testing::FaceBoundaryDistances(shaft.mesh, ids, feet);
  ASSERT_EQ(d.size(), feet.size());
  for (size_t i = 0; i + 1 < feet.size(); ++i) {
    EXPECT_NEAR(d[i], expected[i], kBoundaryToleranceMm) << "face " << ids[i] << " point " << feet[i].transpose();
  }
  EXPECT_TRUE(std::isinf(d.back()));
}

TEST(FaceBoundaryDistances, BoxTopToItsEdges) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);  // face 5: +z, z = 10
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> feet;
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0, 0), Eigen::Vector2d(19, 0), Eigen::Vector2d(-12, 14.5),
                                    Eigen::Vector2d(3, -7)}) {
    ids.push_back(5);
    feet.emplace_back(xy.x(), xy.y(), 10.0);
  }
  const std::vector<double> d = testing::FaceBoundaryDistances(box.mesh, ids, feet);
  for (size_t i = 0; i < feet.size(); ++i) {
    const double exact = std::min(20.0 - std::abs(feet[i].x()), 15.0 - std::abs(feet[i].y()));
    EXPECT_NEAR(d[i], exact, 0.05 + 1e-9) << feet[i].transpose();  // straight edges: sampling only
  }
}

TEST(MeasureLabelling, CountsAgainstTruth) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  ScanTruth truth;
  Labelling labelling;
  auto add = [&](int true_face, const Eigen::Vector3d& foot, int label) {
    PointTruth t;
    t.face_id = true_face;
    t.kind = true_face > 0 ? PointKind::kSurface : PointKind::kSpeckle;
    if (true_face > 0) t.foot_in_cad = foot;
    truth.points.push_back(t);
    PointLabel l;
    l.face_id = label;
    l.reason = label > 0 ? LabelReason::kLabelled : LabelReason::kDisagrees;
    labelling.labels.push_back(l);
  };
  add(5, {0, 0, 10}, 5);    // interior, right
  add(5, {1, 1, 10}, 0);    // interior, unlabelled
  add(5, {19.5, 0, 10}, 1); // 0.5 mm from the edge, wrong face
  add(5, {19.5, 1, 10}, 5); // near the edge, right
  add(0, {}, 0);            // outlier rejected
  add(0, {}, 3);            // outlier labelled
  const testing::LabellingFigures f = testing::MeasureLabelling(box, truth, labelling, 2.0);
  EXPECT_EQ(f.surface, 4);
  EXPECT_EQ(f.interior, 2);
  EXPECT_EQ(f.outliers, 2);
  EXPECT_DOUBLE_EQ(f.interior_correct, 0.5);
  EXPECT_DOUBLE_EQ(f.all_correct, 0.5);
  EXPECT_DOUBLE_EQ(f.mislabelled, 0.25);
  EXPECT_DOUBLE_EQ(f.outliers_rejected, 0.5);
}

}  // namespace
}  // namespace cadinspect
