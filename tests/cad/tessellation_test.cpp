#include "cad/tessellation.h"

#include <BRep_Tool.hxx>
#include <Geom_Surface.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <cmath>
#include <numbers>

#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

TEST(TessellationOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(TessellationOptions{}.Check(&error)) << error;
}

TEST(TessellationOptions, BadAngleNamesTheField) {
  TessellationOptions options;
  options.angular_tolerance_deg = 0.0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_THAT(error, HasSubstr("TessellationOptions::angular_tolerance_deg = 0"));
}

TEST(Tessellation, ChordRuleIsMaxOfFloorAndRelativeDiagonal) {
  const Eigen::AlignedBox3d small(Eigen::Vector3d::Zero(), Eigen::Vector3d(6, 8, 0));  // diag 10
  const Eigen::AlignedBox3d large(Eigen::Vector3d::Zero(), Eigen::Vector3d(600, 800, 0));
  EXPECT_DOUBLE_EQ(EffectiveChordTolerance(0.0, small), 0.005);
  EXPECT_DOUBLE_EQ(EffectiveChordTolerance(-1.0, large), 0.1);
  EXPECT_DOUBLE_EQ(EffectiveChordTolerance(0.02, large), 0.02);
}

TEST(Tessellation, EveryTriangleHasAFaceAndTheMeshEnclosesTheVolume) {
  const TopoDS_Shape shape = testing::BoxWithHole();
  Mesh mesh;
  TessellationSummary summary;
  ASSERT_TRUE(TessellateShape(shape, TessellationOptions{}, &mesh, &summary).ok());
  EXPECT_EQ(summary.termination, TessellationSummary::Termination::kSuccess);
  EXPECT_EQ(summary.num_faces, 7);
  ASSERT_EQ(mesh.triangle_face_id.size(), mesh.triangles.size());
  ASSERT_EQ(mesh.vertex_uv.size(), mesh.vertices.size());
  for (int id : mesh.triangle_face_id) {
    EXPECT_GE(id, 1);
    EXPECT_LE(id, 7);
  }
  // Windings outward => positive volume. The hole is an inscribed polygon, so the mesh holds
  // more material than the solid, by at most chord x hole area.
  const double hole_area = 2 * kPi * testing::kHoleRadius * testing::kBoxZ;
  const double volume = testing::kBoxX * testing::kBoxY * testing::kBoxZ -
                        kPi * testing::kHoleRadius * testing::kHoleRadius * testing::kBoxZ;
  const double mesh_volume = testing::SignedVolume(mesh);
  EXPECT_GE(mesh_volume, volume - 1e-9 * volume);
  EXPECT_LE(mesh_volume, volume + summary.chord_tolerance_mm * hole_area);
}

TEST(Tessellation, SphereTrianglesPointOutwardWithinTheChord) {
  const double r = 25.0;
  const Eigen::Vector3d c(1, 2, 3);
  TessellationOptions options;
  options.chord_tolerance_mm = 0.05;
  Mesh mesh;
  TessellationSummary summary;
  ASSERT_TRUE(TessellateShape(testing::Sphere(r, c), options, &mesh, &summary).ok());
  EXPECT_DOUBLE_EQ(summary.chord_tolerance_mm, 0.05);
  // Nodes are evaluated on the surface: double rounding only.
  for (const auto& v : mesh.vertices) EXPECT_NEAR((v - c).norm(), r, 1e-9 * r);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.TriangleArea(t) < 1e-12) continue;  // pole slivers have no direction
    const Eigen::Vector3d centroid = (mesh.vertices[mesh.triangles[t][0]] +
                                      mesh.vertices[mesh.triangles[t][1]] +
                                      mesh.vertices[mesh.triangles[t][2]]) / 3.0;
    EXPECT_GT(mesh.TriangleNormal(t).dot(centroid - c), 0.0) << "triangle " << t;
    // The chord tolerance bounds the triangle-to-surface distance (BRepMesh's own check
    // uses the same deflection; 1 % headroom for its midpoint-based estimate).
    EXPECT_GE((centroid - c).norm(), r - 1.01 * options.chord_tolerance_mm) << "triangle " << t;
  }
}

TEST(Tessellation, HoleTrianglesPointIntoTheHole) {
  Mesh mesh;
  TessellationSummary summary;
  ASSERT_TRUE(TessellateShape(testing::BoxWithHole(), TessellationOptions{}, &mesh, &summary).ok());
  const Eigen::Vector2d axis(testing::kBoxX / 2, testing::kBoxY / 2);
  int hole_triangles = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d centroid = (mesh.vertices[mesh.triangles[t][0]] +
                                      mesh.vertices[mesh.triangles[t][1]] +
                                      mesh.vertices[mesh.triangles[t][2]]) / 3.0;
    const Eigen::Vector2d radial = centroid.head<2>() - axis;
    if (radial.norm() > testing::kHoleRadius + 1e-6) continue;  // planar faces
    ++hole_triangles;
    EXPECT_LT(mesh.TriangleNormal(t).head<2>().dot(radial), 0.0) << "triangle " << t;
  }
  EXPECT_GT(hole_triangles, 0);
}

TEST(Tessellation, VertexUvIsTheParameterOfTheVertexOnItsFace) {
  const TopoDS_Shape shape = testing::Torus(30.0, 8.0);
  Mesh mesh;
  TessellationSummary summary;
  ASSERT_TRUE(TessellateShape(shape, TessellationOptions{}, &mesh, &summary).ok());
  TopExp_Explorer ex(shape, TopAbs_FACE);
  const Handle(Geom_Surface) surface = BRep_Tool::Surface(TopoDS::Face(ex.Current()));
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const gp_Pnt p = surface->Value(mesh.vertex_uv[v].x(), mesh.vertex_uv[v].y());
    // Same evaluation as BRepMesh's: rounding only.
    EXPECT_NEAR((Eigen::Vector3d(p.X(), p.Y(), p.Z()) - mesh.vertices[v]).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace cadinspect
