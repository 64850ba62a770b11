#include "tests/cad/occt_test_shapes.h"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Writer.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <gp_Ax2.hxx>

#include "cad/occt_reader.h"
#include "tests/testing/testing.h"

namespace cadinspect::testing {

TopoDS_Shape BoxWithHole() {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(kBoxX, kBoxY, kBoxZ).Shape();
  const gp_Ax2 axis(gp_Pnt(kBoxX / 2, kBoxY / 2, -1.0), gp_Dir(0, 0, 1));
  const TopoDS_Shape hole = BRepPrimAPI_MakeCylinder(axis, kHoleRadius, kBoxZ + 2.0).Shape();
  return BRepAlgoAPI_Cut(box, hole).Shape();
}

TopoDS_Shape BoxWithBoss() {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(kBoxX, kBoxY, kBoxZ).Shape();
  const gp_Ax2 axis(gp_Pnt(kBoxX / 2, kBoxY / 2, kBoxZ), gp_Dir(0, 0, 1));
  const TopoDS_Shape boss = BRepPrimAPI_MakeCylinder(axis, kHoleRadius, kBossHeight).Shape();
  ShapeUpgrade_UnifySameDomain unify(BRepAlgoAPI_Fuse(box, boss).Shape());
  unify.Build();
  return unify.Shape();
}

TopoDS_Shape Sphere(double radius_mm, const Eigen::Vector3d& centre) {
  return BRepPrimAPI_MakeSphere(gp_Pnt(centre.x(), centre.y(), centre.z()), radius_mm).Shape();
}

TopoDS_Shape Torus(double major_mm, double minor_mm) {
  return BRepPrimAPI_MakeTorus(major_mm, minor_mm).Shape();
}

TopoDS_Shape Cone(double r1_mm, double r2_mm, double h_mm) {
  return BRepPrimAPI_MakeCone(r1_mm, r2_mm, h_mm).Shape();
}

TopoDS_Shape OffsetBSplineFace(double offset_mm) {
  TColgp_Array2OfPnt poles(1, 3, 1, 3);
  for (int i = 1; i <= 3; ++i)
    for (int j = 1; j <= 3; ++j)
      poles(i, j) = gp_Pnt(10.0 * i, 10.0 * j, (i == 2 && j == 2) ? 6.0 : 0.0);
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = 0.0, knots(2) = 1.0;
  TColStd_Array1OfInteger mults(1, 2);
  mults(1) = mults(2) = 3;
  const Handle(Geom_BSplineSurface) base = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 2, 2);
  return BRepBuilderAPI_MakeFace(new Geom_OffsetSurface(base, offset_mm), 0.0, 1.0, 0.0, 1.0, 1e-7).Shape();
}

CadModel ModelOf(const TopoDS_Shape& shape) {
  CadModel model;
  model.format = "shape";
  CadReadSummary summary;
  const Status status = CadModelFromShape(shape, CadReadOptions{}, &model, &summary);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return model;
}

bool WriteIges(const TopoDS_Shape& shape, const std::string& path, const char* unit) {
  IGESControl_Controller::Init();
  IGESControl_Writer writer(unit, /*modecr=*/1);  // 1: BRep entities (186/510/508)
  if (!writer.AddShape(shape)) return false;
  writer.ComputeModel();
  return writer.Write(path.c_str());
}

bool WriteStep(const TopoDS_Shape& shape, const std::string& path) {
  STEPControl_Writer writer;
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone) return false;
  return writer.Write(path.c_str()) == IFSelect_RetDone;
}

double SignedVolume(const Mesh& mesh) {
  double six_v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return six_v / 6.0;
}

}  // namespace cadinspect::testing
