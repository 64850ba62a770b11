#include "cad/mesh_faces.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "cad/primitive_fit.h"
#include "common/logging.h"

namespace cadinspect {

bool MeshFacesOptions::Check(std::string* error) const {
  std::ostringstream m;
  if (!(feature_angle_deg > 0.0 && feature_angle_deg < 180.0)) {
    m << "MeshFacesOptions::feature_angle_deg = " << feature_angle_deg << ", must be in (0, 180)";
  } else if (!std::isfinite(weld_tolerance_mm)) {
    m << "MeshFacesOptions::weld_tolerance_mm = " << weld_tolerance_mm << ", must be finite";
  } else if (!std::isfinite(fit_tolerance_mm)) {
    m << "MeshFacesOptions::fit_tolerance_mm = " << fit_tolerance_mm << ", must be finite";
  }
  if (m.str().empty()) return true;
  if (error) *error = m.str();
  return false;
}

const char* ToString(MeshFacesSummary::Termination termination) {
  switch (termination) {
    case MeshFacesSummary::Termination::kNotRun: return "not_run";
    case MeshFacesSummary::Termination::kSuccess: return "success";
    case MeshFacesSummary::Termination::kFailed: return "failed";
  }
  return "not_run";
}

bool FromString(const std::string& text, MeshFacesSummary::Termination* termination) {
  for (auto t : {MeshFacesSummary::Termination::kNotRun, MeshFacesSummary::Termination::kSuccess,
                 MeshFacesSummary::Termination::kFailed}) {
    if (text == ToString(t)) {
      *termination = t;
      return true;
    }
  }
  return false;
}

std::string MeshFacesSummary::BriefReport() const {
  std::ostringstream s;
  s << num_faces << " faces by region growing (" << planes << " planes, " << cylinders
    << " cylinders, " << spheres << " spheres, " << cones << " cones, " << freeform
    << " free-form)";
  if (non_manifold_edges > 0) s << ", " << non_manifold_edges << " non-manifold edges";
  return s.str();
}

std::string MeshFacesSummary::FullReport() const {
  std::ostringstream s;
  s << "termination: " << ToString(termination) << "\n"
    << "message: " << message << "\n"
    << "input_vertices: " << input_vertices << "\n"
    << "welded_vertices: " << welded_vertices << "\n"
    << "degenerate_triangles: " << degenerate_triangles << "\n"
    << "boundary_edges: " << boundary_edges << "\n"
    << "non_manifold_edges: " << non_manifold_edges << "\n"
    << "faces: " << num_faces << " (planes " << planes << ", cylinders " << cylinders
    << ", spheres " << spheres << ", cones " << cones << ", free-form " << freeform << ")\n"
    << "weld_tolerance_mm: " << weld_tolerance_mm << "\n"
    << "fit_tolerance_mm: " << fit_tolerance_mm << "\n"
    << "seconds: " << seconds << "\n";
  for (const std::string& w : warnings) s << "warning: " << w << "\n";
  return s.str();
}

namespace {

// Merges vertices closer than tolerance (uniform hash grid, first vertex wins); returns the
// new index of every input vertex and replaces vertices by the representatives.
std::vector<int> WeldVertices(double tolerance, std::vector<Eigen::Vector3d>* vertices) {
  struct KeyHash {
    size_t operator()(const std::array<int64_t, 3>& k) const {
      return static_cast<size_t>(k[0] * 73856093 ^ k[1] * 19349663 ^ k[2] * 83492791);
    }
  };
  const double cell = std::max(tolerance, 1e-300);
  std::unordered_map<std::array<int64_t, 3>, std::vector<int>, KeyHash> grid;
  std::vector<Eigen::Vector3d> kept;
  std::vector<int> remap(vertices->size());
  for (size_t i = 0; i < vertices->size(); ++i) {
    const Eigen::Vector3d& p = (*vertices)[i];
    const std::array<int64_t, 3> key = {static_cast<int64_t>(std::floor(p.x() / cell)),
                                        static_cast<int64_t>(std::floor(p.y() / cell)),
                                        static_cast<int64_t>(std::floor(p.z() / cell))};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == grid.end()) continue;
          for (int k : it->second)
            if ((kept[static_cast<size_t>(k)] - p).norm() <= tolerance) {
              found = k;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(kept.size());
      kept.push_back(p);
      grid[key].push_back(found);
    }
    remap[i] = found;
  }
  *vertices = std::move(kept);
  return remap;
}

// Classifies one region and fills face.type / face.primitive.
void Classify(const std::vector<Eigen::Vector3d>& points,
              const std::vector<Eigen::Vector3d>& normals, const Eigen::Vector3d& mean_normal,
              double fit_tolerance_mm, double feature_angle_rad, Face* face) {
  const PlaneFit plane = FitPlane(points, nullptr, &mean_normal);
  if (plane.ok() && plane.rms_mm <= fit_tolerance_mm) {
    face->type = SurfaceType::kPlane;
    face->primitive = ToPrimitive(plane);
    return;
  }
  const double sin_feature = std::sin(std::min(feature_angle_rad, std::numbers::pi / 2));
  if (points.size() >= 6) {
    const Eigen::Vector3d axis = AxisFromNormals(normals);
    const CylinderFit cylinder = FitCylinder(points, nullptr, &axis);
    // A cylinder's facet normals are perpendicular to its axis (up to the facet tilt).
    const bool normals_agree = std::all_of(normals.begin(), normals.end(), [&](const auto& n) {
      return std::abs(n.dot(cylinder.axis)) <= sin_feature;
    });
    if (cylinder.ok() && cylinder.rms_mm <= fit_tolerance_mm && normals_agree) {
      face->type = SurfaceType::kCylinder;
      face->primitive = ToPrimitive(cylinder);
      return;
    }
    const SphereFit sphere = FitSphere(points);
    if (sphere.ok() && sphere.rms_mm <= fit_tolerance_mm) {
      face->type = SurfaceType::kSphere;
      face->primitive = ToPrimitive(sphere);
      return;
    }
    const ConeFit cone = FitCone(points, nullptr, &axis);
    if (cone.ok() && cone.rms_mm <= fit_tolerance_mm) {
      face->type = SurfaceType::kCone;
      face->primitive = ToPrimitive(cone);
      return;
    }
  }
  face->type = SurfaceType::kFreeform;
}

}  // namespace

Status MeshToCadModel(Mesh mesh, const MeshFacesOptions& options, CadModel* model,
                      MeshFacesSummary* summary) {
  MeshFacesSummary local;
  MeshFacesSummary& s = summary ? *summary : local;
  s = MeshFacesSummary{};
  const auto start = std::chrono::steady_clock::now();
  auto fail = [&](Status status) {
    s.termination = MeshFacesSummary::Termination::kFailed;
    s.message = status.message();
    return status;
  };
  std::string error;
  if (!options.Check(&error)) return fail(Status::InvalidArgument(error));
  *model = CadModel{};
  s.input_vertices = mesh.vertices.size();
  const Eigen::AlignedBox3d box = mesh.BoundingBox();
  const double diagonal = box.isEmpty() ? 0.0 : box.diagonal().norm();
  s.weld_tolerance_mm = options.weld_tolerance_mm > 0.0 ? options.weld_tolerance_mm : 1e-6 * diagonal;
  s.fit_tolerance_mm = options.fit_tolerance_mm > 0.0 ? options.fit_tolerance_mm : 1e-4 * diagonal;

  // Weld, then drop triangles that collapsed or have no area.
  const std::vector<int> remap = WeldVertices(s.weld_tolerance_mm, &mesh.vertices);
  s.welded_vertices = mesh.vertices.size();
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3i w(remap[t[0]], remap[t[1]], remap[t[2]]);
    const Eigen::Vector3d& a = mesh.vertices[w[0]];
    const double area2 = (mesh.vertices[w[1]] - a).cross(mesh.vertices[w[2]] - a).norm();
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2] || !(area2 > 0.0)) {
      ++s.degenerate_triangles;
      continue;
    }
    triangles.push_back(w);
  }
  mesh.triangles = std::move(triangles);
  mesh.triangle_face_id.clear();
  mesh.vertex_uv.clear();
  const size_t num_t = mesh.triangles.size();
  if (num_t == 0) return fail(Status::InvalidInput("the mesh has no triangle of positive area"));
  if (s.degenerate_triangles > 0)
    s.warnings.push_back(std::to_string(s.degenerate_triangles) +
                         " degenerate (zero-area) triangles dropped");

  // Edges: (low vertex, high vertex, triangle), sorted so that a shared edge is contiguous.
  std::vector<std::array<int, 3>> edges;
  edges.reserve(3 * num_t);
  for (size_t t = 0; t < num_t; ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.triangles[t][c], b = mesh.triangles[t][(c + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(t)});
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<int>> neighbours(num_t);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
    if (j - i == 1) ++s.boundary_edges;
    else if (j - i > 2) ++s.non_manifold_edges;
    else {
      neighbours[edges[i][2]].push_back(edges[i + 1][2]);
      neighbours[edges[i + 1][2]].push_back(edges[i][2]);
    }
    i = j;
  }
  if (s.non_manifold_edges > 0)
    s.warnings.push_back("non-manifold mesh: " + std::to_string(s.non_manifold_edges) +
                         " edges shared by more than two triangles (faces end there)");

  // Region growing over manifold edges whose dihedral angle is below the feature angle.
  std::vector<Eigen::Vector3d> normals(num_t);
  for (size_t t = 0; t < num_t; ++t) normals[t] = mesh.TriangleNormal(t);
  const double feature_rad = options.feature_angle_deg * std::numbers::pi / 180.0;
  const double cos_feature = std::cos(feature_rad);
  mesh.triangle_face_id.assign(num_t, 0);
  std::vector<std::vector<int>> regions;
  for (size_t seed = 0; seed < num_t; ++seed) {
    if (mesh.triangle_face_id[seed] != 0) continue;
    const int id = static_cast<int>(regions.size()) + 1;
    regions.push_back({static_cast<int>(seed)});
    mesh.triangle_face_id[seed] = id;
    for (size_t q = 0; q < regions.back().size(); ++q) {
      const int t = regions.back()[q];
      for (int n : neighbours[t]) {
        if (mesh.triangle_face_id[n] != 0 || normals[t].dot(normals[n]) < cos_feature) continue;
        mesh.triangle_face_id[n] = id;
        regions.back().push_back(n);
      }
    }
  }

  // One face per region.
  std::vector<int> stamp(mesh.vertices.size(), 0);
  for (size_t r = 0; r < regions.size(); ++r) {
    Face face;
    face.id = static_cast<int>(r) + 1;
    std::vector<Eigen::Vector3d> points, region_normals;
    Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero();
    for (int t : regions[r]) {
      const double area = mesh.TriangleArea(static_cast<size_t>(t));
      face.area_mm2 += area;
      mean_normal += area * normals[t];
      region_normals.push_back(normals[t]);
      for (int c = 0; c < 3; ++c) {
        const int v = mesh.triangles[t][c];
        if (stamp[v] == face.id) continue;
        stamp[v] = face.id;
        points.push_back(mesh.vertices[v]);
        face.bbox.extend(mesh.vertices[v]);
      }
    }
    Classify(points, region_normals, mean_normal.normalized(), s.fit_tolerance_mm, feature_rad,
             &face);
    switch (face.type) {
      case SurfaceType::kPlane: ++s.planes; break;
      case SurfaceType::kCylinder: ++s.cylinders; break;
      case SurfaceType::kSphere: ++s.spheres; break;
      case SurfaceType::kCone: ++s.cones; break;
      default: ++s.freeform; break;
    }
    model->faces.push_back(std::move(face));
  }
  s.num_faces = static_cast<int>(model->faces.size());
  model->mesh = std::move(mesh);
  model->chord_tolerance_mm = 0.0;
  s.termination = MeshFacesSummary::Termination::kSuccess;
  s.message = s.BriefReport();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CI_LOG(kDebug) << s.message;
  return Status::Ok();
}

}  // namespace cadinspect
