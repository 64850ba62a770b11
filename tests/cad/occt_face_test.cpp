// Faces of the kinds real models hold, converted one at a time: each must become measurable
// (our NURBS where an exact one exists, OpenCASCADE's evaluation otherwise), and points moved
// off OpenCASCADE's own surface by known amounts must come back at exactly those distances.
#include "cad/occt_face.h"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomConvert.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Circle.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Ellipse.hxx>
#include <Geom_Hyperbola.hxx>
#include <Geom_OffsetCurve.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <Geom_SurfaceOfRevolution.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <STEPControl_Reader.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Ax2.hxx>
#include <gp_Ax3.hxx>

#include <functional>
#include <numbers>

#include "cad/occt_reader.h"
#include "cad/projection.h"
#include "common/rng.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

constexpr double kPi = std::numbers::pi;
// The exactness asked of a measured distance, mm: conversions leave rounding (~1e-12 of the
// part's size) and Newton stops at 1e-10 mm steps, far below it.
constexpr double kExactMm = 1e-6;
// Offsets of the test points along the outward normal, mm: inside and outside, below the
// smallest radius of curvature of the test surfaces (several mm).
const std::vector<double> kOffsetsMm = {-0.3, -0.02, 0.01, 0.25};

Eigen::Vector3d ToEigen(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

// Samples (u, v) of the face inside its trim (OpenCASCADE's classifier) on a grid over 2 % to
// 98 % of its parameter box, each at least min_edge_mm from the face's edges in 3D.
std::vector<gp_Pnt2d> InteriorParameters(const TopoDS_Face& face, int n, double min_edge_mm) {
  double u1, u2, v1, v2;
  BRepTools::UVBounds(face, u1, u2, v1, v2);
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face);
  std::vector<gp_Pnt2d> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const gp_Pnt2d uv(u1 + (u2 - u1) * (0.02 + 0.96 * i / (n - 1)), v1 + (v2 - v1) * (0.02 + 0.96 * j / (n - 1)));
      if (BRepClass_FaceClassifier(face, uv, 1e-9).State() != TopAbs_IN) continue;
      if (min_edge_mm > 0.0) {
        const TopoDS_Shape vertex = BRepBuilderAPI_MakeVertex(s->Value(uv.X(), uv.Y())).Shape();
        double nearest = std::numeric_limits<double>::infinity();
        for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
          BRepExtrema_DistShapeShape distance(vertex, ex.Current());
          if (distance.IsDone()) nearest = std::min(nearest, distance.Value());
        }
        if (!(nearest >= min_edge_mm)) continue;
      }
      out.push_back(uv);
    }
  }
  return out;
}

// Points on OpenCASCADE's surface of `face` (face face_id of model), moved along its outward
// normal by each of kOffsetsMm, come back from the projector on that face at exactly that
// signed distance. Returns how many points were checked.
int ExpectKnownSignedDistances(const TopoDS_Face& face, const CadModel& model, int face_id, int grid,
                               double min_edge_mm) {
  Status status;
  const std::unique_ptr<CadProjector> projector = CadProjector::Build(model, ProjectionOptions{}, &status);
  EXPECT_TRUE(projector) << status.ToString();
  if (!projector) return 0;
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face);
  const double sign = face.Orientation() == TopAbs_REVERSED ? -1.0 : 1.0;
  int checked = 0;
  for (const gp_Pnt2d& uv : InteriorParameters(face, grid, min_edge_mm)) {
    gp_Pnt p;
    gp_Vec su, sv;
    s->D1(uv.X(), uv.Y(), p, su, sv);
    const Eigen::Vector3d normal = sign * ToEigen(su.Crossed(sv).XYZ()).normalized();
    for (double d : kOffsetsMm) {
      const SurfaceProjection r = projector->Project(ToEigen(p.XYZ()) + d * normal);
      EXPECT_EQ(r.face_id, face_id) << "(u, v) = (" << uv.X() << ", " << uv.Y() << "), d = " << d;
      EXPECT_TRUE(r.exact);
      EXPECT_NEAR(r.signed_distance_mm, d, kExactMm) << "(u, v) = (" << uv.X() << ", " << uv.Y() << ")";
      ++checked;
    }
  }
  return checked;
}

// Bicubic patch over [0, 30] x [0, 30] mm with a 6 mm bump; rational with weights up to 2.
Handle(Geom_BSplineSurface) BumpyPatch(bool rational) {
  TColgp_Array2OfPnt poles(1, 5, 1, 5);
  TColStd_Array2OfReal weights(1, 5, 1, 5);
  for (int i = 1; i <= 5; ++i) {
    for (int j = 1; j <= 5; ++j) {
      const double z = (i == 3 && j == 3) ? 6.0 : (i + j == 6 ? 2.0 : 0.0);
      poles(i, j) = gp_Pnt(7.5 * (i - 1), 7.5 * (j - 1), z);
      weights(i, j) = rational ? 1.0 + 0.25 * ((i * j) % 5) : 1.0;
    }
  }
  TColStd_Array1OfReal knots(1, 3);
  knots(1) = 0.0, knots(2) = 0.5, knots(3) = 1.0;
  TColStd_Array1OfInteger mults(1, 3);
  mults(1) = 4, mults(2) = 1, mults(3) = 4;
  if (rational) return new Geom_BSplineSurface(poles, weights, knots, knots, mults, mults, 3, 3);
  return new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
}

// Planar cubic curve in the xz plane at x = 15..25 mm (a meridian to revolve about z).
Handle(Geom_BSplineCurve) Meridian() {
  TColgp_Array1OfPnt poles(1, 5);
  const double x[] = {20, 24, 18, 25, 21}, z[] = {0, 4, 8, 12, 16};
  for (int i = 1; i <= 5; ++i) poles(i) = gp_Pnt(x[i - 1], 0.0, z[i - 1]);
  TColStd_Array1OfReal knots(1, 3);
  knots(1) = 0.0, knots(2) = 0.5, knots(3) = 1.0;
  TColStd_Array1OfInteger mults(1, 3);
  mults(1) = 4, mults(2) = 1, mults(3) = 4;
  return new Geom_BSplineCurve(poles, knots, mults, 3);
}

TopoDS_Face MakeFace(const Handle(Geom_Surface)& s, double u1, double u2, double v1, double v2) {
  BRepBuilderAPI_MakeFace make(s, u1, u2, v1, v2, 1e-7);
  EXPECT_TRUE(make.IsDone()) << s->DynamicType()->Name();
  return make.Face();
}

struct FaceCase {
  const char* name;
  std::function<TopoDS_Face()> make;
  FaceEvaluation expected;
};

std::vector<FaceCase> Cases() {
  const gp_Ax3 frame;
  const gp_Ax1 z_axis(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1));
  return {
      {"BSplineWhosePcurvesReachPastItsKnots",
       [] {
         // Real models' pcurves overshoot by 1e-9..1e-6; 5 % and 10 % here make it visible.
         const Handle(Geom_BSplineSurface) b = BumpyPatch(false);
         const TopoDS_Face face = MakeFace(b, 0.0, 1.0, 0.0, 1.0);
         b->Segment(0.05, 0.9, 0.0, 0.95);  // in place: the face keeps its range
         return face;
       },
       FaceEvaluation::kNurbs},
      {"RationalBSplinePastItsKnots",
       [] {
         const Handle(Geom_BSplineSurface) b = BumpyPatch(true);
         const TopoDS_Face face = MakeFace(b, 0.0, 1.0, 0.0, 1.0);
         b->Segment(0.0, 0.92, 0.04, 1.0);
         return face;
       },
       FaceEvaluation::kNurbs},
      {"PeriodicBSplineAcrossItsSeam",
       [] {
         TColgp_Array2OfPnt poles(1, 5, 1, 4);
         for (int i = 1; i <= 5; ++i)
           for (int j = 1; j <= 4; ++j)
             poles(i, j) = gp_Pnt((12.0 + j) * std::cos(2 * kPi * i / 5), (12.0 + j) * std::sin(2 * kPi * i / 5), 5.0 * j);
         TColStd_Array1OfReal uk(1, 6), vk(1, 2);
         TColStd_Array1OfInteger um(1, 6), vm(1, 2);
         for (int i = 1; i <= 6; ++i) uk(i) = (i - 1) / 5.0, um(i) = 1;
         vk(1) = 0.0, vk(2) = 1.0, vm(1) = vm(2) = 4;
         const Handle(Geom_BSplineSurface) b = new Geom_BSplineSurface(poles, uk, vk, um, vm, 3, 3, true, false);
         return MakeFace(b, -0.3, 0.4, 0.0, 1.0);
       },
       FaceEvaluation::kNurbs},
      {"ClosedRationalBSpline",
       [frame] {
         const Handle(Geom_Surface) cylinder = new Geom_CylindricalSurface(frame, 9.0);
         const Handle(Geom_BSplineSurface) b = GeomConvert::SurfaceToBSplineSurface(
             new Geom_RectangularTrimmedSurface(cylinder, 0.0, 2 * kPi, 0.0, 10.0));
         double u1, u2, v1, v2;
         b->Bounds(u1, u2, v1, v2);
         return MakeFace(b, u1, u2, v1, v2);
       },
       FaceEvaluation::kNurbs},
      {"TrimmedSurfaceNarrowerThanItsFace",
       [frame] {
         const Handle(Geom_RectangularTrimmedSurface) trimmed = new Geom_RectangularTrimmedSurface(
             new Geom_CylindricalSurface(frame, 9.0), 0.0, 1.5 * kPi, -5.0, 10.0);
         const TopoDS_Face face = MakeFace(trimmed, 0.0, 1.5 * kPi, -5.0, 10.0);
         trimmed->SetTrim(0.2, kPi, 0.0, 8.0);
         return face;
       },
       FaceEvaluation::kNurbs},
      {"OffsetOfACylinder",
       [frame] {
         return MakeFace(new Geom_OffsetSurface(new Geom_CylindricalSurface(frame, 8.0), 2.0), 0.0, kPi, 0.0, 10.0);
       },
       FaceEvaluation::kNurbs},
      {"OffsetOfABSpline",
       [] { return MakeFace(new Geom_OffsetSurface(BumpyPatch(false), 1.5), 0.0, 1.0, 0.0, 1.0); },
       FaceEvaluation::kOpenCascade},
      {"RevolutionOverAnOddAngularRange",
       [z_axis] { return MakeFace(new Geom_SurfaceOfRevolution(Meridian(), z_axis), -kPi / 2, 2 * kPi / 3, 0.0, 1.0); },
       FaceEvaluation::kNurbs},
      {"RevolvedCircularArc",
       [z_axis] {
         const Handle(Geom_Curve) arc = new Geom_TrimmedCurve(
             new Geom_Circle(gp_Ax2(gp_Pnt(20, 0, 0), gp_Dir(0, 1, 0)), 5.0), -1.0, 1.5);
         return MakeFace(new Geom_SurfaceOfRevolution(arc, z_axis), 0.3, 4.0, -1.0, 1.5);
       },
       FaceEvaluation::kNurbs},
      {"ExtrudedEllipse",
       [] {
         const Handle(Geom_Curve) ellipse =
             new Geom_TrimmedCurve(new Geom_Ellipse(gp_Ax2(), 14.0, 6.0), 0.3, 4.0);
         return MakeFace(new Geom_SurfaceOfLinearExtrusion(ellipse, gp_Dir(0, 0, 1)), 0.3, 4.0, -3.0, 7.0);
       },
       FaceEvaluation::kNurbs},
      {"ExtrudedBSplinePastItsCurve",
       [] {
         const Handle(Geom_SurfaceOfLinearExtrusion) extrusion =
             new Geom_SurfaceOfLinearExtrusion(Meridian(), gp_Dir(0, 1, 0));
         const TopoDS_Face face = MakeFace(extrusion, 0.0, 1.0, 0.0, 5.0);
         Handle(Geom_BSplineCurve)::DownCast(extrusion->BasisCurve())->Segment(0.1, 0.85);
         return face;
       },
       FaceEvaluation::kNurbs},
      {"RevolvedOffsetCurve",
       [z_axis] {
         const Handle(Geom_Curve) offset = new Geom_OffsetCurve(Meridian(), 1.5, gp_Dir(0, 1, 0));
         return MakeFace(new Geom_SurfaceOfRevolution(offset, z_axis), 0.0, 2.0, 0.0, 1.0);
       },
       FaceEvaluation::kOpenCascade},
      {"RevolvedHyperbola",
       [z_axis] {
         // Its rational conversion is parametrised otherwise than the hyperbola (no closed form).
         const Handle(Geom_Curve) branch = new Geom_TrimmedCurve(
             new Geom_Hyperbola(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 1, 0), gp_Dir(1, 0, 0)), 12.0, 8.0), -0.8, 0.9);
         return MakeFace(new Geom_SurfaceOfRevolution(branch, z_axis), 0.0, 2.5, -0.8, 0.9);
       },
       FaceEvaluation::kOpenCascade},
  };
}

class OcctFace : public ::testing::TestWithParam<FaceCase> {};

TEST_P(OcctFace, IsMeasurableAndExactAgainstOpenCascade) {
  const TopoDS_Face face = GetParam().make();
  CadModel model;
  CadReadSummary summary;
  ASSERT_TRUE(CadModelFromShape(face, CadReadOptions{}, &model, &summary).ok()) << summary.FullReport();
  ASSERT_EQ(model.faces.size(), 1u);
  const Face& f = model.faces[0];
  EXPECT_EQ(EvaluationOf(f), GetParam().expected) << summary.FullReport();
  EXPECT_EQ(summary.unsupported_faces, 0);
  EXPECT_EQ(summary.opencascade_faces, GetParam().expected == FaceEvaluation::kOpenCascade ? 1 : 0);
  if (f.occt_surface) {
    ASSERT_FALSE(summary.warnings.empty());
    EXPECT_THAT(summary.warnings[0], ::testing::HasSubstr("evaluated by OpenCASCADE"));
  }
  EXPECT_GE(ExpectKnownSignedDistances(face, model, 1, 9, 0.0), 300);
}

INSTANTIATE_TEST_SUITE_P(Kinds, OcctFace, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return std::string(info.param.name); });

// An offset cylinder is a cylinder: typed and with the primitive of the offset radius.
TEST(OcctFaceOffset, OffsetOfACylinderIsACylinderOfTheOffsetRadius) {
  const TopoDS_Face face =
      MakeFace(new Geom_OffsetSurface(new Geom_CylindricalSurface(gp_Ax3(), 8.0), 2.0), 0.0, kPi, 0.0, 10.0);
  Face f;
  UvMap map;
  std::vector<std::string> warnings;
  ConvertFace(face, 0.01, &f, &map, &warnings);
  EXPECT_EQ(f.type, SurfaceType::kCylinder);
  ASSERT_TRUE(f.primitive.has_value());
  EXPECT_NEAR(f.primitive->radius_mm, 10.0, 1e-12);
  EXPECT_TRUE(warnings.empty());
}

// OpenCASCADE's surfaces are evaluated from every TBB worker at once: the parallel batch gives
// the serial answers bit for bit.
TEST(OcctFaceThreads, ParallelProjectionOnOpenCascadeFacesEqualsSerial) {
  const TopoDS_Face face = MakeFace(new Geom_OffsetSurface(BumpyPatch(true), 1.5), 0.0, 1.0, 0.0, 1.0);
  CadModel model;
  CadReadSummary summary;
  ASSERT_TRUE(CadModelFromShape(face, CadReadOptions{}, &model, &summary).ok());
  ASSERT_TRUE(model.faces[0].occt_surface.has_value());
  Status status;
  const std::unique_ptr<CadProjector> projector = CadProjector::Build(model, ProjectionOptions{}, &status);
  ASSERT_TRUE(projector) << status.ToString();
  Rng& rng = testing::TestRng();
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 4000; ++i)
    points.emplace_back(rng.Uniform(-5.0, 35.0), rng.Uniform(-5.0, 35.0), rng.Uniform(-3.0, 9.0));
  std::vector<SurfaceProjection> batch;
  projector->ProjectBatch(points, std::numeric_limits<double>::infinity(), &batch);
  ASSERT_EQ(batch.size(), points.size());
  int exact = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    const SurfaceProjection serial = projector->Project(points[k]);
    ASSERT_EQ(batch[k].face_id, serial.face_id) << k;
    EXPECT_EQ(batch[k].uv, serial.uv) << k;
    EXPECT_EQ(batch[k].signed_distance_mm, serial.signed_distance_mm) << k;
    exact += serial.exact;
  }
  EXPECT_GT(exact, 3800);
}

// The faces of NIST CTC-02 (AP242 edition) whose pcurves reach past their B-spline's knots
// (by 6e-9 to 3e-7 of the range), once unsupported: exact now, to 1e-6 mm, on points of
// OpenCASCADE's surface away from the face's edges (so that no neighbour is nearer).
TEST(OcctFaceRealData, NistCtc02FacesPastTheirKnotsMeasureExactly) {
  const std::string path = testing::SharedPath("realdata/nist-pmi-ap242/nist_ctc_02_asme1_ap242-e2.stp");
  if (path.empty()) GTEST_SKIP() << "no ../shared/realdata/nist-pmi-ap242";
  CadModel model;
  CadReadSummary summary;
  ASSERT_TRUE(ReadOcctFile(path, OcctFormat::kStep, CadReadOptions{}, &model, &summary).ok());
  EXPECT_EQ(summary.unsupported_faces, 0) << summary.FullReport();
  STEPControl_Reader reader;
  ASSERT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
  reader.TransferRoots();
  std::vector<TopoDS_Face> faces;
  for (TopExp_Explorer ex(reader.OneShape(), TopAbs_FACE); ex.More(); ex.Next()) faces.push_back(TopoDS::Face(ex.Current()));
  ASSERT_EQ(faces.size(), model.faces.size());
  for (const int id : {479, 480, 481, 482, 516, 517, 519, 529, 530, 540, 547, 550}) {
    SCOPED_TRACE("face " + std::to_string(id));
    EXPECT_EQ(EvaluationOf(model.face(id)), FaceEvaluation::kNurbs);
    // 1 mm from any edge: ten times the largest offset.
    EXPECT_GE(ExpectKnownSignedDistances(faces[static_cast<size_t>(id - 1)], model, id, 7, 1.0), 8);
  }
}

}  // namespace
}  // namespace cadinspect
