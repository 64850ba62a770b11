// make_demo_part: builds the CADInspect demo part with OpenCASCADE and writes it as IGES (and
// as STEP AP214 when a second file is named: the seed of the STEP fuzz target).
//
//   make_demo_part OUT.igs [OUT.stp]
//
// The part (mm): an 80 x 60 x 20 block (x in [-40, 40], y in [-30, 30], z in [0, 20]) with its
// four vertical edges filleted (R 6), a cylindrical boss (R 8, top at z = 30) at (-20, 12), a
// raised pad x in [5, 32], y in [-2, 22] whose top is a free-form bicubic B-spline (a smooth
// dome between z = 22.5 and 24), and a through hole (R 5) at (20, -15) with a 1 mm chamfer at
// its top: planes, cylinders, a cone and a B-spline face. Written in IGES BRep mode (MSBO 186
// / face 510, IGES 5.3), unit mm, with a fixed header date so that the file is reproducible.
// After writing, the file is read back and its faces are listed on stdout in reader order
// (TopExp_Explorer order: the CadModel face ids), which defects_*.yaml refer to.

#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepFilletAPI_MakeChamfer.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeHalfSpace.hxx>
#include <BRepAdaptor_Curve.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_PointsToBSplineSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Writer.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <StepData_StepModel.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/atomic_file.h"
#include "common/memory_tuning.h"

namespace {

// The pad's free-form top: z(x, y) sampled on a 9 x 9 grid larger than the pad and
// interpolated by a C2 bicubic B-spline (GeomAPI_PointsToBSplineSurface, S(u, v) = (u, v, z)).
TopoDS_Face PadTopSurface() {
  constexpr int kN = 9;
  const double x0 = 0.0, dx = 37.0 / (kN - 1), y0 = -7.0, dy = 34.0 / (kN - 1);
  TColStd_Array2OfReal z(1, kN, 1, kN);
  for (int i = 1; i <= kN; ++i) {
    for (int j = 1; j <= kN; ++j) {
      const double x = x0 + (i - 1) * dx - 18.5, y = y0 + (j - 1) * dy - 10.0;
      z(i, j) = 22.5 + 1.5 * std::exp(-(x * x + y * y) / 150.0);
    }
  }
  GeomAPI_PointsToBSplineSurface fit(z, x0, dx, y0, dy, 3, 3, GeomAbs_C2, 1e-6);
  return BRepBuilderAPI_MakeFace(fit.Surface(), 1e-7).Face();
}

TopoDS_Shape BuildPart() {
  TopoDS_Shape block = BRepPrimAPI_MakeBox(gp_Pnt(-40, -30, 0), 80, 60, 20).Shape();
  BRepFilletAPI_MakeFillet fillet(block);
  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(block, TopAbs_EDGE, edges);
  for (int i = 1; i <= edges.Extent(); ++i) {
    const TopoDS_Edge& e = TopoDS::Edge(edges(i));
    BRepAdaptor_Curve c(e);
    if (c.GetType() == GeomAbs_Line && std::abs(c.Line().Direction().Z()) > 0.999) fillet.Add(6.0, e);
  }
  TopoDS_Shape part = fillet.Shape();

  const TopoDS_Shape boss = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(-20, 12, 15), gp::DZ()), 8.0, 15.0).Shape();
  part = BRepAlgoAPI_Fuse(part, boss).Shape();

  const TopoDS_Solid below = BRepPrimAPI_MakeHalfSpace(PadTopSurface(), gp_Pnt(18.5, 10.0, 0.0)).Solid();
  const TopoDS_Shape pad_box = BRepPrimAPI_MakeBox(gp_Pnt(5, -2, 15), 27, 24, 15).Shape();
  const TopoDS_Shape pad = BRepAlgoAPI_Common(pad_box, below).Shape();
  part = BRepAlgoAPI_Fuse(part, pad).Shape();

  const TopoDS_Shape hole = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(20, -15, -1), gp::DZ()), 5.0, 22.0).Shape();
  part = BRepAlgoAPI_Cut(part, hole).Shape();

  // Chamfer the hole's top rim: the circular edge of radius 5 at z = 20.
  BRepFilletAPI_MakeChamfer chamfer(part);
  TopTools_IndexedMapOfShape part_edges;
  TopExp::MapShapes(part, TopAbs_EDGE, part_edges);
  for (int i = 1; i <= part_edges.Extent(); ++i) {
    const TopoDS_Edge& e = TopoDS::Edge(part_edges(i));
    BRepAdaptor_Curve c(e);
    if (c.GetType() == GeomAbs_Circle && std::abs(c.Circle().Radius() - 5.0) < 1e-6 &&
        std::abs(c.Circle().Location().Z() - 20.0) < 1e-6) {
      chamfer.Add(1.0, e);
    }
  }
  part = chamfer.Shape();

  ShapeUpgrade_UnifySameDomain unify(part, true, true, true);
  unify.Build();
  return unify.Shape();
}

const char* TypeName(GeomAbs_SurfaceType t) {
  switch (t) {
    case GeomAbs_Plane: return "plane";
    case GeomAbs_Cylinder: return "cylinder";
    case GeomAbs_Cone: return "cone";
    case GeomAbs_Sphere: return "sphere";
    case GeomAbs_Torus: return "torus";
    case GeomAbs_BSplineSurface: return "bspline";
    case GeomAbs_BezierSurface: return "bezier";
    default: return "other";
  }
}

void ListFaces(const TopoDS_Shape& shape) {
  int id = 0;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face& f = TopoDS::Face(ex.Current());
    GProp_GProps props;
    BRepGProp::SurfaceProperties(f, props);
    const gp_Pnt c = props.CentreOfMass();
    std::printf("face %2d  %-9s area %8.2f mm2  centroid (%7.2f, %7.2f, %6.2f)\n", ++id,
                TypeName(BRepAdaptor_Surface(f).GetType()), props.Mass(), c.X(), c.Y(), c.Z());
  }
}

// Moves the temporary a writer filled (written: its result) onto out; 0 or an exit code.
int Commit(bool written, const std::string& temp, const std::string& out) {
  if (!written) {
    std::fprintf(stderr, "make_demo_part: %s: cannot write\n", temp.c_str());
    std::remove(temp.c_str());
    return 3;
  }
  const cadinspect::Status st = cadinspect::CommitTemporary(temp, out);
  if (!st.ok()) {
    std::fprintf(stderr, "make_demo_part: %s\n", st.message().c_str());
    return 3;
  }
  return 0;
}

// The part as STEP AP214 with a fixed header date, so that the file is reproducible.
int WriteStep(const TopoDS_Shape& part, const std::string& out) {
  STEPControl_Writer writer;
  Interface_Static::SetCVal("write.step.unit", "MM");
  if (writer.Transfer(part, STEPControl_AsIs) != IFSelect_RetDone) {
    std::fprintf(stderr, "make_demo_part: the STEP writer refused the shape\n");
    return 4;
  }
  APIHeaderSection_MakeHeader header(writer.Model());
  header.SetTimeStamp(new TCollection_HAsciiString("2026-01-01T00:00:00"));
  header.SetName(new TCollection_HAsciiString("demo_part"));
  header.SetAuthorValue(1, new TCollection_HAsciiString("CADInspect make_demo_part"));
  const std::string temp = cadinspect::TemporaryNameFor(out);
  return Commit(writer.Write(temp.c_str()) == IFSelect_RetDone, temp, out);
}

int Run(const std::string& out, const std::string& step_out) {
  const TopoDS_Shape part = BuildPart();
  if (!step_out.empty()) {
    if (const int code = WriteStep(part, step_out); code != 0) return code;
  }
  IGESControl_Controller::Init();
  Interface_Static::SetCVal("write.iges.unit", "MM");
  Interface_Static::SetIVal("write.iges.brep.mode", 1);
  IGESControl_Writer writer("MM", 1);
  if (!writer.AddShape(part)) {
    std::fprintf(stderr, "make_demo_part: the IGES writer refused the shape\n");
    return 4;
  }
  writer.ComputeModel();
  IGESData_GlobalSection header = writer.Model()->GlobalSection();
  header.SetDate(new TCollection_HAsciiString("20260101.000000"));
  header.SetLastChangeDate(new TCollection_HAsciiString("20260101.000000"));
  header.SetAuthorName(new TCollection_HAsciiString("CADInspect make_demo_part"));
  writer.Model()->SetGlobalSection(header);
  const std::string temp = cadinspect::TemporaryNameFor(out);
  if (const int code = Commit(writer.Write(temp.c_str()), temp, out); code != 0) return code;
  IGESControl_Reader reader;
  if (reader.ReadFile(out.c_str()) != IFSelect_RetDone || reader.TransferRoots() == 0) {
    std::fprintf(stderr, "make_demo_part: %s: cannot read back\n", out.c_str());
    return 4;
  }
  std::printf("%s: faces in reader order\n", out.c_str());
  ListFaces(reader.OneShape());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cadinspect::TuneProcessMemory();
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: make_demo_part OUT.igs [OUT.stp]\n");
    return 2;
  }
  try {
    return Run(argv[1], argc == 3 ? argv[2] : "");
  } catch (const Standard_Failure& e) {
    std::fprintf(stderr, "make_demo_part: OpenCASCADE failure: %s\n", e.GetMessageString());
    return 4;
  }
}
