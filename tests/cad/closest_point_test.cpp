#include "cad/closest_point.h"

#include <cmath>

#include "cad/analytic_faces.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::TestRng;
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d RandomPoint(double lo, double hi) {
  return {TestRng().Uniform(lo, hi), TestRng().Uniform(lo, hi), TestRng().Uniform(lo, hi)};
}

// A soup of n random triangles (edges up to ~8 mm) in [0, 100]^3 far from the origin, so
// float storage inside Embree matters; face ids cycle 1..7.
Mesh RandomSoup(int n) {
  Mesh mesh;
  const Eigen::Vector3d offset(1000, -2000, 500);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d c = offset + RandomPoint(0, 100);
    const int base = static_cast<int>(mesh.vertices.size());
    for (int v = 0; v < 3; ++v) mesh.vertices.push_back(c + RandomPoint(-4, 4));
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    mesh.triangle_face_id.push_back(1 + k % 7);
  }
  return mesh;
}

ClosestPointHit BruteClosest(const Mesh& mesh, const Eigen::Vector3d& p) {
  ClosestPointHit best;
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    Eigen::Vector3d bary;
    const Eigen::Vector3d q = ClosestPointOnTriangle(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                                     mesh.vertices[tri[2]], &bary);
    if ((q - p).norm() < best.distance) {
      best = {static_cast<int>(t), mesh.triangle_face_id[t], q, bary, (q - p).norm()};
    }
  }
  return best;
}

TEST(ClosestPointTest, ClosestPointOnTriangleSatisfiesTheOptimalityCondition) {
  // q is the closest point of a convex set iff (p - q).(x - q) <= 0 for every x in it; by
  // linearity checking the three vertices suffices. Rounding: 1e-12 of the squared scale.
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d a = RandomPoint(-5, 5), b = RandomPoint(-5, 5), c = RandomPoint(-5, 5);
    const Eigen::Vector3d p = RandomPoint(-10, 10);
    Eigen::Vector3d bary;
    const Eigen::Vector3d q = ClosestPointOnTriangle(p, a, b, c, &bary);
    ASSERT_GE(bary.minCoeff(), 0.0);
    ASSERT_NEAR(bary.sum(), 1.0, 1e-14);
    ASSERT_THAT(q, EigenNear(Eigen::Vector3d(bary[0] * a + bary[1] * b + bary[2] * c), 1e-12));
    for (const Eigen::Vector3d* x : {&a, &b, &c}) ASSERT_LE((p - q).dot(*x - q), 1e-12 * 400);
  }
}

TEST(ClosestPointTest, ClosestAgreesWithBruteForceOnARandomSoup) {
  const Mesh mesh = RandomSoup(3000);
  Status status;
  const auto index = MeshIndex::Build(mesh, &status);
  ASSERT_TRUE(index) << status.ToString();
  const Eigen::Vector3d offset(1000, -2000, 500);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 2000; ++k) points.push_back(offset + RandomPoint(-20, 120));
  std::vector<ClosestPointHit> batch;
  index->ClosestBatch(points, std::numeric_limits<double>::infinity(), &batch);
  for (size_t k = 0; k < points.size(); ++k) {
    const ClosestPointHit truth = BruteClosest(mesh, points[k]);
    const ClosestPointHit hit = index->Closest(points[k]);
    ASSERT_TRUE(hit.found());
    // Both are computed in double by the same function: the minimum is found exactly unless
    // two triangles tie, so the distances must agree to rounding.
    ASSERT_NEAR(hit.distance, truth.distance, 1e-12 * (1.0 + truth.distance)) << "point " << k;
    EXPECT_EQ(hit.face_id, mesh.triangle_face_id[hit.triangle]);
    const Eigen::Vector3i& tri = mesh.triangles[hit.triangle];
    EXPECT_THAT(hit.point, EigenNear(Eigen::Vector3d(hit.barycentric[0] * mesh.vertices[tri[0]] +
                                                     hit.barycentric[1] * mesh.vertices[tri[1]] +
                                                     hit.barycentric[2] * mesh.vertices[tri[2]]), 1e-9));
    EXPECT_EQ(batch[k].triangle, hit.triangle);
    EXPECT_EQ(batch[k].distance, hit.distance);
  }
}

TEST(ClosestPointTest, MaxDistanceLimitsTheSearch) {
  const Mesh mesh = RandomSoup(500);
  Status status;
  const auto index = MeshIndex::Build(mesh, &status);
  ASSERT_TRUE(index);
  const Eigen::Vector3d offset(1000, -2000, 500);
  int found = 0, missed = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p = offset + RandomPoint(-20, 120);
    const ClosestPointHit truth = BruteClosest(mesh, p);
    const double limit = 3.0;
    const ClosestPointHit hit = index->Closest(p, limit);
    if (truth.distance <= limit) {
      ASSERT_TRUE(hit.found());
      ASSERT_NEAR(hit.distance, truth.distance, 1e-12 * (1.0 + truth.distance));
      ++found;
    } else {
      ASSERT_FALSE(hit.found()) << "distance " << truth.distance;
      EXPECT_EQ(hit.face_id, 0);
      ++missed;
    }
  }
  EXPECT_GT(found, 100);
  EXPECT_GT(missed, 100);
}

TEST(ClosestPointTest, ClosestPerFaceGivesEachFacesNearestTriangle) {
  const Mesh mesh = RandomSoup(1500);
  Status status;
  const auto index = MeshIndex::Build(mesh, &status);
  ASSERT_TRUE(index);
  const Eigen::Vector3d offset(1000, -2000, 500);
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d p = offset + RandomPoint(0, 100);
    const double radius = 6.0;
    std::vector<double> truth(8, std::numeric_limits<double>::infinity());
    for (size_t t = 0; t < mesh.num_triangles(); ++t) {
      Eigen::Vector3d bary;
      const Eigen::Vector3i& tri = mesh.triangles[t];
      const double d = (ClosestPointOnTriangle(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]], &bary) - p).norm();
      if (d <= radius) truth[mesh.triangle_face_id[t]] = std::min(truth[mesh.triangle_face_id[t]], d);
    }
    std::vector<ClosestPointHit> hits;
    index->ClosestPerFace(p, radius, &hits);
    const int expected = static_cast<int>(std::count_if(truth.begin(), truth.end(), [](double d) { return std::isfinite(d); }));
    ASSERT_EQ(static_cast<int>(hits.size()), expected);
    for (size_t h = 0; h < hits.size(); ++h) {
      EXPECT_NEAR(hits[h].distance, truth[hits[h].face_id], 1e-12 * (1.0 + hits[h].distance));
      if (h > 0) EXPECT_LE(hits[h - 1].distance, hits[h].distance);
    }
  }
}

TEST(ClosestPointTest, FaceIdsOnATessellatedSphere) {
  CadModel model;
  AnalyticFrame frame;
  AddFace(&model, MakeSphereFace(frame, 20, {0, kPi}, {-kPi / 2, kPi / 2}));
  AddFace(&model, MakeSphereFace(frame, 20, {kPi, 2 * kPi}, {-kPi / 2, kPi / 2}));
  TessellateUntrimmedFaces(&model, 32);
  Status status;
  const auto index = MeshIndex::Build(model.mesh, &status);
  ASSERT_TRUE(index);
  for (int k = 0; k < 1000; ++k) {
    const double lon = TestRng().Uniform(0.05, kPi - 0.05) + (k % 2 ? kPi : 0.0);
    const double lat = TestRng().Uniform(-1.3, 1.3);
    const Eigen::Vector3d dir(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
    const double r = TestRng().Uniform(19, 21);
    const ClosestPointHit hit = index->Closest(r * dir);
    ASSERT_TRUE(hit.found());
    EXPECT_EQ(hit.face_id, k % 2 ? 2 : 1);
    // Facets and sphere are within the chord deviation of each other; the centroid estimate
    // in chord_tolerance_mm may undershoot the largest deviation of a skewed cell: 1.5x.
    EXPECT_NEAR(hit.distance, std::abs(r - 20), 1.5 * model.chord_tolerance_mm + 1e-9);
  }
}

TEST(ClosestPointTest, RaysHitTheBoxWhereTheClosedFormSays) {
  const CadModel box = MakeBoxModel({10, 20, 30}, 5);
  Status status;
  const auto index = MeshIndex::Build(box.mesh, &status);
  ASSERT_TRUE(index);
  const Eigen::Vector3d half(5, 10, 15);
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d origin(TestRng().Uniform(-4, 4), TestRng().Uniform(-9, 9), TestRng().Uniform(-14, 14));
    const Eigen::Vector3d dir = RandomPoint(-1, 1).normalized();
    double t = std::numeric_limits<double>::infinity();
    int axis = 0;
    for (int a = 0; a < 3; ++a) {
      if (dir[a] == 0.0) continue;
      const double ta = ((dir[a] > 0 ? half[a] : -half[a]) - origin[a]) / dir[a];
      if (ta < t) {
        t = ta;
        axis = a;
      }
    }
    const int face_id = 2 * axis + (dir[axis] > 0 ? 1 : 2);
    const RayHit hit = index->Intersect(origin, dir);
    ASSERT_TRUE(hit.found());
    // t is recomputed in double on the hit triangle's plane; when the ray passes within float
    // rounding (~1e-6 mm here) of a box edge Embree may pick the neighbouring face.
    const Eigen::Vector3d x = origin + t * dir;
    const double edge_margin = std::min({half.x() - std::abs(x.x()) + (axis == 0 ? 1e9 : 0),
                                         half.y() - std::abs(x.y()) + (axis == 1 ? 1e9 : 0),
                                         half.z() - std::abs(x.z()) + (axis == 2 ? 1e9 : 0)});
    if (edge_margin > 1e-4) {
      EXPECT_EQ(hit.face_id, face_id);
      EXPECT_NEAR(hit.t, t, 1e-12 * 40);
    }
    EXPECT_NEAR(hit.barycentric.sum(), 1.0, 1e-12);
    EXPECT_FALSE(index->Intersect(origin, dir, 0.0, t - 1e-3).found());  // t_max before the wall
  }
  EXPECT_FALSE(index->Intersect({20, 0, 0}, {1, 0, 0}).found());  // pointing away
}

TEST(ClosestPointTest, BuildRejectsBadMeshes) {
  Status status;
  EXPECT_FALSE(MeshIndex::Build(Mesh(), &status));
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  Mesh mesh = RandomSoup(3);
  mesh.triangles[1][2] = 99;
  EXPECT_FALSE(MeshIndex::Build(mesh, &status));
  EXPECT_NE(status.message().find("triangle 1"), std::string::npos) << status.message();
  mesh = RandomSoup(3);
  mesh.vertices[4].x() = std::nan("");
  EXPECT_FALSE(MeshIndex::Build(mesh, &status));
  EXPECT_NE(status.message().find("vertex 4"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace cadinspect
