#include "cad/analytic_faces.h"

#include <cmath>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;

AnalyticFrame TiltedFrame() {
  AnalyticFrame frame;
  frame.origin = {10, -4, 2};
  frame.axis = Eigen::Vector3d(0.3, -0.4, 1.0).normalized();
  frame.x_dir = frame.axis.unitOrthogonal();
  return frame;
}

// Volume enclosed by a closed mesh (divergence theorem); positive when wound outward.
double SignedVolume(const Mesh& mesh) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6.0;
  return v;
}

TEST(AnalyticFacesTest, EveryBuilderGivesAValidSurfaceDomainAndTrim) {
  const AnalyticFrame f = TiltedFrame();
  const std::vector<Face> faces = {
      MakePlaneFace({0, 0, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {-1, 2}, {0, 3}),
      MakeCylinderFace(f, 5, {0, 2 * kPi}, {0, 10}), MakeConeFace(f, 0.4, {0, kPi}, {1, 5}),
      MakeSphereFace(f, 3, {0, 2 * kPi}, {-kPi / 2, kPi / 2}), MakeTorusFace(f, 8, 2, {0, 1}, {0, 2 * kPi})};
  const SurfaceType types[] = {SurfaceType::kPlane, SurfaceType::kCylinder, SurfaceType::kCone,
                               SurfaceType::kSphere, SurfaceType::kTorus};
  for (size_t k = 0; k < faces.size(); ++k) {
    const Face& face = faces[k];
    std::string error;
    ASSERT_TRUE(face.surface.has_value());
    EXPECT_TRUE(face.surface->Check(&error)) << error;
    EXPECT_EQ(face.type, types[k]);
    ASSERT_TRUE(face.primitive.has_value());
    ASSERT_EQ(face.trim_loops_uv.size(), 1u);
    EXPECT_EQ(face.trim_loops_uv[0].size(), 4u);
    EXPECT_THAT(face.uv_domain.min(), EigenNear(Eigen::Vector2d(face.surface->u_min(), face.surface->v_min()), 0.0));
    EXPECT_THAT(face.uv_domain.max(), EigenNear(Eigen::Vector2d(face.surface->u_max(), face.surface->v_max()), 0.0));
    EXPECT_GT(face.area_mm2, 0.0);
  }
  // Rational quadratic arcs: the parameter equals the angle at the knots (multiples of 90 deg).
  EXPECT_THAT(faces[1].surface->knots_u(),
              ::testing::ElementsAre(0, 0, 0, kPi / 2, kPi / 2, kPi, kPi, 3 * kPi / 2, 3 * kPi / 2, 2 * kPi, 2 * kPi, 2 * kPi));
  const Eigen::Vector3d y_dir = f.axis.cross(f.x_dir);
  EXPECT_THAT(faces[1].surface->Evaluate(kPi / 2, 4.0), EigenNear(Eigen::Vector3d(f.origin + 4.0 * f.axis + 5.0 * y_dir), 1e-13));
}

TEST(AnalyticFacesTest, AreasMatchFineTessellations) {
  const AnalyticFrame f = TiltedFrame();
  CadModel model;
  AddFace(&model, MakeCylinderFace(f, 5, {0.2, 4.0}, {-2, 10}));
  AddFace(&model, MakeConeFace(f, 0.5, {0, 2 * kPi}, {2, 6}));
  AddFace(&model, MakeSphereFace(f, 3, {0, 5}, {-1.2, 0.7}));
  AddFace(&model, MakeTorusFace(f, 8, 2, {0, 2 * kPi}, {-2, 2.5}));
  TessellateUntrimmedFaces(&model, 200);
  std::vector<double> area(model.faces.size(), 0.0);
  for (size_t t = 0; t < model.mesh.num_triangles(); ++t)
    area[model.mesh.triangle_face_id[t] - 1] += model.mesh.TriangleArea(t);
  for (const Face& face : model.faces) {
    // Inscribed facets lose about theta^2 / 6 of the area, theta the cell angle (at most
    // 2 pi / 200 times 1.2 for the rational parameterisation): below 3e-4.
    EXPECT_NEAR(area[face.id - 1], face.area_mm2, 3e-4 * face.area_mm2) << "face " << face.id;
  }
}

TEST(AnalyticFacesTest, SphereBoundingBoxIsExact) {
  AnalyticFrame f;
  f.origin = {1, 2, 3};
  const Face s = MakeSphereFace(f, 4, {0, 2 * kPi}, {-kPi / 2, kPi / 2});
  // The extreme points sit at arc knots, which the 65 x 65 sampling hits exactly.
  EXPECT_THAT(s.bbox.min(), EigenNear(Eigen::Vector3d(-3, -2, -1), 1e-12));
  EXPECT_THAT(s.bbox.max(), EigenNear(Eigen::Vector3d(5, 6, 7), 1e-12));
}

TEST(AnalyticFacesTest, TrianglesWindOutwardAndCarryFaceIdsAndUv) {
  const AnalyticFrame f = TiltedFrame();
  CadModel model;
  AddFace(&model, MakeCylinderFace(f, 5, {0, 2 * kPi}, {0, 10}, true));
  AddFace(&model, MakeCylinderFace(f, 3, {0, 2 * kPi}, {0, 10}, false));  // a bore
  AddFace(&model, MakeSphereFace(f, 3, {0, 2 * kPi}, {-kPi / 2, kPi / 2}));
  AddFace(&model, MakeTorusFace(f, 8, 2, {0, 2 * kPi}, {0, 2 * kPi}, false));
  TessellateUntrimmedFaces(&model, 16);
  const Mesh& mesh = model.mesh;
  ASSERT_EQ(mesh.vertex_uv.size(), mesh.vertices.size());
  ASSERT_EQ(mesh.triangle_face_id.size(), mesh.num_triangles());
  EXPECT_GT(model.chord_tolerance_mm, 0.0);
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    const Face& face = model.face(mesh.triangle_face_id[t]);
    const Eigen::Vector3i& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {  // vertices are the surface at their uv
      const Eigen::Vector2d& uv = mesh.vertex_uv[tri[k]];
      ASSERT_THAT(mesh.vertices[tri[k]], EigenNear(face.surface->Evaluate(uv.x(), uv.y()), 0.0));
    }
    const Eigen::Vector2d uv = (mesh.vertex_uv[tri[0]] + mesh.vertex_uv[tri[1]] + mesh.vertex_uv[tri[2]]) / 3.0;
    const SurfaceDifferential d = ComputeDifferential(face.surface->Derivatives(uv.x(), uv.y(), 1));
    // Facets of 22.5 degree cells deviate from the surface normal by well under 30 degrees.
    EXPECT_GT(mesh.TriangleNormal(t).dot(face.OutwardSign() * d.normal), 0.85) << "triangle " << t;
  }
  // Outward winding of a closed sphere: the enclosed volume is positive and close to 4/3 pi R^3.
  CadModel sphere;
  AddFace(&sphere, MakeSphereFace(f, 3, {0, 2 * kPi}, {-kPi / 2, kPi / 2}));
  TessellateUntrimmedFaces(&sphere, 64);
  // Inscribed polyhedron: relative volume deficit ~ theta^2 / 4 with theta <= 2 pi / 64 * 1.2.
  EXPECT_NEAR(SignedVolume(sphere.mesh), 4.0 / 3.0 * kPi * 27.0, 4e-3 * 4.0 / 3.0 * kPi * 27.0);
}

TEST(AnalyticFacesTest, BoxModelIsClosedOutwardAndNumbered) {
  const CadModel box = MakeBoxModel({10, 20, 30}, 3);
  ASSERT_EQ(box.faces.size(), 6u);
  const Eigen::Vector3d outward[6] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                      -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(box.faces[k].id, k + 1);
    EXPECT_EQ(box.faces[k].type, SurfaceType::kPlane);
    EXPECT_THAT(box.faces[k].primitive->axis, EigenNear(outward[k], 0.0));
  }
  EXPECT_EQ(box.mesh.num_triangles(), 6u * 3 * 3 * 2);
  EXPECT_NEAR(SignedVolume(box.mesh), 6000.0, 1e-9);  // exact up to rounding
  for (size_t t = 0; t < box.mesh.num_triangles(); ++t)
    EXPECT_THAT(box.mesh.TriangleNormal(t), EigenNear(outward[box.mesh.triangle_face_id[t] - 1], 1e-15));
  EXPECT_THAT(box.BoundingBox().min(), EigenNear(Eigen::Vector3d(-5, -10, -15), 1e-12));
  double area = 0.0;
  for (const Face& face : box.faces) area += face.area_mm2;
  EXPECT_DOUBLE_EQ(area, 2 * (200 + 300 + 600));
  EXPECT_LE(box.chord_tolerance_mm, 1e-12);  // planes: only rounding
}

}  // namespace
}  // namespace cadinspect
