#include "registration/icp.h"

#include <cmath>

#include "tests/registration/analytic_part.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(IcpOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(IcpOptions().Check(&error)) << error;
  IcpOptions bad;
  bad.max_iterations = 0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_EQ(error, "IcpOptions::max_iterations = 0, must be >= 1");
}

TEST(Icp, MetricNamesRoundTrip) {
  IcpMetric m;
  ASSERT_TRUE(FromString(ToString(IcpMetric::kPointToPlane), &m));
  EXPECT_EQ(m, IcpMetric::kPointToPlane);
  EXPECT_FALSE(FromString("plane", &m));
}

// sigma of the stopping rule: for points uniform in a box of sides a, b, c the covariance
// trace is (a^2 + b^2 + c^2) / 12; 100 k samples estimate it to ~0.5 %.
TEST(Icp, SampleScaleIsTheRootTraceOfTheCovariance) {
  Rng& rng = testing::TestRng();
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100000; ++i) points.emplace_back(rng.Uniform(0, 120), rng.Uniform(0, 80), rng.Uniform(0, 40));
  EXPECT_NEAR(SampleScale(points), std::sqrt((120.0 * 120 + 80 * 80 + 40 * 40) / 12.0), 0.2);
}

// Noise-free points of the bracket from a 5 deg / 3 mm offset: both metrics converge; the
// point-to-plane one to round-off, point-to-point (which slides slowly along surfaces) to
// within 1e-3 mm at its iteration cap.
TEST(Icp, ConvergesOnAnExactPart) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  testing::ScanSpec spec;
  spec.surface_points = 2000;
  spec.sigma_mm = 0.0;
  Rng& rng = testing::TestRng();
  const Scan scan = MakeScan(part, spec, &rng);
  const RigidTransform start = testing::RandomPerturbation(5.0, 3.0, &rng);
  IcpOptions options;
  options.max_iterations = 200;
  options.convergence_tolerance = 0.0;  // run to the cap unless the cost stops falling
  const IcpResult plane = RunIcp(options, IcpMetric::kPointToPlane, part, scan.points, start);
  EXPECT_LT(ComparePoses(plane.cad_from_scan, RigidTransform(), Eigen::Vector3d::Zero()).translation_mm, 1e-6);
  EXPECT_LT(plane.mean_squared_distance_mm2, 1e-12);
  const IcpResult point = RunIcp(options, IcpMetric::kPointToPoint, part, scan.points, start);
  EXPECT_LT(ComparePoses(point.cad_from_scan, RigidTransform(), Eigen::Vector3d::Zero()).translation_mm, 1e-3);
  EXPECT_LE(point.mean_squared_distance_mm2, 1e-6);
}

// The paper's rule: a loose tau stops after fewer iterations than a tight one, and the best
// pose's cost never exceeds the starting cost (Besl and McKay: d_k decreases monotonically).
TEST(Icp, StoppingRuleTradesIterationsForAccuracy) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  testing::ScanSpec spec;
  spec.surface_points = 2000;
  Rng& rng = testing::TestRng();
  const Scan scan = MakeScan(part, spec, &rng);
  const RigidTransform start = testing::RandomPerturbation(5.0, 3.0, &rng);
  IcpOptions loose, tight;
  loose.convergence_tolerance = 1e-4;
  tight.convergence_tolerance = 1e-10;
  tight.max_iterations = loose.max_iterations = 300;
  const IcpResult a = RunIcp(loose, IcpMetric::kPointToPoint, part, scan.points, start);
  const IcpResult b = RunIcp(tight, IcpMetric::kPointToPoint, part, scan.points, start);
  EXPECT_TRUE(a.converged);
  EXPECT_LT(a.iterations, b.iterations);
  EXPECT_LE(b.mean_squared_distance_mm2, a.mean_squared_distance_mm2);
  IcpOptions none;
  none.max_iterations = 1;
  const IcpResult first = RunIcp(none, IcpMetric::kPointToPoint, part, scan.points, start);
  EXPECT_LE(a.mean_squared_distance_mm2, first.mean_squared_distance_mm2);
}

// Far clutter drags plain ICP; a correspondence distance leaves it out.
TEST(Icp, CorrespondenceDistanceIgnoresFarOutliers) {
  const testing::AnalyticSurface part = testing::MakeBracket();
  testing::ScanSpec spec;
  spec.surface_points = 3000;
  spec.sigma_mm = 0.0;
  Rng& rng = testing::TestRng();
  Scan scan = MakeScan(part, spec, &rng);
  for (int i = 0; i < 1000; ++i) scan.points.emplace_back(rng.Uniform(100, 150), rng.Uniform(-40, 40), rng.Uniform(-20, 20));
  const RigidTransform start = testing::RandomPerturbation(0.5, 0.3, &rng);
  IcpOptions plain, trimmed;
  trimmed.max_correspondence_distance_mm = 2.0;
  const double plain_err = ComparePoses(RunIcp(plain, IcpMetric::kPointToPlane, part, scan.points, start).cad_from_scan,
                                        RigidTransform(), Eigen::Vector3d::Zero()).translation_mm;
  const double trimmed_err = ComparePoses(RunIcp(trimmed, IcpMetric::kPointToPlane, part, scan.points, start).cad_from_scan,
                                          RigidTransform(), Eigen::Vector3d::Zero()).translation_mm;
  EXPECT_GT(plain_err, 1.0);
  EXPECT_LT(trimmed_err, 1e-6);
}

}  // namespace
}  // namespace cadinspect
