#include "cad/occt_reader.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BSplineSurface.hxx>
#include <BRep_Tool.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "cad/cad_reader.h"
#include "tests/cad/occt_model_checks.h"
#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;
using testing::ExpectNormalsPointOutOfTheSolid;
using testing::ExpectVerticesOnExactSurface;
constexpr double kPi = std::numbers::pi;

TEST(OcctReader, BoxWithHoleFacesTypesAreasAndNormals) {
  const TopoDS_Shape shape = testing::BoxWithHole();
  const CadModel model = testing::ModelOf(shape);
  ASSERT_EQ(model.faces.size(), 7u);
  int planes = 0, cylinders = 0;
  double area = 0.0;
  for (const Face& f : model.faces) {
    EXPECT_TRUE(f.surface.has_value()) << f.id;
    EXPECT_TRUE(f.unsupported_reason.empty()) << f.unsupported_reason;
    planes += f.type == SurfaceType::kPlane;
    cylinders += f.type == SurfaceType::kCylinder;
    area += f.area_mm2;
    ASSERT_TRUE(f.primitive.has_value());
    EXPECT_FALSE(f.trim_loops_uv.empty());
  }
  EXPECT_EQ(planes, 6);
  EXPECT_EQ(cylinders, 1);
  const double r = testing::kHoleRadius;
  const double exact = 2 * (testing::kBoxX * testing::kBoxY - kPi * r * r) +
                       2 * testing::kBoxZ * (testing::kBoxX + testing::kBoxY) +
                       2 * kPi * r * testing::kBoxZ;
  // BRepGProp integrates with Gauss points: exact for these polynomial/trigonometric faces
  // to its 1e-9 relative default.
  EXPECT_NEAR(area, exact, 1e-8 * exact);
  ExpectNormalsPointOutOfTheSolid(shape, model);
  ExpectVerticesOnExactSurface(model, 50.0, /*exact_edges=*/true);
}

TEST(OcctReader, PlanePrimitiveNormalIsOutwardAndHoleHasTwoLoops) {
  const CadModel model = testing::ModelOf(testing::BoxWithHole());
  int top = 0;
  for (const Face& f : model.faces) {
    if (f.type != SurfaceType::kPlane) continue;
    const Eigen::Vector3d centre = f.bbox.center();
    // Outward normal = away from the box centre, along one axis.
    const Eigen::Vector3d away = centre - Eigen::Vector3d(20, 15, 10);
    EXPECT_GT(f.primitive->axis.dot(away), 0.0) << "face " << f.id;
    EXPECT_NEAR(std::abs(f.primitive->axis.maxCoeff()) + std::abs(f.primitive->axis.minCoeff()),
                1.0, 1e-12);
    if (f.primitive->axis.z() > 0.5) {
      ++top;
      ASSERT_EQ(f.trim_loops_uv.size(), 2u);  // outer rectangle, then the hole
      for (const Eigen::Vector2d& uv : f.trim_loops_uv[1]) {
        const Eigen::Vector3d p = f.surface->Evaluate(uv.x(), uv.y());
        // Loop points lie on the hole's circle (pcurve evaluation: rounding only).
        EXPECT_NEAR((p.head<2>() - Eigen::Vector2d(20, 15)).norm(), testing::kHoleRadius, 1e-9);
        EXPECT_NEAR(p.z(), testing::kBoxZ, 1e-9);
      }
    }
  }
  EXPECT_EQ(top, 1);
}

// Closed forms of the converted analytic surfaces at random parameters of the NURBS domain:
// the conversion is exact, so only rounding remains (1e-12 relative).
TEST(OcctReader, AnalyticFacesConvertExactly) {
  Rng& rng = testing::TestRng();
  const double r = 25.0;
  const CadModel sphere = testing::ModelOf(testing::Sphere(r, Eigen::Vector3d(1, 2, 3)));
  const CadModel torus = testing::ModelOf(testing::Torus(30.0, 8.0));
  const CadModel cone = testing::ModelOf(testing::Cone(10.0, 4.0, 12.0));
  for (const CadModel* m : {&sphere, &torus, &cone}) {
    for (const Face& f : m->faces) {
      ASSERT_TRUE(f.surface.has_value());
      const NurbsSurface& s = *f.surface;
      for (int i = 0; i < 200; ++i) {
        const double u = rng.Uniform(s.u_min(), s.u_max()), v = rng.Uniform(s.v_min(), s.v_max());
        const Eigen::Vector3d p = s.Evaluate(u, v);
        if (f.type == SurfaceType::kSphere) {
          EXPECT_NEAR((p - Eigen::Vector3d(1, 2, 3)).norm(), r, 1e-12 * r);
        } else if (f.type == SurfaceType::kTorus) {
          const Eigen::Vector3d ring(p.x(), p.y(), 0.0);
          EXPECT_NEAR((p - 30.0 * ring.normalized()).norm(), 8.0, 1e-12 * 30.0);
        } else if (f.type == SurfaceType::kCone) {
          // Radius falls linearly from 10 at z = 0 to 4 at z = 12.
          EXPECT_NEAR(p.head<2>().norm(), 10.0 - 0.5 * p.z(), 1e-12 * 10.0);
        }
      }
    }
  }
  for (const CadModel* m : {&sphere, &torus, &cone}) ExpectVerticesOnExactSurface(*m, 60.0, true);
  ExpectNormalsPointOutOfTheSolid(testing::Sphere(r, Eigen::Vector3d(1, 2, 3)), sphere);
  ExpectNormalsPointOutOfTheSolid(testing::Torus(30.0, 8.0), torus);
  ExpectNormalsPointOutOfTheSolid(testing::Cone(10.0, 4.0, 12.0), cone);
}

TEST(OcctReader, BossNormalsAndPrimitive) {
  const TopoDS_Shape shape = testing::BoxWithBoss();
  const CadModel model = testing::ModelOf(shape);
  EXPECT_EQ(model.faces.size(), 8u);
  bool found = false;
  for (const Face& f : model.faces) {
    if (f.type != SurfaceType::kCylinder) continue;
    found = true;
    EXPECT_NEAR(f.primitive->radius_mm, testing::kHoleRadius, 1e-12);
    EXPECT_NEAR(std::abs(f.primitive->axis.z()), 1.0, 1e-12);
  }
  EXPECT_TRUE(found);
  ExpectNormalsPointOutOfTheSolid(shape, model);
}

TEST(OcctReader, IgesRoundTripKeepsDirectoryEntryNumbers) {
  const std::string path = testing::MakeTempDir() + "/box.igs";
  ASSERT_TRUE(testing::WriteIges(testing::BoxWithHole(), path));
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadOcctFile(path, OcctFormat::kIges, CadReadOptions{}, &model, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(model.format, "iges");
  ASSERT_EQ(model.faces.size(), 7u);
  std::set<int> ids;
  for (const Face& f : model.faces) {
    EXPECT_GT(f.source_id, 0);
    EXPECT_EQ(f.source_id % 2, 1) << "IGES DE numbers are odd";
    ids.insert(f.source_id);
  }
  EXPECT_EQ(ids.size(), 7u);
  EXPECT_EQ(summary.termination, CadReadTermination::kSuccess);
}

TEST(OcctReader, StepRoundTripKeepsEntityIds) {
  const std::string path = testing::MakeTempDir() + "/box.stp";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), path));
  CadModel model;
  const Status status = ReadOcctFile(path, OcctFormat::kStep, CadReadOptions{}, &model, nullptr);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(model.faces.size(), 7u);
  std::set<int> ids;
  for (const Face& f : model.faces) ids.insert(f.source_id);
  EXPECT_EQ(ids.size(), 7u);
  EXPECT_EQ(ids.count(0), 0u);
  // #ids name ADVANCED_FACE entities of the file.
  const std::string text = testing::ReadFile(path);
  for (int id : ids) EXPECT_THAT(text, HasSubstr("#" + std::to_string(id) + " = ADVANCED_FACE"));
}

TEST(OcctReader, IgesInCentimetresComesOutInMillimetres) {
  const std::string path = testing::MakeTempDir() + "/box_cm.igs";
  ASSERT_TRUE(testing::WriteIges(testing::BoxWithHole(), path, "CM"));
  // The global section declares centimetres (unit flag 2, name "CM").
  EXPECT_THAT(testing::ReadFile(path), HasSubstr("2HCM"));
  CadModel model;
  ASSERT_TRUE(ReadOcctFile(path, OcctFormat::kIges, CadReadOptions{}, &model, nullptr).ok());
  const Eigen::AlignedBox3d box = model.BoundingBox();
  // Vertices of planar faces are exact; the file stores cm values printed to 1e-12 or so.
  EXPECT_THAT(box.min(), EigenNear(Eigen::Vector3d(0, 0, 0), 1e-6));
  EXPECT_THAT(box.max(), EigenNear(Eigen::Vector3d(testing::kBoxX, testing::kBoxY, testing::kBoxZ), 1e-6));
}

TEST(OcctReader, BadFilesAreInvalidInputNamingTheFile) {
  const std::string dir = testing::MakeTempDir();
  const std::string step = dir + "/box.stp", iges = dir + "/box.igs";
  ASSERT_TRUE(testing::WriteStep(testing::BoxWithHole(), step));
  ASSERT_TRUE(testing::WriteIges(testing::BoxWithHole(), iges));
  const auto truncate = [](const std::string& from, const std::string& to) {
    const std::string text = testing::ReadFile(from);
    std::ofstream(to, std::ios::binary) << text.substr(0, text.size() / 3);
  };
  truncate(step, dir + "/cut.stp");
  truncate(iges, dir + "/cut.igs");
  std::ofstream(dir + "/garbage.stp") << "ISO-10303-21;\nthis is not a step file\n";
  std::ofstream(dir + "/empty.igs");
  const std::vector<std::pair<std::string, OcctFormat>> cases = {
      {dir + "/cut.stp", OcctFormat::kStep},     {dir + "/cut.igs", OcctFormat::kIges},
      {dir + "/garbage.stp", OcctFormat::kStep}, {dir + "/empty.igs", OcctFormat::kIges},
      {dir + "/missing.igs", OcctFormat::kIges}};
  for (const auto& [path, format] : cases) {
    CadModel model;
    CadReadSummary summary;
    const Status status = ReadOcctFile(path, format, CadReadOptions{}, &model, &summary);
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput) << path << ": " << status.ToString();
    EXPECT_THAT(status.message(), HasSubstr(path));
    EXPECT_EQ(summary.termination, CadReadTermination::kFailed) << path;
  }
}

TEST(OcctReader, CurvesOnlyIgesHasNoFaces) {
  const std::string path = testing::MakeTempDir() + "/edge.igs";
  ASSERT_TRUE(testing::WriteIges(BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(10, 0, 0)).Shape(), path));
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadOcctFile(path, OcctFormat::kIges, CadReadOptions{}, &model, &summary);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr(path));
  EXPECT_THAT(status.message(), HasSubstr("no faces"));
}

// An offset of a B-spline has no exact NURBS: the face is kept, evaluated by OpenCASCADE in
// the offset surface's own parameters, and the summary says so.
TEST(OcctReader, OffsetOfABSplineIsEvaluatedByOpenCascade) {
  const TopoDS_Shape face = testing::OffsetBSplineFace(2.0);
  const Handle(Geom_Surface) offset = BRep_Tool::Surface(TopoDS::Face(face));
  CadModel model;
  CadReadSummary summary;
  ASSERT_TRUE(CadModelFromShape(face, CadReadOptions{}, &model, &summary).ok()) << summary.message;
  ASSERT_EQ(model.faces.size(), 1u);
  const Face& f = model.faces[0];
  EXPECT_EQ(f.type, SurfaceType::kOffset);
  EXPECT_FALSE(f.surface.has_value());
  ASSERT_TRUE(f.occt_surface.has_value());
  EXPECT_EQ(EvaluationOf(f), FaceEvaluation::kOpenCascade);
  EXPECT_EQ(summary.opencascade_faces, 1);
  EXPECT_THAT(summary.BriefReport(), HasSubstr("1 evaluated by OpenCASCADE"));
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_THAT(summary.warnings[0], HasSubstr("an offset of a Geom_BSplineSurface has no exact NURBS form"));
  // The same parameters as the offset surface: OpenCASCADE's own evaluation, bit for bit.
  Rng& rng = testing::TestRng();
  for (int i = 0; i < 100; ++i) {
    const double u = rng.Uniform(0.0, 1.0), v = rng.Uniform(0.0, 1.0);
    const gp_Pnt p = offset->Value(u, v);
    EXPECT_EQ(f.occt_surface->Evaluate(u, v), Eigen::Vector3d(p.X(), p.Y(), p.Z()));
  }
  // Tessellation vertices carry those parameters.
  ExpectVerticesOnExactSurface(model, 30.0);
}

class RealData : public ::testing::TestWithParam<testing::RealModel> {};

TEST_P(RealData, FaceCountsNurbsAndOutwardNormals) { testing::CheckRealModel(GetParam()); }

// The AP242 editions of the NIST models are checked in occt_reader_ap242_test.
INSTANTIATE_TEST_SUITE_P(
    SharedRealData, RealData,
    ::testing::Values(
        testing::RealModel{"realdata/occt-deflector-iges/occ22470_DEFLETTORE.igs", OcctFormat::kIges, 18, true},
        testing::RealModel{"realdata/asi-turbine-blade-iges/blade.igs", OcctFormat::kIges, 9, false},
        testing::RealModel{"realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp", OcctFormat::kStep, 664, true},
        testing::RealModel{"realdata/occt-linkrods-step/linkrods.step", OcctFormat::kStep, 37, true}),
    [](const auto& info) { return testing::RealModelName(info.param); });

}  // namespace
}  // namespace cadinspect
