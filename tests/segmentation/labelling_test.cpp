#include "segmentation/labelling.h"

#include <cmath>
#include <limits>

#include "cad/analytic_faces.h"
#include "tests/segmentation/test_parts.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSigma = 0.025;   // the issue's sensor noise, mm
constexpr double kSpacing = 0.3;   // mean point spacing of the synthetic clouds, mm

std::unique_ptr<CadProjector> Projector(const CadModel& model) {
  Status status;
  auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return projector;
}

// The issue's accuracy figures for one labelling against truth.
struct Accuracy {
  double interior_correct = 0.0;  // of surface points > 3 neighbourhood radii from a boundary
  double all_correct = 0.0;       // of all surface points
  double mislabelled = 0.0;       // of all surface points: a wrong face (not unlabelled)
  double outliers_rejected = 0.0; // of the distinguishable outliers: OUTLIER or unlabelled
  int surface = 0, interior = 0, outliers = 0, indistinguishable = 0;
};

// Radius of a k-nearest neighbourhood at kSpacing: k = pi r^2 / spacing^2.
double NeighbourhoodRadius(int k) { return kSpacing * std::sqrt(k / kPi); }

Accuracy Measure(const CadProjector& projector, const testing::SampledCloud& cloud,
                 const Labelling& labelling, const SegmentationOptions& options) {
  Accuracy a;
  const double interior_mm = 3.0 * NeighbourhoodRadius(options.neighbours);
  int interior_ok = 0, all_ok = 0, wrong = 0, rejected = 0;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const PointLabel& l = labelling.labels[i];
    const int truth = cloud.true_face[i];
    if (truth > 0) {
      ++a.surface;
      all_ok += l.face_id == truth;
      wrong += l.face_id != 0 && l.face_id != truth;
      if (cloud.boundary_distance[i] > interior_mm) {
        ++a.interior;
        interior_ok += l.face_id == truth;
      }
    } else {
      // A uniform outlier that happens to lie on a face within max_point_residual_mm
      // (6 sigma) is a surface point to any sensor: it is not counted either way.
      const SurfaceProjection proj = projector.Project(cloud.points[i], options.max_point_residual_mm);
      if (proj.found() && std::abs(proj.signed_distance_mm) <= options.max_point_residual_mm) {
        ++a.indistinguishable;
        continue;
      }
      ++a.outliers;
      rejected += l.face_id == 0;
    }
  }
  a.interior_correct = static_cast<double>(interior_ok) / std::max(1, a.interior);
  a.all_correct = static_cast<double>(all_ok) / std::max(1, a.surface);
  a.mislabelled = static_cast<double>(wrong) / std::max(1, a.surface);
  a.outliers_rejected = a.outliers > 0 ? static_cast<double>(rejected) / a.outliers : 1.0;
  return a;
}

// Samples faces, adds 30 % uniform outliers in the part's box grown by 3 mm, computes the
// boundary distances.
testing::SampledCloud Cloud(const CadModel& model, const CadProjector& projector,
                            const std::vector<int>& faces, double outlier_fraction,
                            const testing::Displacement& displacement = nullptr) {
  testing::SampledCloud cloud;
  Rng& rng = testing::TestRng();
  testing::SampleFaces(model, faces, kSpacing, 0.0, rng, &cloud, displacement);
  const std::vector<Eigen::Vector3d> feet = cloud.points;  // before noise: the true feet
  testing::ComputeBoundaryDistances(projector, feet, 5.0, &cloud);
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    // Noise along the outward normal of the nominal face at the foot.
    const SurfaceProjection proj = projector.Project(feet[i], 1.0);
    cloud.points[i] += rng.Normal(0.0, kSigma) * proj.normal;
  }
  if (outlier_fraction > 0.0) {
    Eigen::AlignedBox3d box = model.BoundingBox();
    box.min() -= Eigen::Vector3d::Constant(3.0);
    box.max() += Eigen::Vector3d::Constant(3.0);
    testing::AddUniformOutliers(box, outlier_fraction, rng, &cloud);
  }
  return cloud;
}

void ExpectIssueAccuracy(const Accuracy& a) {
  // The segmentation's accuracy goals, as stated.
  EXPECT_GE(a.interior_correct, 0.995) << a.interior << " interior points";
  EXPECT_GE(a.all_correct, 0.97) << a.surface << " surface points";
  EXPECT_LE(a.mislabelled, 0.003);
  EXPECT_GE(a.outliers_rejected, 0.99) << a.outliers << " outliers";
}

TEST(SegmentationOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(SegmentationOptions().Check(&error)) << error;
}

TEST(SegmentationOptions, CheckNamesTheFieldAndConstraint) {
  std::string error;
  SegmentationOptions o;
  o.grid_window = 4;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("SegmentationOptions::grid_window = 4, must be odd"));
  o = SegmentationOptions();
  o.max_median_distance_mm = 2.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("max_median_distance_mm = 2"));
  o = SegmentationOptions();
  o.local_fit.inlier_sigmas = 0.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("local_fit: LocalFitOptions::inlier_sigmas"));
  o = SegmentationOptions();
  o.max_neighbours = 10;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("max_neighbours = 10, must be >= neighbours"));
  o = SegmentationOptions();
  o.distance_only_sigmas = -1.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("distance_only_sigmas = -1, must be >= 0"));
}

TEST(LabelReason, NamesRoundTrip) {
  for (LabelReason r : {LabelReason::kLabelled, LabelReason::kOutlier, LabelReason::kAmbiguous,
                        LabelReason::kDisagrees}) {
    LabelReason back;
    ASSERT_TRUE(FromString(ToString(r), &back));
    EXPECT_EQ(back, r);
  }
  EXPECT_STREQ(ToString(LabelReason::kLabelled), "LABELLED");
  LabelReason unused;
  EXPECT_FALSE(FromString("labelled", &unused));
  using T = SegmentationSummary::Termination;
  for (T t : {T::kNotRun, T::kSuccess, T::kInvalidOptions, T::kPoseMismatch, T::kCancelled}) {
    T back;
    ASSERT_TRUE(FromString(ToString(t), &back));
    EXPECT_EQ(back, t);
  }
}

TEST(RunSegmentation, BoxWithOutliersMeetsTheIssueAccuracy) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  // Faces +x, +y, +z: what one view from above and aside sees.
  const testing::SampledCloud cloud = Cloud(box, *projector, {1, 3, 5}, 0.3);
  Labelling labelling;
  const SegmentationOptions options;
  const SegmentationSummary summary = RunSegmentation(options, *projector, cloud.points, &labelling);
  ASSERT_TRUE(summary.ok()) << summary.message;
  ASSERT_EQ(labelling.labels.size(), cloud.points.size());
  const Accuracy a = Measure(*projector, cloud, labelling, options);
  ExpectIssueAccuracy(a);
  // The 6-sigma shell (2 x 0.15 mm over the 5200 mm^2 of the box) is 3.6 % of the 46 x 36 x
  // 26 mm outlier volume: that many outliers are not counted either way.
  EXPECT_LT(a.indistinguishable, 0.045 * (a.outliers + a.indistinguishable));

  // Summary figures agree with the labels.
  int sum = 0;
  for (const FaceSegmentationStats& f : summary.faces) sum += f.points;
  EXPECT_EQ(sum, summary.labelled);
  EXPECT_EQ(summary.labelled + summary.outliers + summary.ambiguous + summary.disagrees, summary.points);
  // Sampled faces are covered (2 mm cells at 0.3 mm spacing: all but a few boundary cells).
  // Unseen faces only by the rare outlier that passes every test (< 1 % of the outliers, each
  // covering a disc of 12.6 mm^2 of 600 - 1200 mm^2).
  for (int id : {1, 3, 5}) EXPECT_GT(summary.faces[id - 1].coverage, 0.97) << "face " << id;
  for (int id : {2, 4, 6}) EXPECT_LT(summary.faces[id - 1].coverage, 0.05) << "face " << id;
  EXPECT_NEAR(summary.faces[4].area_mm2, 1200.0, 1e-6);
  EXPECT_LT(summary.median_distance_mm, 2.0 * kSigma);
  EXPECT_THAT(summary.FullReport(), ::testing::HasSubstr("coverage"));
}

TEST(RunSegmentation, LabelledPointsCarryTheLocalGeometryRecord) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  const testing::SampledCloud cloud = Cloud(box, *projector, {5}, 0.0);
  Labelling labelling;
  SegmentationOptions options;
  // The slope-noise bound below is that of a 30-point quadric (the default is 20, whose
  // normals are noisier: see SegmentationOptions::neighbours).
  options.neighbours = 30;
  ASSERT_TRUE(RunSegmentation(options, *projector, cloud.points, &labelling).ok());
  int checked = 0, labelled = 0, tilted = 0;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const PointLabel& l = labelling.labels[i];
    if (l.reason != LabelReason::kLabelled) continue;
    ++labelled;
    // At the face's rim the neighbourhood is one-sided and the fit's slope at p extrapolated:
    // the normal is checked on interior points.
    if (cloud.boundary_distance[i] <= 3.0 * NeighbourhoodRadius(options.neighbours)) continue;
    ++checked;
    EXPECT_EQ(l.face_id, 5);
    EXPECT_EQ(l.nearest_face_id, 5);
    // The top face is z = 10 with outward +z: foot and signed distance are exact.
    EXPECT_NEAR(l.foot.z(), 10.0, 1e-9);
    EXPECT_NEAR(l.signed_distance_mm, cloud.points[i].z() - 10.0, 1e-9);
    EXPECT_NEAR(l.surface_normal.z(), 1.0, 1e-12);
    EXPECT_EQ(l.surface_mean_curvature, 0.0);
    EXPECT_EQ(l.surface_gaussian_curvature, 0.0);
    EXPECT_GT(l.point_normal.z(), 0.0);  // oriented outward
    EXPECT_LE(l.angle_deg, options.max_angle_deg);
    tilted += l.angle_deg > 5.0;
    EXPECT_TRUE(std::isfinite(l.point_mean_curvature));
    EXPECT_TRUE(l.fit_reliable());
    EXPECT_GE(l.neighbours_used, SegmentationOptions().local_fit.min_neighbours);
  }
  EXPECT_GT(labelled, static_cast<int>(0.97 * cloud.points.size()));
  EXPECT_GT(checked, static_cast<int>(0.5 * cloud.points.size()));
  // Slope noise of a 30-point quadric over r = 0.9 mm at sigma 0.025 mm is ~1 deg: 5 deg is
  // ~5 standard deviations, reached by < 0.1 % (irregular random neighbourhoods).
  EXPECT_LT(tilted, 0.001 * checked);
}

TEST(RunSegmentation, CurvedFacesAndATangentCapMeetTheIssueAccuracy) {
  const CadModel shaft = testing::MakeCappedShaft();
  const auto projector = Projector(shaft);
  const testing::SampledCloud cloud = Cloud(shaft, *projector, {1, 2}, 0.3);
  Labelling labelling;
  const SegmentationOptions options;
  const SegmentationSummary summary = RunSegmentation(options, *projector, cloud.points, &labelling);
  ASSERT_TRUE(summary.ok()) << summary.message;
  ExpectIssueAccuracy(Measure(*projector, cloud, labelling, options));
  // Surface curvature recorded w.r.t. the outward normal: H = -1/(2R) on the shaft,
  // -1/R on the cap (convex), K = 0 and 1/R^2.
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const PointLabel& l = labelling.labels[i];
    if (l.face_id == 1) {
      EXPECT_NEAR(l.surface_mean_curvature, -1.0 / 16.0, 1e-9);
      EXPECT_NEAR(l.surface_gaussian_curvature, 0.0, 1e-9);
    } else if (l.face_id == 2 && std::isfinite(l.surface_mean_curvature)) {
      EXPECT_NEAR(l.surface_mean_curvature, -1.0 / 8.0, 1e-9);
      EXPECT_NEAR(l.surface_gaussian_curvature, 1.0 / 64.0, 1e-9);
    }
  }
}

TEST(RunSegmentation, ConcaveTroughAndItsLandsMeetTheIssueAccuracy) {
  const CadModel trough = testing::MakeTrough();
  const auto projector = Projector(trough);
  const testing::SampledCloud cloud = Cloud(trough, *projector, {1, 2, 3}, 0.3);
  Labelling labelling;
  const SegmentationOptions options;
  const SegmentationSummary summary = RunSegmentation(options, *projector, cloud.points, &labelling);
  ASSERT_TRUE(summary.ok()) << summary.message;
  ExpectIssueAccuracy(Measure(*projector, cloud, labelling, options));
  // Concave: H = +1/(2R) w.r.t. the outward normal (towards the axis), and the estimate
  // agrees in sign.
  double mean_h = 0.0, mean_h2 = 0.0;
  int n = 0;
  const double interior_mm = 3.0 * NeighbourhoodRadius(options.neighbours);
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const PointLabel& l = labelling.labels[i];
    if (l.face_id != 1) continue;
    EXPECT_NEAR(l.surface_mean_curvature, 0.05, 1e-9);
    if (cloud.boundary_distance[i] <= interior_mm) continue;
    mean_h += l.point_mean_curvature;
    mean_h2 += l.point_mean_curvature * l.point_mean_curvature;
    ++n;
  }
  ASSERT_GT(n, 1000);
  mean_h /= n;
  const double standard_error = std::sqrt((mean_h2 / n - mean_h * mean_h) / n);
  // The mean of n > 1000 estimates is within 4 standard errors of 0.05, plus the quadric's
  // (r / R)^2 ~ 1 % bias.
  EXPECT_NEAR(mean_h, 0.05, 4.0 * standard_error + 0.0005);
}

// The raised-cosine profile of acquisition/defect_spec.h.
testing::Displacement RaisedCosine(int face, const Eigen::Vector3d& centre, double height_mm,
                                   double radius_mm) {
  return [=](int id, const Eigen::Vector3d& p) {
    const double r = (p - centre).norm();
    if (id != face || r >= radius_mm) return 0.0;
    return height_mm * 0.5 * (1.0 + std::cos(kPi * r / radius_mm));
  };
}

TEST(RunSegmentation, ABumpOrADentOfPointThreeMillimetresKeepsItsLabel) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  const Eigen::Vector3d centre(5.0, -3.0, 10.0);
  // R = 5 mm (H = 0.059/mm at the top) and R = 3.5 mm (H = 0.12/mm): both within the
  // default H_tol of 0.15/mm, as labelling.h promises for R >= 3.2 mm.
  for (double radius : {5.0, 3.5}) {
    for (double height : {0.3, -0.3}) {
      const testing::SampledCloud cloud =
          Cloud(box, *projector, {5}, 0.0, RaisedCosine(5, centre, height, radius));
      Labelling labelling;
      const SegmentationSummary summary =
          RunSegmentation(SegmentationOptions(), *projector, cloud.points, &labelling);
      ASSERT_TRUE(summary.ok()) << summary.message;
      int on_bump = 0, kept = 0;
      double peak = 0.0;
      for (size_t i = 0; i < cloud.points.size(); ++i) {
        const Eigen::Vector3d d = cloud.points[i] - centre;
        if (std::hypot(d.x(), d.y()) >= radius) continue;
        ++on_bump;
        kept += labelling.labels[i].face_id == 5;
        if (labelling.labels[i].face_id == 5 &&
            std::abs(labelling.labels[i].signed_distance_mm) > std::abs(peak)) {
          peak = labelling.labels[i].signed_distance_mm;
        }
      }
      ASSERT_GT(on_bump, 300);
      // The interior threshold of the issue: >= 99.5 % of these points keep the face.
      EXPECT_GE(kept, 0.995 * on_bump) << "R " << radius << " height " << height;
      // And the deviation the inspection needs is there: the peak +- 4 sigma of noise.
      EXPECT_NEAR(peak, height, 4.0 * kSigma) << "R " << radius << " height " << height;
    }
  }
}

TEST(RunSegmentation, APoseThatDoesNotFitIsRefusedPointingAtRegistration) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  testing::SampledCloud cloud = Cloud(box, *projector, {1, 3, 5}, 0.0);
  const RigidTransform wrong = RigidTransform::FromTranslationEulerDeg(
      Eigen::Vector3d(0.8, 0.8, 0.8), Eigen::Vector3d(2.0, -1.0, 3.0));
  for (Eigen::Vector3d& p : cloud.points) p = wrong * p;
  Labelling labelling;
  labelling.labels.resize(3);
  const SegmentationSummary summary =
      RunSegmentation(SegmentationOptions(), *projector, cloud.points, &labelling);
  EXPECT_EQ(summary.termination, SegmentationSummary::Termination::kPoseMismatch);
  EXPECT_THAT(summary.message, ::testing::HasSubstr("registration"));
  EXPECT_THAT(summary.message, ::testing::HasSubstr("max_median_distance_mm"));
  EXPECT_TRUE(labelling.labels.empty());
  EXPECT_GT(summary.median_distance_mm, SegmentationOptions().max_median_distance_mm);
}

TEST(RunSegmentation, DegenerateNeighbourhoodsNeverGiveNaNNormals) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  std::vector<Eigen::Vector3d> points;
  // 30 copies each of a few points on the top face, and one straight scan line.
  for (int k = 0; k < 5; ++k) {
    for (int c = 0; c < 30; ++c) points.emplace_back(3.0 * k, 1.0, 10.0);
  }
  for (int k = 0; k < 100; ++k) points.emplace_back(-15.0 + 0.1 * k, -5.0, 10.0 + 0.01 * std::sin(k));
  for (bool grow : {true, false}) {
    SegmentationOptions options;
    options.grow_degenerate_neighbourhoods = grow;
    Labelling labelling;
    const SegmentationSummary summary = RunSegmentation(options, *projector, points, &labelling);
    ASSERT_TRUE(summary.ok()) << summary.message;
    for (const PointLabel& l : labelling.labels) {
      EXPECT_TRUE(l.point_normal.allFinite());
      EXPECT_TRUE(l.foot.allFinite());
      EXPECT_TRUE(std::isfinite(l.signed_distance_mm));
      // Nothing here supports a surface estimate: never labelled on a degenerate fit.
      if (!l.fit_reliable()) EXPECT_NE(l.reason, LabelReason::kLabelled);
    }
    EXPECT_GT(summary.unreliable_fits, 0);
  }
}

TEST(RunSegmentation, OrganisedScanUsesTheGridWindow) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  Scan scan;
  scan.rows = 60;
  scan.cols = 80;
  Rng& rng = testing::TestRng();
  for (int r = 0; r < scan.rows; ++r) {
    for (int c = 0; c < scan.cols; ++c) {
      Eigen::Vector3d p(-12.0 + 0.3 * c, -9.0 + 0.3 * r, 10.0 + rng.Normal(0.0, kSigma));
      if ((r * 7 + c * 3) % 41 == 0) p = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      scan.points.push_back(p);
    }
  }
  Labelling labelling;
  const SegmentationSummary summary = RunSegmentation(SegmentationOptions(), *projector, scan, &labelling);
  ASSERT_TRUE(summary.ok()) << summary.message;
  EXPECT_TRUE(summary.organised);
  ASSERT_EQ(labelling.labels.size(), scan.points.size());
  int invalid = 0, labelled = 0;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    if (!scan.points[i].allFinite()) {
      ++invalid;
      EXPECT_EQ(labelling.labels[i].reason, LabelReason::kOutlier);
      EXPECT_EQ(labelling.labels[i].nearest_face_id, 0);
    } else {
      labelled += labelling.labels[i].face_id == 5;
    }
  }
  EXPECT_EQ(summary.invalid_points, invalid);
  // All valid cells lie inside the top face, > 3 mm from its edges: the interior figure.
  EXPECT_GE(labelled, 0.995 * (scan.points.size() - invalid));
}

TEST(RunSegmentation, SensorDirectionRejectsATableUnderTheBottomFace) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  Scan scan;
  Rng& rng = testing::TestRng();
  // The top face and the table (z = -10, the bottom face's plane) around the part, both seen
  // from a sensor 300 mm above.
  int table = 0;
  for (double x = -25.0; x <= 25.0; x += 0.3) {
    for (double y = -20.0; y <= 20.0; y += 0.3) {
      const bool under = std::abs(x) < 20.0 && std::abs(y) < 15.0;
      const Eigen::Vector3d p(x + rng.Uniform(-0.1, 0.1), y + rng.Uniform(-0.1, 0.1),
                              (under ? 10.0 : -10.0) + rng.Normal(0.0, kSigma));
      if (!under && (std::abs(p.x()) < 20.0 && std::abs(p.y()) < 15.0)) continue;  // jitter inside
      scan.points.push_back(p);
      scan.sensor_origins.emplace_back(0.0, 0.0, 300.0);
      table += !under;
    }
  }
  Labelling labelling;
  ASSERT_TRUE(RunSegmentation(SegmentationOptions(), *projector, scan, &labelling).ok());
  int table_labelled = 0, top_labelled = 0;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    if (scan.points[i].z() < 0.0) {
      table_labelled += labelling.labels[i].face_id != 0;
    } else {
      top_labelled += labelling.labels[i].face_id == 5;
    }
  }
  // The bottom face looks away from the sensor: no table point may take it (or any face).
  EXPECT_EQ(table_labelled, 0);
  EXPECT_GT(top_labelled, 0.97 * (scan.points.size() - table));
}

TEST(RunSegmentation, CancelledRunReturnsNoLabels) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  const testing::SampledCloud cloud = Cloud(box, *projector, {5}, 0.0);
  Progress progress;
  progress.Cancel();
  Labelling labelling;
  const SegmentationSummary summary =
      RunSegmentation(SegmentationOptions(), *projector, cloud.points, &labelling, &progress);
  EXPECT_EQ(summary.termination, SegmentationSummary::Termination::kCancelled);
  EXPECT_TRUE(labelling.labels.empty());
}

TEST(RunSegmentation, IsDeterministic) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  const testing::SampledCloud cloud = Cloud(box, *projector, {1, 3, 5}, 0.3);
  Labelling a, b;
  ASSERT_TRUE(RunSegmentation(SegmentationOptions(), *projector, cloud.points, &a).ok());
  ASSERT_TRUE(RunSegmentation(SegmentationOptions(), *projector, cloud.points, &b).ok());
  ASSERT_EQ(a.labels.size(), b.labels.size());
  for (size_t i = 0; i < a.labels.size(); ++i) {
    EXPECT_EQ(a.labels[i].face_id, b.labels[i].face_id);
    EXPECT_EQ(a.labels[i].reason, b.labels[i].reason);
    if (std::isfinite(a.labels[i].signed_distance_mm)) {
      EXPECT_EQ(a.labels[i].signed_distance_mm, b.labels[i].signed_distance_mm);
    }
  }
}

TEST(RunSegmentation, BadOptionsAndBadGridAreReported) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 8);
  const auto projector = Projector(box);
  SegmentationOptions options;
  options.neighbours = 2;
  Labelling labelling;
  SegmentationSummary s = RunSegmentation(options, *projector, {Eigen::Vector3d::Zero()}, &labelling);
  EXPECT_EQ(s.termination, SegmentationSummary::Termination::kInvalidOptions);
  EXPECT_THAT(s.message, ::testing::HasSubstr("neighbours"));
  Scan scan;
  scan.rows = 3;
  scan.cols = 3;
  scan.points.resize(4, Eigen::Vector3d::Zero());
  s = RunSegmentation(SegmentationOptions(), *projector, scan, &labelling);
  EXPECT_EQ(s.termination, SegmentationSummary::Termination::kInvalidOptions);
  EXPECT_THAT(s.message, ::testing::HasSubstr("rows * cols"));
}

}  // namespace
}  // namespace cadinspect
