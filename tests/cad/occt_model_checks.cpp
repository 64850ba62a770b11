#include "tests/cad/occt_model_checks.h"

#include <BRepClass3d_SolidClassifier.hxx>
#include <IGESControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>

#include <map>
#include <utility>
#include <vector>

#include "cad/cad_reader.h"
#include "tests/testing/testing.h"

namespace cadinspect::testing {
namespace {

// Where a face's outward normal points at the centroid (in uv) of its largest triangle: a
// point of the trimmed face away from its edges. Returns false for faces without surface.
bool InteriorPointAndNormal(const CadModel& model, int face_id, Eigen::Vector3d* p,
                            Eigen::Vector3d* n) {
  const Face& face = model.face(face_id);
  if (!face.surface) return false;
  int best = -1;
  double best_area = 0.0;
  for (size_t t = 0; t < model.mesh.triangles.size(); ++t) {
    if (model.mesh.triangle_face_id[t] != face_id) continue;
    const double a = model.mesh.TriangleArea(t);
    if (a > best_area) best_area = a, best = static_cast<int>(t);
  }
  if (best < 0) return false;
  const Eigen::Vector3i& tri = model.mesh.triangles[static_cast<size_t>(best)];
  const Eigen::Vector2d uv = (model.mesh.vertex_uv[tri[0]] + model.mesh.vertex_uv[tri[1]] +
                              model.mesh.vertex_uv[tri[2]]) / 3.0;
  const SurfaceDerivatives d = face.surface->Derivatives(uv.x(), uv.y(), 1);
  *p = d.p;
  *n = face.OutwardSign() * d.su.cross(d.sv).normalized();
  return true;
}

}  // namespace

void ExpectNormalsPointOutOfTheSolid(const TopoDS_Shape& solid, const CadModel& model) {
  constexpr double kStepMm = 1e-3;
  BRepClass3d_SolidClassifier classifier(solid);
  TopTools_IndexedMapOfShape solid_faces;
  for (TopExp_Explorer ex(solid, TopAbs_SOLID); ex.More(); ex.Next()) TopExp::MapShapes(ex.Current(), TopAbs_FACE, solid_faces);
  std::vector<bool> in_solid;
  for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) in_solid.push_back(solid_faces.Contains(ex.Current()));
  ASSERT_EQ(in_solid.size(), model.faces.size());
  for (const Face& face : model.faces) {
    if (!in_solid[static_cast<size_t>(face.id - 1)]) continue;
    Eigen::Vector3d p, n;
    if (!InteriorPointAndNormal(model, face.id, &p, &n)) continue;
    const Eigen::Vector3d out = p + kStepMm * n, in = p - kStepMm * n;
    classifier.Perform(gp_Pnt(out.x(), out.y(), out.z()), 1e-7);
    EXPECT_EQ(classifier.State(), TopAbs_OUT) << "face " << face.id << " " << ToString(face.type);
    classifier.Perform(gp_Pnt(in.x(), in.y(), in.z()), 1e-7);
    EXPECT_EQ(classifier.State(), TopAbs_IN) << "face " << face.id << " " << ToString(face.type);
  }
}

void ExpectVerticesOnExactSurface(const CadModel& model, double size_mm, bool exact_edges) {
  const Mesh& mesh = model.mesh;
  // Boundary vertices: endpoints of edges used by one triangle of the face.
  std::map<std::pair<int, int>, int> edge_use;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int c = 0; c < 3; ++c)
      ++edge_use[std::minmax(t[c], t[(c + 1) % 3])];
  std::vector<bool> boundary(mesh.vertices.size(), false);
  for (const auto& [edge, uses] : edge_use)
    if (uses == 1) boundary[edge.first] = boundary[edge.second] = true;
  double worst = 0.0;
  int checked = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Face& face = model.face(mesh.triangle_face_id[t]);
    if (!face.has_exact_surface()) continue;
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.triangles[t][c];
      if (boundary[v] && !exact_edges) continue;
      const Eigen::Vector2d& uv = mesh.vertex_uv[v];
      worst = std::max(worst, (face.SurfaceDerivativesAt(uv.x(), uv.y(), 0).p - mesh.vertices[v]).norm());
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_LE(worst, 1e-9 * size_mm);
}

void CheckRealModel(const RealModel& m) {
  const std::string path = SharedPath(m.path);
  if (path.empty()) GTEST_SKIP() << "no ../shared/" << m.path;
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadOcctFile(path, m.format, CadReadOptions{}, &model, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(model.faces.size(), m.faces);
  EXPECT_EQ(summary.unsupported_faces, 0) << summary.FullReport();
  for (const Face& f : model.faces) {
    EXPECT_EQ(EvaluationOf(f), FaceEvaluation::kNurbs) << "face " << f.id << ": " << f.unsupported_reason;
    EXPECT_GT(f.source_id, 0) << "face " << f.id;
    EXPECT_GT(f.area_mm2, 0.0) << "face " << f.id;
  }
  const double size = model.BoundingBox().diagonal().norm();
  ExpectVerticesOnExactSurface(model, size);
  if (!m.solid) return;
  TopoDS_Shape shape;
  if (m.format == OcctFormat::kStep) {
    STEPControl_Reader reader;
    ASSERT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
    reader.TransferRoots();
    shape = reader.OneShape();
  } else {
    IGESControl_Reader reader;
    ASSERT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
    reader.TransferRoots();
    shape = reader.OneShape();
  }
  ExpectNormalsPointOutOfTheSolid(shape, model);
}

std::string RealModelName(const RealModel& m) {
  const std::string p = m.path;
  for (const auto& [part, name] : std::vector<std::pair<std::string, std::string>>{
           {"deflector", "Deflector"}, {"blade", "Blade"}, {"ctc_02_asme1_rc", "NistCtc02"},
           {"linkrods", "Linkrods"}, {"ctc_01_asme1_ap242", "NistCtc01Ap242"},
           {"ctc_02_asme1_ap242", "NistCtc02Ap242"}, {"ftc_06", "NistFtc06Ap242"},
           {"ftc_10", "NistFtc10Ap242"}})
    if (p.find(part) != std::string::npos) return name;
  return std::string("Unknown");
}

}  // namespace cadinspect::testing
