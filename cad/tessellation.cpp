#include "cad/tessellation.h"

#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <Bnd_Box.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Poly_Triangulation.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/logging.h"

namespace cadinspect {

double EffectiveChordTolerance(double requested_mm, const Eigen::AlignedBox3d& bbox) {
  if (requested_mm > 0.0) return requested_mm;
  const double diagonal = bbox.isEmpty() ? 0.0 : bbox.diagonal().norm();
  return std::max(kMinChordToleranceMm, kRelativeChordTolerance * diagonal);
}

bool TessellationOptions::Check(std::string* error) const {
  std::ostringstream m;
  if (!std::isfinite(chord_tolerance_mm)) {
    m << "TessellationOptions::chord_tolerance_mm = " << chord_tolerance_mm << ", must be finite";
  } else if (!(angular_tolerance_deg > 0.0 && angular_tolerance_deg <= 90.0)) {
    m << "TessellationOptions::angular_tolerance_deg = " << angular_tolerance_deg
      << ", must be in (0, 90]";
  }
  if (m.str().empty()) return true;
  if (error) *error = m.str();
  return false;
}

const char* ToString(TessellationSummary::Termination termination) {
  switch (termination) {
    case TessellationSummary::Termination::kNotRun: return "not_run";
    case TessellationSummary::Termination::kSuccess: return "success";
    case TessellationSummary::Termination::kPartial: return "partial";
    case TessellationSummary::Termination::kFailed: return "failed";
  }
  return "not_run";
}

bool FromString(const std::string& text, TessellationSummary::Termination* termination) {
  for (auto t : {TessellationSummary::Termination::kNotRun, TessellationSummary::Termination::kSuccess,
                 TessellationSummary::Termination::kPartial, TessellationSummary::Termination::kFailed}) {
    if (text == ToString(t)) {
      *termination = t;
      return true;
    }
  }
  return false;
}

std::string TessellationSummary::BriefReport() const {
  std::ostringstream s;
  s << "tessellation " << ToString(termination) << ": " << num_triangles << " triangles on "
    << num_faces << " faces, chord " << chord_tolerance_mm << " mm, " << seconds << " s";
  if (!faces_without_triangles.empty())
    s << ", " << faces_without_triangles.size() << " faces without triangles";
  return s.str();
}

std::string TessellationSummary::FullReport() const {
  std::ostringstream s;
  s << "termination: " << ToString(termination) << "\n"
    << "message: " << message << "\n"
    << "chord_tolerance_mm: " << chord_tolerance_mm << "\n"
    << "faces: " << num_faces << "\n"
    << "triangles: " << num_triangles << "\n"
    << "vertices: " << num_vertices << "\n"
    << "faces_without_triangles:";
  for (int id : faces_without_triangles) s << " " << id;
  s << "\nseconds: " << seconds << "\n";
  return s.str();
}

namespace {

// Appends one face's triangulation to mesh with the given face id.
void AppendFace(const TopoDS_Face& face, int face_id, Mesh* mesh) {
  TopLoc_Location location;
  const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
  if (tri.IsNull() || tri->NbTriangles() == 0) return;
  const gp_Trsf transform = location.Transformation();
  const bool identity = location.IsIdentity();
  const int base = static_cast<int>(mesh->vertices.size());
  const bool has_uv = tri->HasUVNodes();
  for (int i = 1; i <= tri->NbNodes(); ++i) {
    gp_Pnt p = tri->Node(i);
    if (!identity) p.Transform(transform);
    mesh->vertices.emplace_back(p.X(), p.Y(), p.Z());
    const gp_Pnt2d uv = has_uv ? tri->UVNode(i) : gp_Pnt2d(0.0, 0.0);
    mesh->vertex_uv.emplace_back(uv.X(), uv.Y());
  }
  const bool reversed = face.Orientation() == TopAbs_REVERSED;
  for (int t = 1; t <= tri->NbTriangles(); ++t) {
    int n1 = 0, n2 = 0, n3 = 0;
    tri->Triangle(t).Get(n1, n2, n3);
    if (reversed) std::swap(n2, n3);
    mesh->triangles.emplace_back(base + n1 - 1, base + n2 - 1, base + n3 - 1);
    mesh->triangle_face_id.push_back(face_id);
  }
}

}  // namespace

Status TessellateShape(const TopoDS_Shape& shape, const TessellationOptions& options, Mesh* mesh,
                       TessellationSummary* summary) {
  TessellationSummary local;
  TessellationSummary& s = summary ? *summary : local;
  s = TessellationSummary{};
  std::string error;
  if (!options.Check(&error)) {
    s.termination = TessellationSummary::Termination::kFailed;
    s.message = error;
    return Status::InvalidArgument(error);
  }
  *mesh = Mesh{};
  const auto start = std::chrono::steady_clock::now();
  try {
    BRepTools::Clean(shape);
    // The rule needs the part's size; the mesh does not exist yet, so use the shape's box.
    Bnd_Box box;
    BRepBndLib::Add(shape, box, /*useTriangulation=*/false);
    Eigen::AlignedBox3d bbox;
    if (!box.IsVoid()) {
      double x0, y0, z0, x1, y1, z1;
      box.Get(x0, y0, z0, x1, y1, z1);
      bbox = Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
    }
    s.chord_tolerance_mm = EffectiveChordTolerance(options.chord_tolerance_mm, bbox);
    const double angle_rad = options.angular_tolerance_deg * std::numbers::pi / 180.0;
    BRepMesh_IncrementalMesh mesher(shape, s.chord_tolerance_mm, /*isRelative=*/false, angle_rad,
                                    options.parallel);
    int face_id = 0;
    for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
      ++face_id;
      const size_t before = mesh->triangles.size();
      AppendFace(TopoDS::Face(ex.Current()), face_id, mesh);
      if (mesh->triangles.size() == before) s.faces_without_triangles.push_back(face_id);
    }
    s.num_faces = face_id;
  } catch (const Standard_Failure& e) {
    s.termination = TessellationSummary::Termination::kFailed;
    s.message = std::string("OpenCASCADE meshing failed: ") + e.GetMessageString();
    *mesh = Mesh{};
    return Status::InvalidInput(s.message);
  }
  s.num_triangles = mesh->triangles.size();
  s.num_vertices = mesh->vertices.size();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (s.num_triangles == 0) {
    s.termination = TessellationSummary::Termination::kFailed;
    s.message = "no face could be meshed";
    return Status::InvalidInput(s.message);
  }
  s.termination = s.faces_without_triangles.empty() ? TessellationSummary::Termination::kSuccess
                                                    : TessellationSummary::Termination::kPartial;
  s.message = s.faces_without_triangles.empty()
                  ? "every face meshed"
                  : std::to_string(s.faces_without_triangles.size()) + " faces got no triangles";
  CI_LOG(kDebug) << s.BriefReport();
  return Status::Ok();
}

}  // namespace cadinspect
