#include "acquisition/simulator.h"

#include <tbb/global_control.h>

#include <cmath>
#include <numbers>

#include "cad/analytic_faces.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

// A narrow fan over a flat or gently curved part: ranges stay near the stand-off.
SimulationOptions TestOptions() {
  SimulationOptions o;
  o.sensor.table = false;
  o.sensor.field_of_view_deg = 10.0;
  o.sensor.points_per_profile = 300;
  o.sensor.profile_step_mm = 0.3;
  o.keep_sensor_origins = true;
  return o;
}

CadModel PlaneModel(double half_size_mm, int cells) {
  CadModel m;
  AddFace(&m, MakePlaneFace(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                            {-half_size_mm, half_size_mm}, {-half_size_mm, half_size_mm}));
  TessellateUntrimmedFaces(&m, cells);
  return m;
}

// Signed distance of p from a plane face (primitive: point and outward normal).
double PlaneDistance(const Face& face, const Eigen::Vector3d& p) {
  return (p - face.primitive->origin).dot(face.primitive->axis);
}

// Sample standard deviation.
double StdDev(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

struct Result {
  SimulationSummary summary;
  Scan scan;
  ScanTruth truth;
};
Result Simulate(const SimulationOptions& o, const CadModel& m) {
  Result r;
  r.summary = RunSimulation(o, m, &r.scan, &r.truth);
  return r;
}

// Noise sigma along the outward normal n predicted for a point p measured from laser origin o.
double NormalSigma(const SensorOptions& s, const Eigen::Vector3d& o, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  const double range = (p - o).norm();
  const double cos_incidence = -(p - o).normalized().dot(n);
  return RangeSigmaMm(s, range, cos_incidence) * cos_incidence;
}

TEST(SimulationOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(SimulationOptions().Check(&error)) << error;
}

TEST(Simulator, TerminationNamesRoundTrip) {
  using T = SimulationSummary::Termination;
  for (T t : {T::kNotRun, T::kSuccess, T::kNoPoints, T::kInvalidInput, T::kCancelled, T::kOverLimit}) {
    T back;
    ASSERT_TRUE(FromString(ToString(t), &back));
    EXPECT_EQ(back, t);
  }
  PoseMode mode;
  ASSERT_TRUE(FromString("random", &mode));
  EXPECT_EQ(mode, PoseMode::kRandom);
}

TEST(Simulator, NoiseOnPlaneMatchesConfiguredSigma) {
  const CadModel plane = PlaneModel(50.0, 4);
  SimulationOptions o = TestOptions();
  o.sensor.range_sigma_mm = 0.025;
  const Result r = Simulate(o, plane);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  ASSERT_GE(r.summary.surface_points, 100000);
  EXPECT_EQ(r.summary.outlier_fraction, 0.0);
  std::vector<double> residual, normalised;
  const Face& face = plane.face(1);
  for (size_t i = 0; i < r.scan.size(); ++i) {
    const Eigen::Vector3d p = r.truth.cad_from_scan * r.scan.points[i];
    const Eigen::Vector3d origin = r.truth.cad_from_scan * r.scan.sensor_origins[i];
    const double d = PlaneDistance(face, p) - r.truth.points[i].true_deviation_mm;
    residual.push_back(d);
    normalised.push_back(d / NormalSigma(o.sensor, origin, p, face.primitive->axis));
    // The truth's noisy deviation is the same distance (tangent plane of a plane: exact).
    ASSERT_NEAR(r.truth.points[i].measured_deviation_mm, PlaneDistance(face, p), 1e-9);
  }
  // The simulator's contract: sigma of (distance - true deviation) within 10 % of the configured
  // sigma. With a 10 deg fan over a flat part ranges differ from the stand-off by < 1 %, so the raw
  // sigma is the configured one up to 2 % and the sampling error (1 / sqrt(2 N) < 0.3 %).
  EXPECT_NEAR(StdDev(residual), 0.025, 0.1 * 0.025);
  // Normalised by the per-point model sigma: 1 up to the sampling error (3 % is > 10 sigma).
  EXPECT_NEAR(StdDev(normalised), 1.0, 0.03);
}

TEST(Simulator, PointsLieOnBumpedCylinderWithinNoise) {
  // A horizontal shaft (axis y, radius 20) with a 0.3 mm bump on its top.
  CadModel shaft;
  AnalyticFrame frame;
  frame.axis = Eigen::Vector3d::UnitY();
  frame.x_dir = Eigen::Vector3d::UnitZ();
  AddFace(&shaft, MakeCylinderFace(frame, 20.0, {-kPi, kPi}, {-30, 30}, true));
  TessellateUntrimmedFaces(&shaft, 96);
  SimulationOptions o = TestOptions();
  o.sensor.field_of_view_deg = 30.0;
  o.sensor.points_per_profile = 600;
  o.sensor.profile_step_mm = 0.1;
  o.sensor.max_incidence_deg = 70.0;
  Defect bump;
  bump.face_id = 1;
  bump.type = DefectType::kBump;
  bump.amount_mm = 0.3;
  bump.radius_mm = 8.0;
  bump.center_mm = Eigen::Vector3d(0, 0, 20);
  o.defects.defects = {bump};
  const Result r = Simulate(o, shaft);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  ASSERT_GE(r.summary.surface_points, 100000);
  DefectField field;
  ASSERT_TRUE(DefectField::Build(o.defects, shaft, &field).ok());
  std::vector<double> normalised;
  int on_bump = 0;
  for (size_t i = 0; i < r.scan.size(); ++i) {
    const Eigen::Vector3d p = r.truth.cad_from_scan * r.scan.points[i];
    const Eigen::Vector3d origin = r.truth.cad_from_scan * r.scan.sensor_origins[i];
    const Eigen::Vector2d radial(p.z(), p.x());
    const Eigen::Vector3d n = Eigen::Vector3d(radial.y(), 0, radial.x()) / radial.norm();
    const Eigen::Vector3d foot = 20.0 * n + Eigen::Vector3d(0, p.y(), 0);
    const double d = field.Displacement(1, foot);
    // The truth's foot point lies on the nominal cylinder and carries the defect there (it is
    // the foot of the noise-free point, so it differs from `foot` by the tangential noise).
    const Eigen::Vector3d& truth_foot = r.truth.points[i].foot_in_cad;
    ASSERT_NEAR(std::hypot(truth_foot.x(), truth_foot.z()), 20.0, 1e-6);
    ASSERT_NEAR(r.truth.points[i].true_deviation_mm, field.Displacement(1, truth_foot), 1e-12);
    // The noisy deviation is the exact distance of the written point from the cylinder
    // (Newton projection, converged far below 1e-9 mm).
    ASSERT_NEAR(r.truth.points[i].measured_deviation_mm, radial.norm() - 20.0, 1e-9);
    normalised.push_back((radial.norm() - 20.0 - d) / NormalSigma(o.sensor, origin, p, n));
    on_bump += d > 0.15 ? 1 : 0;
  }
  EXPECT_GT(on_bump, 1000);
  // The noise is along the ray; seen along the normal it is sigma_ray * cos(incidence). Sampling
  // error of the sigma estimate < 0.3 %; 3 % leaves room for the bump's slope (< 3.4 deg).
  EXPECT_NEAR(StdDev(normalised), 1.0, 0.03);
}

TEST(Simulator, DentOnPlaneIsMeasured) {
  const CadModel plane = PlaneModel(30.0, 4);
  SimulationOptions o = TestOptions();
  o.sensor.range_sigma_mm = 0.0;  // noise-free: the points are the dented surface itself
  Defect dent;
  dent.face_id = 1;
  dent.type = DefectType::kDent;
  dent.amount_mm = -0.3;
  dent.radius_mm = 10.0;
  dent.center_mm = Eigen::Vector3d::Zero();
  o.defects.defects = {dent};
  const Result r = Simulate(o, plane);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  double deepest = 0.0;
  for (size_t i = 0; i < r.scan.size(); ++i) {
    const Eigen::Vector3d p = r.truth.cad_from_scan * r.scan.points[i];
    const double rho = std::hypot(p.x(), p.y());
    const double expected = rho < 10.0 ? -0.3 * 0.5 * (1.0 + std::cos(kPi * rho / 10.0)) : 0.0;
    // Newton on the defective surface stops at a residual of 1e-7 mm.
    ASSERT_NEAR(p.z(), expected, 1e-6) << "at " << p.transpose();
    ASSERT_NEAR(r.truth.points[i].true_deviation_mm, expected, 1e-6);
    deepest = std::min(deepest, p.z());
  }
  // Profiles every 0.3 mm: some point lies within 0.3 mm of the centre, 0.3 mm deep to 0.3 %.
  EXPECT_NEAR(deepest, -0.3, 0.001);
}

TEST(Simulator, OutlierFractionIsMet) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(60, 60, 20), 4);
  SimulationOptions o = TestOptions();
  o.sensor.table = true;
  // One 80 mm wide pass over the 60 mm part without margin and a clamp against its +x side:
  // the fixture gives ~27 % of the returns, thinned to clutter_share (0.5) of the outliers.
  o.sensor.field_of_view_deg = 30.0;
  o.sensor.scan_margin_mm = 0.0;
  o.sensor.clamps = {ClampBox{Eigen::Vector2d(33, 0), Eigen::Vector3d(6, 20, 15)}};
  for (double f : {0.0, 0.3, 0.8}) {
    o.sensor.outlier_fraction = f;
    const Result r = Simulate(o, box);
    ASSERT_TRUE(r.summary.ok()) << r.summary.message;
    // Binomial sampling over > 1e5 points: standard error < 0.0015; 0.01 is > 6 of them.
    EXPECT_NEAR(r.truth.OutlierFraction(), f, 0.01) << "target " << f;
    EXPECT_EQ(r.summary.outlier_fraction, r.truth.OutlierFraction());
    int spikes = 0, spikes_off_surface = 0;
    for (size_t i = 0; i < r.truth.points.size(); ++i) {
      const PointTruth& t = r.truth.points[i];
      ASSERT_EQ(t.face_id == 0, t.kind != PointKind::kSurface);
      if (t.kind != PointKind::kSpeckle) continue;
      // Distance of the spike from the box surface (box signed distance function).
      const Eigen::Vector3d q = (r.truth.cad_from_scan * r.scan.points[i]).cwiseAbs() - Eigen::Vector3d(30, 30, 10);
      const double sdf = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
      ++spikes;
      spikes_off_surface += std::abs(sdf) > 0.1 ? 1 : 0;
    }
    // A spike moves the point 0.5 .. 5 mm along a near-vertical ray: off the surface by far
    // more than the noise (4 sigma = 0.1 mm) except where it crosses an edge of the box.
    if (f > 0.0) {
      EXPECT_GT(spikes, 1000) << r.summary.FullReport();
      EXPECT_GT(spikes_off_surface, 0.98 * spikes);
    }
    // Fixture returns are at most half the outliers (same binomial slack).
    EXPECT_LE(static_cast<double>(r.summary.clutter_points) / r.summary.points, 0.5 * f + 0.01);
    if (f == 0.0) {
      EXPECT_GT(r.summary.clutter_thinned, 0);  // the table and clamp were there
      EXPECT_EQ(r.summary.clutter_points, 0);
    } else {
      EXPECT_GT(r.summary.clutter_points, 0);
    }
  }
}

// Horizontal plane A (x < 0) and plane B (x > 0) tilted so a vertical ray meets it at 70 deg.
CadModel TwoPlanes() {
  CadModel m;
  AddFace(&m, MakePlaneFace({-35, 0, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {-25, 25}, {-20, 20}));
  const double a = 70.0 * kPi / 180.0;
  AddFace(&m, MakePlaneFace({35, 0, 0}, Eigen::Vector3d(std::cos(a), 0, std::sin(a)), Eigen::Vector3d::UnitY(),
                            {-10, 10}, {-20, 20}));
  TessellateUntrimmedFaces(&m, 4);
  return m;
}

TEST(Simulator, GrazingFacesDropOut) {
  const CadModel m = TwoPlanes();
  SimulationOptions o = TestOptions();
  o.sensor.max_incidence_deg = 60.0;  // B is seen at 70 +- 5 deg (fan half-angle)
  Result r = Simulate(o, m);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  EXPECT_GT(r.summary.points_per_face[0], 10000);
  EXPECT_EQ(r.summary.points_per_face[1], 0);
  EXPECT_GT(r.summary.grazing, 1000);
  o.sensor.max_incidence_deg = 80.0;
  r = Simulate(o, m);
  EXPECT_GT(r.summary.points_per_face[1], 1000);
}

TEST(Simulator, HiddenFaceGetsNoPoints) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 40, 20), 4);
  SimulationOptions o = TestOptions();
  o.sensor.field_of_view_deg = 30.0;
  o.sensor.views = {RotaryView{0, 0}, RotaryView{90, 20}, RotaryView{180, -20}};
  const Result r = Simulate(o, box);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  // Face 6 (-z) faces away from every view; the top and the tilted-towards sides are seen.
  EXPECT_EQ(r.summary.points_per_face[5], 0);
  EXPECT_GT(r.summary.points_per_face[4], 10000);
  int sides = 0;
  for (int f = 0; f < 4; ++f) sides += r.summary.points_per_face[static_cast<size_t>(f)] > 0 ? 1 : 0;
  EXPECT_GE(sides, 2);
  // Every view's points land on their faces through the one cad_from_scan.
  for (size_t i = 0; i < r.scan.size(); ++i) {
    const PointTruth& t = r.truth.points[i];
    ASSERT_NE(t.face_id, 6);
    const double d = PlaneDistance(box.face(t.face_id), r.truth.cad_from_scan * r.scan.points[i]);
    // 8 sigma of the largest noise the sensor can produce here (far end, steep incidence).
    ASSERT_LT(std::abs(d), 8.0 * r.summary.max_sigma_mm) << "view " << t.view;
  }
}

// True when the segment a-b passes through the box (slab test).
bool SegmentHitsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::AlignedBox3d& box) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < box.min()[k] || a[k] > box.max()[k]) return false;
      continue;
    }
    double lo = (box.min()[k] - a[k]) / d[k], hi = (box.max()[k] - a[k]) / d[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  return t0 < t1;
}

TEST(Simulator, DetectorOcclusionShadowsPoints) {
  // A 20 mm cube standing on a floor (face 7, z = -10).
  CadModel m = MakeBoxModel(Eigen::Vector3d(20, 20, 20), 4);
  AddFace(&m, MakePlaneFace({0, 0, -10}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {-40, 40}, {-30, 30}));
  TessellateUntrimmedFaces(&m, 4);
  SimulationOptions o = TestOptions();
  o.sensor.baseline_mm = 0.0;
  const Result without = Simulate(o, m);
  ASSERT_TRUE(without.summary.ok()) << without.summary.message;
  EXPECT_EQ(without.summary.occluded, 0);
  o.sensor.baseline_mm = 40.0;
  const Result with = Simulate(o, m);
  ASSERT_TRUE(with.summary.ok()) << with.summary.message;
  EXPECT_GT(with.summary.occluded, 1000);
  EXPECT_LT(with.summary.points_per_face[6], without.summary.points_per_face[6]);
  // Every floor point that was written is seen by the detector (laser origin + 40 mm along
  // the profile direction +x) past the cube, shrunk by 1 um: lines touching its faces or the
  // floor contact are ties between the ray index and this closed form.
  const Eigen::AlignedBox3d cube(Eigen::Vector3d(-10, -10, -10).array() + 1e-3, Eigen::Vector3d(10, 10, 10).array() - 1e-3);
  for (size_t i = 0; i < with.scan.size(); ++i) {
    if (with.truth.points[i].face_id != 7) continue;
    const Eigen::Vector3d detector = with.scan.sensor_origins[i] + Eigen::Vector3d(40, 0, 0);
    ASSERT_FALSE(SegmentHitsBox(with.truth.points[i].foot_in_cad, detector, cube)) << with.scan.points[i].transpose();
  }
}

TEST(Simulator, MultipathOnlyNearConcaveEdges) {
  // A floor (z = 0, x in [0, 40]) meeting a wall (x = 0, normal +x): a concave edge.
  CadModel corner;
  AddFace(&corner, MakePlaneFace({20, 0, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {-20, 20}, {-20, 20}));
  AddFace(&corner, MakePlaneFace({0, 0, 20}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), {-20, 20}, {-20, 20}));
  TessellateUntrimmedFaces(&corner, 4);
  SimulationOptions o = TestOptions();
  o.sensor.field_of_view_deg = 30.0;
  o.sensor.outlier_fraction = 0.3;
  o.sensor.multipath_share = 1.0;
  const Result r = Simulate(o, corner);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  EXPECT_GT(r.summary.multipath_points, 50);
  EXPECT_GT(r.summary.speckle_points, r.summary.multipath_points);  // most spots have no lit neighbour
  // A single plane has no concave neighbour: every spurious point is a speckle spike.
  const Result flat = Simulate(o, PlaneModel(20.0, 4));
  ASSERT_TRUE(flat.summary.ok());
  EXPECT_EQ(flat.summary.multipath_points, 0);
  EXPECT_GT(flat.summary.speckle_points, 1000);
}

TEST(Simulator, SameSeedSameOutputAnyThreadCount) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(30, 30, 10), 4);
  SimulationOptions o = TestOptions();
  o.sensor.table = true;
  o.sensor.outlier_fraction = 0.3;
  o.sensor.dropout_probability = 0.05;
  o.pose_mode = PoseMode::kRandom;
  o.seed = 99;
  const Result a = Simulate(o, box);
  Result b;
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    b = Simulate(o, box);
  }
  ASSERT_TRUE(a.summary.ok());
  ASSERT_EQ(a.scan.size(), b.scan.size());
  for (size_t i = 0; i < a.scan.size(); ++i) {
    ASSERT_EQ(a.scan.points[i], b.scan.points[i]) << i;  // bitwise
    ASSERT_EQ(a.truth.points[i].kind, b.truth.points[i].kind);
    ASSERT_EQ(a.truth.points[i].face_id, b.truth.points[i].face_id);
  }
  o.seed = 100;
  const Result c = Simulate(o, box);
  EXPECT_NE(c.truth.cad_from_scan.Matrix(), a.truth.cad_from_scan.Matrix());
}

TEST(Simulator, RandomPoseIsRecoveredByTruth) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 4);
  SimulationOptions o = TestOptions();
  o.sensor.field_of_view_deg = 30.0;
  o.pose_mode = PoseMode::kRandom;
  o.seed = 7;
  const Result r = Simulate(o, box);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  const RigidTransform scan_from_cad = SimulationPose(o, box);
  EXPECT_THAT(r.truth.cad_from_scan.Matrix(), EigenNear(scan_from_cad.Inverse().Matrix(), 1e-12));
  EXPECT_GT(scan_from_cad.RotationAngleDeg(), 1.0);  // registration has real work to do
  for (size_t i = 0; i < r.scan.size(); ++i) {
    const PointTruth& t = r.truth.points[i];
    const double d = PlaneDistance(box.face(t.face_id), r.truth.cad_from_scan * r.scan.points[i]);
    ASSERT_LT(std::abs(d), 8.0 * r.summary.max_sigma_mm);
  }
}

TEST(Simulator, BadInputIsInvalidAndLeavesNothing) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(20, 20, 20), 2);
  SimulationOptions o = TestOptions();
  Defect d;
  d.face_id = 99;
  d.type = DefectType::kOffset;
  d.amount_mm = 0.1;
  o.defects.defects = {d};
  Result r = Simulate(o, box);
  EXPECT_EQ(r.summary.termination, SimulationSummary::Termination::kInvalidInput);
  EXPECT_THAT(r.summary.message, HasSubstr("face 99: no such face, the model has faces 1..6"));
  EXPECT_TRUE(r.scan.points.empty());
  EXPECT_TRUE(r.truth.points.empty());
  o = TestOptions();
  o.sensor.standoff_mm = -1.0;
  r = Simulate(o, box);
  EXPECT_EQ(r.summary.termination, SimulationSummary::Termination::kInvalidInput);
  EXPECT_THAT(r.summary.message, HasSubstr("SensorOptions::standoff_mm = -1, must be > 0"));
  r = Simulate(TestOptions(), CadModel());
  EXPECT_EQ(r.summary.termination, SimulationSummary::Termination::kInvalidInput);
}

TEST(Simulator, FaceTurnedAwayGivesNoPoints) {
  CadModel m;
  AddFace(&m, MakePlaneFace(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), {-10, 10}, {-10, 10}));
  TessellateUntrimmedFaces(&m, 2);  // outward normal -z: the sensor sees its back
  const Result r = Simulate(TestOptions(), m);
  EXPECT_EQ(r.summary.termination, SimulationSummary::Termination::kNoPoints);
  EXPECT_TRUE(r.scan.points.empty());
}

TEST(Simulator, CancelStops) {
  Progress progress;
  progress.Cancel();
  Scan scan;
  ScanTruth truth;
  const SimulationSummary s = RunSimulation(TestOptions(), PlaneModel(10.0, 2), &scan, &truth, &progress);
  EXPECT_EQ(s.termination, SimulationSummary::Termination::kCancelled);
  EXPECT_TRUE(scan.points.empty());
  EXPECT_FALSE(s.FullReport().empty());
}

TEST(ScanPlanLimits, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ScanPlanLimits().Check(&error)) << error;
  ScanPlanLimits bad;
  bad.max_profiles = int64_t{1} << 40;  // beyond the int profile index of a ProfileJob
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_THAT(error, HasSubstr("ScanPlanLimits::max_profiles = 1099511627776, must be in [1, 2^31 - 1]"));
}

// A sensor plan beyond the work limits is refused before a profile is laid out, naming the
// sensor keys: profile_step_mm 1e-5 planned tens of millions of profiles (8 GB and growing),
// 1e-9 overflowed the count to "0 profiles", scan_margin_mm 1e6 and points_per_profile 50000
// ran for hours.
TEST(Simulator, PlansBeyondTheLimitsAreRefusedNamingTheKeys) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(20, 20, 20), 2);
  struct Case {
    double step_mm, margin_mm;
    int points;
    const char* expected;
  };
  const Case cases[] = {
      {1e-5, 5, 300, "6e+06 profiles (view 1 of 1: 2 pass(es) x 3e+06 profiles, profile_step_mm = 1e-05 over 30 mm"},
      {1e-9, 5, 300, "raise profile_step_mm or lower scan_margin_mm"},
      {0.5, 1e6, 300, "scan_margin_mm = 1e+06"},
      {0.01, 5, 100000, "rays (view 1 of 1"},
  };
  for (const Case& c : cases) {
    SimulationOptions o = TestOptions();
    o.sensor.profile_step_mm = c.step_mm;
    o.sensor.scan_margin_mm = c.margin_mm;
    o.sensor.points_per_profile = c.points;
    const Result r = Simulate(o, box);
    EXPECT_EQ(r.summary.termination, SimulationSummary::Termination::kOverLimit) << c.expected;
    EXPECT_THAT(r.summary.message, HasSubstr(c.expected));
    EXPECT_THAT(r.summary.message, HasSubstr("more than ScanPlanLimits::max_"));
    EXPECT_TRUE(r.scan.points.empty());
  }
  SimulationOptions o = TestOptions();  // the limits are options: a small one refuses the test scan
  o.plan_limits.max_rays = 1000;
  EXPECT_EQ(Simulate(o, box).summary.termination, SimulationSummary::Termination::kOverLimit);
}

// A camera casts one ray per pixel: 100 000 x 100 000 pixels (each count within its own range)
// are 1e10 rays, refused naming both keys; a VGA camera is within the limits.
TEST(ScanPlanLimits, CameraPixelsCountAsRays) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(20, 20, 20), 2);
  SensorOptions camera;
  camera.kind = SensorKind::kCamera;
  camera.camera_columns = 100000;
  camera.camera_rows = 100000;
  const Status refused = CheckScanPlanSize(camera, box.mesh, RigidTransform::Identity(), ScanPlanLimits());
  EXPECT_EQ(refused.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(refused.message(), HasSubstr("1e+10 rays (camera_columns = 100000 x camera_rows = 100000), more than "
                                           "ScanPlanLimits::max_rays = 200000000; lower camera_columns or camera_rows"));
  camera.camera_columns = 640;
  camera.camera_rows = 480;
  EXPECT_TRUE(CheckScanPlanSize(camera, box.mesh, RigidTransform::Identity(), ScanPlanLimits()).ok());
}

TEST(Simulator, NoPointsSaysWhereTheRaysWent) {
  const CadModel box = MakeBoxModel(Eigen::Vector3d(20, 20, 20), 2);
  SimulationOptions o = TestOptions();
  o.sensor.max_incidence_deg = 1e-3;  // nothing is met that square on
  o.sensor.dropout_probability = 0.999999;
  const Result r = Simulate(o, box);
  EXPECT_EQ(r.summary.termination, SimulationSummary::Termination::kNoPoints);
  EXPECT_THAT(r.summary.message, HasSubstr("(max_incidence_deg)"));
  EXPECT_THAT(r.summary.message, HasSubstr("were dropped (dropout_probability)"));
}

}  // namespace
}  // namespace cadinspect
