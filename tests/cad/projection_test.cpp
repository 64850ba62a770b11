#include "cad/projection.h"

#include <GeomAPI_ProjectPointOnSurf.hxx>

#include <cmath>

#include "cad/analytic_faces.h"
#include "cad/cad_reader.h"
#include "tests/cad/nurbs_test_surfaces.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using testing::TestRng;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ProjectionTest, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ProjectionOptions().Check(&error)) << error;
  ProjectionOptions bad;
  bad.max_iterations = 0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_NE(error.find("ProjectionOptions::max_iterations = 0"), std::string::npos) << error;
  bad = ProjectionOptions();
  bad.step_tolerance_mm = -1;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_NE(error.find("step_tolerance_mm"), std::string::npos) << error;
}

AnalyticFrame TiltedFrame() {
  AnalyticFrame frame;
  frame.origin = {12, -7, 30};
  frame.axis = Eigen::Vector3d(0.2, 0.5, 1.0).normalized();
  frame.x_dir = frame.axis.unitOrthogonal();
  return frame;
}

// Points at a known signed distance (up to 1 mm) along the outward normal of a random interior
// point of an exact analytic face; the projection must recover that distance and foot to
// 1e-9 mm (the bar; Newton stops at 1e-10 mm steps, the residual is second order).
void ExpectExactOnAnalyticFace(Face face, int cells, double margin_uv) {
  CadModel model;
  AddFace(&model, std::move(face));
  TessellateUntrimmedFaces(&model, cells);
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  ASSERT_TRUE(projector) << status.ToString();
  const Face& f = model.face(1);
  const NurbsSurface& s = *f.surface;
  int iterations = 0;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const double u = TestRng().Uniform(s.u_min() + margin_uv, s.u_max() - margin_uv);
    const double v = TestRng().Uniform(s.v_min() + margin_uv, s.v_max() - margin_uv);
    const SurfaceDerivatives d = s.Derivatives(u, v, 1);
    const Eigen::Vector3d normal = f.OutwardSign() * d.su.cross(d.sv).normalized();
    const double offset = TestRng().Uniform(-1.0, 1.0);
    const Eigen::Vector3d p = d.p + offset * normal;
    const SurfaceProjection r = projector->Project(p);
    ASSERT_TRUE(r.found());
    ASSERT_TRUE(r.converged) << "point " << k << " it " << r.iterations << " bnd " << r.on_boundary << " d " << r.signed_distance_mm << " off " << offset << " uv " << r.uv.transpose() << " true " << u << " " << v;
    EXPECT_TRUE(r.exact);
    ASSERT_NEAR(r.signed_distance_mm, offset, 1e-9) << ToString(f.type) << " point " << k;
    ASSERT_THAT(r.foot, EigenNear(d.p, 1e-9)) << ToString(f.type) << " point " << k;
    ASSERT_THAT(r.normal, EigenNear(normal, 1e-9));
    iterations += r.iterations;
  }
  // "Visual system for fast and automated inspection of 3D parts" §5.1: "less than four to five
  // iterations" from a tessellation seed.
  EXPECT_LE(static_cast<double>(iterations) / n, 5.0) << ToString(f.type);
}

TEST(ProjectionTest, ExactOnPlanes) {
  ExpectExactOnAnalyticFace(MakePlaneFace({1, 2, 3}, Eigen::Vector3d(0.6, 0.8, 0), Eigen::Vector3d::UnitZ(),
                                          {-20, 30}, {-5, 15}), 8, 1e-3);
}

TEST(ProjectionTest, ExactOnCylindersAcrossTheSeam) {
  ExpectExactOnAnalyticFace(MakeCylinderFace(TiltedFrame(), 25, {0, 2 * kPi}, {-10, 40}), 24, 0.0);
  ExpectExactOnAnalyticFace(MakeCylinderFace(TiltedFrame(), 12, {0, 2 * kPi}, {0, 20}, false), 24, 0.0);
}

TEST(ProjectionTest, ExactOnCones) {
  ExpectExactOnAnalyticFace(MakeConeFace(TiltedFrame(), 0.4, {0, 2 * kPi}, {10, 40}), 24, 0.0);
}

TEST(ProjectionTest, ExactOnSpheresIncludingNearThePoles) {
  ExpectExactOnAnalyticFace(MakeSphereFace(TiltedFrame(), 30, {0, 2 * kPi}, {-kPi / 2, kPi / 2}), 24, 1e-4);
  ExpectExactOnAnalyticFace(MakeSphereFace(TiltedFrame(), 8, {0, 2 * kPi}, {-kPi / 2, kPi / 2}, false), 24, 1e-4);
}

TEST(ProjectionTest, ExactOnTori) {
  ExpectExactOnAnalyticFace(MakeTorusFace(TiltedFrame(), 40, 6, {0, 2 * kPi}, {0, 2 * kPi}), 32, 0.0);
}

TEST(ProjectionTest, NeighbourFaceTakesOverAtBoxEdgesAndCorners) {
  const CadModel box = MakeBoxModel({20, 20, 20}, 2);
  Status status;
  const auto projector = CadProjector::Build(box, ProjectionOptions(), &status);
  ASSERT_TRUE(projector);
  // Outside beyond the edge shared by the +x and +y faces: the foot is on that edge, at
  // distance sqrt(0.5^2 + 0.25^2), outside (positive).
  SurfaceProjection r = projector->Project({10.5, 10.25, 3});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.signed_distance_mm, std::hypot(0.5, 0.25), 1e-12);
  EXPECT_THAT(r.foot, EigenNear(Eigen::Vector3d(10, 10, 3), 1e-12));
  EXPECT_TRUE(r.on_boundary);
  // Inside near a corner: the nearest face wins with a negative distance.
  r = projector->Project({9.9, 9.7, -9.8});
  EXPECT_EQ(r.face_id, 1);  // +x
  EXPECT_NEAR(r.signed_distance_mm, -0.1, 1e-12);
  EXPECT_FALSE(r.on_boundary);
  // Outside a corner: the corner itself.
  r = projector->Project({11, 12, 13});
  EXPECT_THAT(r.foot, EigenNear(Eigen::Vector3d(10, 10, 10), 1e-12));
  EXPECT_NEAR(r.signed_distance_mm, std::sqrt(1 + 4 + 9), 1e-12);
  // Beyond max distance: nothing.
  EXPECT_FALSE(projector->Project({13, 0, 0}, 2.0).found());
  EXPECT_TRUE(projector->Project({11.5, 0, 0}, 2.0).found());
}

TEST(ProjectionTest, BatchEqualsSingleQueries) {
  CadModel model;
  AddFace(&model, MakeSphereFace(TiltedFrame(), 10, {0, 2 * kPi}, {-kPi / 2, kPi / 2}));
  AddFace(&model, MakeCylinderFace(TiltedFrame(), 5, {0, 2 * kPi}, {12, 30}));
  TessellateUntrimmedFaces(&model, 16);
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  ASSERT_TRUE(projector);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 5000; ++k)
    points.push_back(TiltedFrame().origin + Eigen::Vector3d(TestRng().Uniform(-15, 15), TestRng().Uniform(-15, 15),
                                                            TestRng().Uniform(-15, 35)));
  std::vector<SurfaceProjection> batch;
  projector->ProjectBatch(points, 4.0, &batch);
  ASSERT_EQ(batch.size(), points.size());
  int found = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    const SurfaceProjection single = projector->Project(points[k], 4.0);
    ASSERT_EQ(batch[k].face_id, single.face_id);
    if (!single.found()) continue;
    ++found;
    EXPECT_EQ(batch[k].signed_distance_mm, single.signed_distance_mm);
    EXPECT_LE(std::abs(single.signed_distance_mm), 4.0);
  }
  EXPECT_GT(found, 500);
}

TEST(ProjectionTest, FacesWithoutSurfaceFallBackToTheTessellation) {
  CadModel model = MakeBoxModel({10, 10, 10}, 2);
  for (Face& f : model.faces) f.surface.reset();  // as STL regions
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  ASSERT_TRUE(projector);
  const SurfaceProjection r = projector->Project({5.5, 1, 2});
  EXPECT_EQ(r.face_id, 1);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.signed_distance_mm, 0.5, 1e-12);
  EXPECT_THAT(r.normal, EigenNear(Eigen::Vector3d::UnitX(), 1e-15));
}

TEST(ProjectionTest, BuildRejectsInconsistentModels) {
  CadModel model = MakeBoxModel({10, 10, 10}, 2);
  model.mesh.triangle_face_id[3] = 9;
  Status status;
  EXPECT_FALSE(CadProjector::Build(model, ProjectionOptions(), &status));
  EXPECT_NE(status.message().find("triangle 3 has face id 9"), std::string::npos) << status.message();
  model = MakeBoxModel({10, 10, 10}, 2);
  ProjectionOptions bad;
  bad.max_iterations = -2;
  EXPECT_FALSE(CadProjector::Build(model, bad, &status));
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
}

// Free-form: a random bicubic rational surface trimmed to a 200-gon inside its domain;
// random points within 1 mm compared with OpenCASCADE's GeomAPI_ProjectPointOnSurf on the
// untrimmed surface. Where OCCT's foot lies inside the trim and is the global minimum, both
// must agree to 1e-7 mm; elsewhere ours must stay inside the trim and can only be farther.
TEST(ProjectionTest, FreeFormTrimmedFaceAgreesWithOpenCascade) {
  CadModel model;
  Face face;
  face.type = SurfaceType::kBSpline;
  face.surface = testing::RandomSurface(TestRng(), 3, 3, 7, 6, true, false, 6.0);
  face.uv_domain = Eigen::AlignedBox2d(Eigen::Vector2d(face.surface->u_min(), face.surface->v_min()),
                                       Eigen::Vector2d(face.surface->u_max(), face.surface->v_max()));
  std::vector<Eigen::Vector2d> loop;
  const Eigen::Vector2d c = face.uv_domain.center(), half = 0.5 * face.uv_domain.sizes();
  for (int k = 0; k < 200; ++k) {
    const double a = 2 * kPi * k / 200;
    loop.push_back(c + Eigen::Vector2d(0.8 * half.x() * std::cos(a), 0.6 * half.y() * std::sin(a)));
  }
  face.trim_loops_uv = {loop};
  AddFace(&model, std::move(face));
  const NurbsSurface& s = *model.face(1).surface;
  TessellateUntrimmedFaces(&model, 48);
  Status status;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &status);
  ASSERT_TRUE(projector);
  const Handle(Geom_BSplineSurface) occt = testing::ToOcct(s);
  const TrimRegion trim(model.face(1));
  int compared = 0, occt_not_global = 0, boundary = 0;
  for (int k = 0; k < 3000; ++k) {
    const double u = TestRng().Uniform(s.u_min(), s.u_max()), v = TestRng().Uniform(s.v_min(), s.v_max());
    const SurfaceDerivatives d = s.Derivatives(u, v, 1);
    const Eigen::Vector3d p = d.p + TestRng().Uniform(-1, 1) * d.su.cross(d.sv).normalized();
    const SurfaceProjection ours = projector->Project(p);
    ASSERT_TRUE(ours.found());
    ASSERT_TRUE(ours.converged) << "point " << k;
    EXPECT_TRUE(trim.Contains(ours.uv, 1e-9)) << "point " << k;
    GeomAPI_ProjectPointOnSurf proj(gp_Pnt(p.x(), p.y(), p.z()), occt, s.u_min(), s.u_max(), s.v_min(), s.v_max());
    ASSERT_GT(proj.NbPoints(), 0);
    double ou = 0, ov = 0;
    proj.LowerDistanceParameters(ou, ov);
    const double theirs = proj.LowerDistance();
    const double mine = std::abs(ours.signed_distance_mm);
    // The untrimmed surface's minimum is a lower bound of the trimmed face's distance.
    if (!trim.Contains({ou, ov})) {
      EXPECT_GE(mine, theirs - 1e-9);
      boundary += ours.on_boundary;
      continue;
    }
    if (mine < theirs - 1e-7) {  // ours is closer: OCCT's answer was not the global minimum
      ++occt_not_global;
      continue;
    }
    ++compared;
    ASSERT_NEAR(mine, theirs, 1e-7) << "point " << k;
    // Away from the boundary the feet coincide too (unique minimum).
    EXPECT_THAT(ours.foot, EigenNear(testing::ToEigen(proj.NearestPoint()), 1e-6)) << "point " << k;
  }
  RecordProperty("compared", compared);
  RecordProperty("occt_not_global", occt_not_global);
  RecordProperty("boundary", boundary);
  EXPECT_GT(compared, 1000);
  EXPECT_GT(boundary, 100);
  EXPECT_LT(occt_not_global, compared / 20);
}

// Real models: a point moved outward (inward) from a facet centroid along the facet normal
// reports a positive (negative) distance. A facet lies up to one chord tolerance off the
// exact face (inside convex, outside concave regions), so the offsets are 0.5 mm / 0.05 mm
// beyond two chord tolerances; the magnitude can only shrink when another face is nearer,
// and grows by at most the chord deviation plus the facet-vs-surface normal tilt.
// Probes are unambiguous only where no other face's tessellation lies within the offset of
// the centroid (near an edge the probe may legitimately be nearest to, and on the other side
// of, the neighbour), and on facets whose normal is defined (not apex slivers).
void ExpectOutwardSigns(const std::string& relative) {
  const std::string path = testing::SharedPath(relative);
  if (path.empty()) GTEST_SKIP() << relative << " not available";
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadCadModel(path, CadReadOptions(), &model, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  Status build;
  const auto projector = CadProjector::Build(model, ProjectionOptions(), &build);
  ASSERT_TRUE(projector) << build.ToString();
  const Mesh& mesh = model.mesh;
  int checked = 0, wrong_sign = 0, inexact = 0;
  std::vector<ClosestPointHit> near;
  for (size_t t = 0; t < mesh.num_triangles(); t += 1 + mesh.num_triangles() / 4000) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d& b = mesh.vertices[tri[1]];
    const Eigen::Vector3d& e = mesh.vertices[tri[2]];
    const double edge2 = std::max({(b - a).squaredNorm(), (e - a).squaredNorm(), (e - b).squaredNorm()});
    if (!(2.0 * mesh.TriangleArea(t) > 1e-3 * edge2)) continue;  // sliver: normal undefined
    const Eigen::Vector3d c = (a + b + e) / 3.0;
    const double chord = 2.0 * model.chord_tolerance_mm;
    for (double offset : {0.5 + chord, -0.05 - chord}) {
      projector->index().ClosestPerFace(c, std::abs(offset) + chord, &near);
      if (near.size() != 1) continue;
      const SurfaceProjection r = projector->Project(c + offset * mesh.TriangleNormal(t));
      ASSERT_TRUE(r.found());
      ++checked;
      inexact += !r.exact;
      wrong_sign += (r.signed_distance_mm > 0) != (offset > 0);
      EXPECT_LE(std::abs(r.signed_distance_mm), std::abs(offset) + 2 * model.chord_tolerance_mm + 1e-3);
    }
  }
  ::testing::Test::RecordProperty("checked", checked);
  ::testing::Test::RecordProperty("wrong_sign", wrong_sign);
  ::testing::Test::RecordProperty("inexact", inexact);
  EXPECT_GT(checked, 100);
  EXPECT_EQ(wrong_sign, 0) << relative;
  EXPECT_EQ(inexact, 0) << relative;  // every probe ends on an exact NURBS face
}

TEST(ProjectionTest, DeflectorIgesNormalsPointOutward) {
  ExpectOutwardSigns("realdata/occt-deflector-iges/occ22470_DEFLETTORE.igs");
}

TEST(ProjectionTest, TurbineBladeIgesNormalsPointOutward) {
  ExpectOutwardSigns("realdata/asi-turbine-blade-iges/blade.igs");
}

TEST(ProjectionTest, NistCtc02StepNormalsPointOutward) {
  ExpectOutwardSigns("realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp");
}

}  // namespace
}  // namespace cadinspect
