#include "cad/closest_point.h"

#include <cmath>

#include "cad/analytic_faces.h"
#include "common/spatial_order.h"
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

// The answer MeshIndex promises: least squared distance computed by ClosestPointOnTriangle,
// the lowest triangle index on an exact tie; within max_distance_mm.
ClosestPointHit CanonicalClosest(const Mesh& mesh, const Eigen::Vector3d& p, double max_distance_mm) {
  ClosestPointHit best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    Eigen::Vector3d bary;
    const Eigen::Vector3d q = ClosestPointOnTriangle(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                                     mesh.vertices[tri[2]], &bary);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best_d2 && std::sqrt(d2) <= max_distance_mm) {
      best_d2 = d2;
      const int face = mesh.triangle_face_id.empty() ? 0 : mesh.triangle_face_id[t];
      best = {static_cast<int>(t), face, q, bary, std::sqrt(d2)};
    }
  }
  return best;
}

// Bit-identical answers: same triangle, same point, same distance.
void ExpectSameHit(const ClosestPointHit& hit, const ClosestPointHit& truth, const std::string& where) {
  ASSERT_EQ(hit.triangle, truth.triangle) << where << ": distance " << hit.distance << " vs " << truth.distance;
  EXPECT_EQ(hit.face_id, truth.face_id) << where;
  EXPECT_EQ(hit.distance, truth.distance) << where;
  EXPECT_EQ(hit.point, truth.point) << where;
  EXPECT_EQ(hit.barycentric, truth.barycentric) << where;
}

// A closed tessellated part (box with a spherical cap and a cylinder on top) plus slivers and
// zero-area triangles, whose bounds degenerate to spheres; 1 mm-ish cells so that shared
// edges and vertices give many exact ties between triangles of different faces.
Mesh PartWithSlivers() {
  CadModel model = MakeBoxModel({40, 30, 20}, 12);
  AnalyticFrame frame;
  frame.origin = {0, 0, 10};
  AddFace(&model, MakeSphereFace(frame, 8, {0, 2 * kPi}, {0, kPi / 2}));
  frame.origin = {-12, 0, 10};
  AddFace(&model, MakeCylinderFace(frame, 3, {0, 2 * kPi}, {0, 6}));
  TessellateUntrimmedFaces(&model, 24);
  Mesh mesh = model.mesh;
  const int face = static_cast<int>(model.faces.size()) + 1;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d a = RandomPoint(-25, 25);
    const Eigen::Vector3d d = RandomPoint(-3, 3);
    const int base = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(a);
    mesh.vertices.push_back(a + d);
    // collinear, nearly collinear (1e-9 mm off the line) or a repeated vertex
    mesh.vertices.push_back(k % 3 == 0 ? a + 0.5 * d : k % 3 == 1 ? a + 2.0 * d + Eigen::Vector3d(0, 0, 1e-9) : a);
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    mesh.triangle_face_id.push_back(face);
  }
  return mesh;
}

// Batch queries, hinted and unhinted single queries all give CanonicalClosest's answer.
void ExpectCanonicalAnswers(const Mesh& mesh) {
  Status status;
  const auto index = MeshIndex::Build(mesh, &status);
  ASSERT_TRUE(index) << status.ToString();
  // Points up to 1 mm off random triangles (the batch's case: neighbours hint each other),
  // far points (beyond the first search radius) and exact copies of vertices and edge points.
  const Eigen::Vector3d centre = mesh.BoundingBox().center();
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3i& tri = mesh.triangles[TestRng().UniformIndex(mesh.num_triangles())];
    const double u = TestRng().Uniform(), v = TestRng().Uniform() * (1 - u);
    const Eigen::Vector3d on = (1 - u - v) * mesh.vertices[tri[0]] + u * mesh.vertices[tri[1]] + v * mesh.vertices[tri[2]];
    switch (k % 10) {
      case 0: points.push_back(centre + RandomPoint(-80, 80)); break;
      case 1: points.push_back(mesh.vertices[tri[k % 3]]); break;
      case 2: points.push_back(0.5 * (mesh.vertices[tri[0]] + mesh.vertices[tri[1]]) + RandomPoint(-1, 1)); break;
      default: points.push_back(on + RandomPoint(-1, 1)); break;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (const double max_distance : {inf, 0.5}) {
    std::vector<ClosestPointHit> batch;
    index->ClosestBatch(points, max_distance, &batch);
    ASSERT_EQ(batch.size(), points.size());
    for (size_t k = 0; k < points.size(); ++k) {
      const std::string where = "point " + std::to_string(k) + ", max " + std::to_string(max_distance);
      const ClosestPointHit truth = CanonicalClosest(mesh, points[k], max_distance);
      ASSERT_EQ(truth.found(), max_distance == inf || truth.distance <= max_distance);
      ExpectSameHit(batch[k], truth, where);
      ExpectSameHit(index->Closest(points[k], max_distance), truth, where + " unhinted");
      // Any hint, good (the answer, a neighbour) or bad (far away, invalid), changes nothing.
      const int far = static_cast<int>(TestRng().UniformIndex(mesh.num_triangles()));
      for (const int hint : {truth.triangle, truth.triangle + 1, far, -1, static_cast<int>(mesh.num_triangles())})
        ExpectSameHit(index->Closest(points[k], max_distance, hint), truth, where + " hint " + std::to_string(hint));
    }
  }
}

TEST(ClosestPointTest, BatchAndHintsGiveTheCanonicalAnswerOnATessellatedPart) {
  ExpectCanonicalAnswers(PartWithSlivers());
}

// The same part 400 m from the origin: coordinates carry 6e-11 mm ulps, so the distance
// bounds' rounding margins (1e-12 of the coordinates' magnitude) are what is tested.
TEST(ClosestPointTest, BatchAndHintsGiveTheCanonicalAnswerFarFromTheOrigin) {
  Mesh mesh = PartWithSlivers();
  for (Eigen::Vector3d& v : mesh.vertices) v += Eigen::Vector3d(3e5, -2e5, 1e5);
  ExpectCanonicalAnswers(mesh);
}

TEST(ClosestPointTest, SpatialOrderIsAPermutationWithNonFinitePointsLast) {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 20000; ++k) points.push_back(RandomPoint(-50, 50));
  points[17] = Eigen::Vector3d(std::nan(""), 0, 0);
  points[4000] = Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0);
  for (int k = 100; k < 110; ++k) points[k] = points[99];  // duplicates keep their index order
  const std::vector<uint32_t> order = SpatialOrder(points);
  ASSERT_EQ(order.size(), points.size());
  std::vector<bool> seen(points.size(), false);
  for (const uint32_t i : order) {
    ASSERT_LT(i, points.size());
    ASSERT_FALSE(seen[i]);
    seen[i] = true;
  }
  EXPECT_EQ(order[order.size() - 2], 17u);
  EXPECT_EQ(order[order.size() - 1], 4000u);
  const size_t first = std::find(order.begin(), order.end(), 99u) - order.begin();
  for (uint32_t k = 0; k <= 10; ++k) EXPECT_EQ(order[first + k], 99u + k);
  // Locality: a Morton step averages a few nearest-neighbour spacings (mean NN distance of
  // 20000 uniform points in a 100 mm cube: 0.554 (1e6 / 20000)^(1/3) = 2.0 mm), while random
  // order averages the mean distance of two uniform points, 0.66 x 100 = 66 mm; 10 mm
  // separates the two by far.
  double sum = 0.0;
  for (size_t k = 1; k + 2 < order.size(); ++k) sum += (points[order[k]] - points[order[k - 1]]).norm();
  EXPECT_LT(sum / static_cast<double>(order.size() - 3), 10.0);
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
