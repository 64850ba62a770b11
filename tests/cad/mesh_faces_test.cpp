#include "cad/mesh_faces.h"

#include <cmath>
#include <numbers>

#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

// The tessellation of a CAD solid as a plain STL would carry it: one vertex triple per
// triangle (unwelded), no face ids, no (u, v).
Mesh AsTriangleSoup(const Mesh& mesh) {
  Mesh soup;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int c = 0; c < 3; ++c) soup.vertices.push_back(mesh.vertices[t[c]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  return soup;
}

TEST(MeshFacesOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(MeshFacesOptions{}.Check(&error)) << error;
}

TEST(MeshFacesOptions, BadFeatureAngleNamesTheField) {
  MeshFacesOptions options;
  options.feature_angle_deg = 180.0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_THAT(error, HasSubstr("MeshFacesOptions::feature_angle_deg = 180"));
}

TEST(MeshFaces, BoxWithBossGivesSevenPlanesAndOneCylinder) {
  const CadModel cad = testing::ModelOf(testing::BoxWithBoss());
  const Mesh soup = AsTriangleSoup(cad.mesh);
  CadModel model;
  MeshFacesSummary summary;
  ASSERT_TRUE(MeshToCadModel(soup, MeshFacesOptions{}, &model, &summary).ok()) << summary.message;
  EXPECT_EQ(summary.input_vertices, soup.vertices.size());
  // Welding restores one vertex per position: the CAD tessellation duplicates vertices only
  // along face boundaries, so the welded count is at most the CAD mesh's.
  EXPECT_LE(summary.welded_vertices, cad.mesh.vertices.size());
  EXPECT_EQ(summary.boundary_edges, 0u);  // closed solid
  EXPECT_EQ(summary.non_manifold_edges, 0u);
  ASSERT_EQ(model.faces.size(), 8u) << summary.FullReport();
  EXPECT_EQ(summary.planes, 7);
  EXPECT_EQ(summary.cylinders, 1);
  double area = 0.0, cad_area = 0.0;
  for (const Face& f : model.faces) {
    area += f.area_mm2;
    ASSERT_TRUE(f.primitive.has_value());
    EXPECT_FALSE(f.surface.has_value());
    if (f.type == SurfaceType::kCylinder) {
      // Vertices lie on the cylinder (BRepMesh evaluates them on it): rounding only.
      EXPECT_NEAR(f.primitive->radius_mm, testing::kHoleRadius, 1e-9);
      EXPECT_NEAR(std::abs(f.primitive->axis.z()), 1.0, 1e-9);
    } else {
      // Plane normals point out of the material: away from the solid's inside.
      const Eigen::Vector3d inside(20, 15, 10);
      EXPECT_GT(f.primitive->axis.dot(f.bbox.center() - inside), 0.0) << "face " << f.id;
    }
  }
  for (size_t t = 0; t < cad.mesh.triangles.size(); ++t) cad_area += cad.mesh.TriangleArea(t);
  EXPECT_NEAR(area, cad_area, 1e-9 * cad_area);
  ASSERT_EQ(model.mesh.triangle_face_id.size(), model.mesh.triangles.size());
}

TEST(MeshFaces, SphereIsOneSphericalFace) {
  const Eigen::Vector3d c(5, -3, 2);
  const CadModel cad = testing::ModelOf(testing::Sphere(20.0, c));
  CadModel model;
  MeshFacesSummary summary;
  ASSERT_TRUE(MeshToCadModel(AsTriangleSoup(cad.mesh), MeshFacesOptions{}, &model, &summary).ok());
  ASSERT_EQ(model.faces.size(), 1u) << summary.FullReport();
  EXPECT_EQ(model.faces[0].type, SurfaceType::kSphere);
  EXPECT_NEAR(model.faces[0].primitive->radius_mm, 20.0, 1e-9);
  EXPECT_THAT(model.faces[0].primitive->origin, EigenNear(c, 1e-9));
}

TEST(MeshFaces, FeatureAngleDecidesWhereFacesEnd) {
  // A cylinder tessellated at 10 degrees is one face at 30 degrees, and splits into many
  // once the threshold is below the facet angle.
  const CadModel cad = testing::ModelOf(testing::BoxWithBoss());
  MeshFacesOptions fine;
  fine.feature_angle_deg = 1.0;
  CadModel model;
  MeshFacesSummary summary;
  ASSERT_TRUE(MeshToCadModel(AsTriangleSoup(cad.mesh), fine, &model, &summary).ok());
  EXPECT_GT(model.faces.size(), 8u);
  EXPECT_EQ(summary.planes, static_cast<int>(model.faces.size()) - summary.cylinders -
                                summary.spheres - summary.cones - summary.freeform);
}

TEST(MeshFaces, NonManifoldEdgeIsReportedAndNotGrownAcross) {
  // Three coplanar-ish fins on one edge (0, 1): every triangle its own face.
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0.01}, {0.5, 0, 1}};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  CadModel model;
  MeshFacesSummary summary;
  ASSERT_TRUE(MeshToCadModel(mesh, MeshFacesOptions{}, &model, &summary).ok());
  EXPECT_EQ(summary.non_manifold_edges, 1u);
  EXPECT_EQ(model.faces.size(), 3u);
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_THAT(summary.warnings[0], HasSubstr("non-manifold"));
}

TEST(MeshFaces, OnlyDegenerateTrianglesIsInvalidInput) {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 0, 1}};
  CadModel model;
  MeshFacesSummary summary;
  const Status status = MeshToCadModel(mesh, MeshFacesOptions{}, &model, &summary);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(summary.termination, MeshFacesSummary::Termination::kFailed);
  EXPECT_EQ(summary.degenerate_triangles, 2u);
}

}  // namespace
}  // namespace cadinspect
