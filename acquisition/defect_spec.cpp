#include "acquisition/defect_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "acquisition/yaml_fields.h"
#include "cad/closest_point.h"
#include "common/file_read.h"

namespace cadinspect {
namespace {

struct TypeName {
  DefectType type;
  const char* name;
  const char* amount_key;  // the YAML key of amount_mm
  bool needs_radius;       // radius_mm required
  bool centred;            // center_mm allowed
};
constexpr TypeName kTypes[] = {
    {DefectType::kBump, "bump", "height_mm", true, true},
    {DefectType::kDent, "dent", "depth_mm", true, true},
    {DefectType::kOffset, "offset", "offset_mm", false, false},
    {DefectType::kFlatness, "flatness", "flatness_mm", false, false},
    {DefectType::kRadius, "radius", "delta_radius_mm", false, false},
    {DefectType::kTaper, "taper", "taper_mm", false, false},
    {DefectType::kPocket, "pocket", "depth_mm", true, true},
};
const TypeName& Info(DefectType type) {
  for (const TypeName& t : kTypes) {
    if (t.type == type) return t;
  }
  return kTypes[0];
}

// Raised cosine from 1 at x = 0 to 0 at x = 1 (C1, zero slope at both ends).
double RaisedCosine(double x) {
  if (x <= 0.0) return 1.0;
  if (x >= 1.0) return 0.0;
  return 0.5 * (1.0 + std::cos(std::numbers::pi * x));
}

// The YAML value (positive magnitude for bump/dent/pocket) of a defect's amount.
double YamlAmount(const Defect& d) {
  return (d.type == DefectType::kDent || d.type == DefectType::kPocket) ? -d.amount_mm : d.amount_mm;
}

}  // namespace

const char* ToString(DefectType type) { return Info(type).name; }

bool FromString(const std::string& text, DefectType* type) {
  for (const TypeName& t : kTypes) {
    if (text == t.name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

bool DefectSpec::Check(std::string* error) const {
  for (size_t i = 0; i < defects.size(); ++i) {
    const Defect& d = defects[i];
    const TypeName& info = Info(d.type);
    const std::string where = "DefectSpec::defects[" + std::to_string(i) + "] (" + info.name + ") ";
    auto fail = [&](const std::string& m) {
      if (error) *error = where + m;
      return false;
    };
    if (d.face_id < 1) return fail("face = " + std::to_string(d.face_id) + ", must be >= 1");
    if (!std::isfinite(d.amount_mm) || d.amount_mm == 0.0) {
      return fail(std::string(info.amount_key) + " must be finite and non-zero");
    }
    if ((d.type == DefectType::kBump && d.amount_mm < 0) ||
        ((d.type == DefectType::kDent || d.type == DefectType::kPocket) && d.amount_mm > 0)) {
      return fail(std::string(info.amount_key) + " must be > 0 (amount_mm = " + std::to_string(d.amount_mm) +
                  " has the wrong sign)");
    }
    if (info.needs_radius && !(std::isfinite(d.radius_mm) && d.radius_mm > 0)) {
      return fail("radius_mm = " + std::to_string(d.radius_mm) + ", must be > 0");
    }
    if (d.type == DefectType::kPocket && !(std::isfinite(d.wall_mm) && d.wall_mm > 0)) {
      return fail("wall_mm = " + std::to_string(d.wall_mm) + ", must be > 0");
    }
    if (d.center_mm && (!info.centred || !d.center_mm->allFinite())) {
      return fail(info.centred ? "center_mm must be finite" : "center_mm is not used by this type");
    }
  }
  return true;
}

Status ParseDefectSpec(const std::string& yaml_text, const std::string& source, DefectSpec* spec, int max_defects) {
  using namespace yaml_fields;
  YAML::Node root;
  Status st = LoadText(yaml_text, source, &root);
  if (!st.ok()) return st;
  DefectSpec parsed;
  if (root.IsNull()) {
    *spec = parsed;
    return Status::Ok();
  }
  if (!root.IsMap()) return Error(source, root, "a defects file must be a map with the key 'defects'");
  st = CheckKeys(source, root, "", {"defects"});
  if (!st.ok()) return st;
  const YAML::Node list = root["defects"];
  if (list && !list.IsNull() && !list.IsSequence()) return Error(source, list, "defects must be a list");
  if (list && list.IsSequence() && list.size() > static_cast<size_t>(std::max(max_defects, 0))) {
    return Error(source, list, "defects lists " + std::to_string(list.size()) + " entries, more than the limit of " +
                                   std::to_string(max_defects) + " (kMaxDefects; each ray evaluates every defect of its face)");
  }
  const Range kPositive{0, kInf, true, true};
  const Range kNonZero{-kInf, kInf, true, true};
  const Range kFaceRange{1, 1e9, false, false};
  try {
    for (size_t i = 0; list && list.IsSequence() && i < list.size(); ++i) {
      const YAML::Node n = list[i];
      const std::string where = "defects[" + std::to_string(i) + "].";
      if (!n.IsMap()) return Error(source, n, where + " must be a map");
      if (!n["type"] || !n["face"]) return Error(source, n, where + "face and " + where + "type are required");
      Defect d;
      if (!n["type"].IsScalar() || !FromString(n["type"].Scalar(), &d.type)) {
        std::string names;
        for (const TypeName& t : kTypes) names += (names.empty() ? "" : ", ") + std::string(t.name);
        return Error(source, n["type"], where + "type = '" + n["type"].Scalar() + "', must be one of " + names);
      }
      const TypeName& info = Info(d.type);
      std::vector<std::string> known = {"face", "type", info.amount_key};
      if (info.needs_radius) known.push_back("radius_mm");
      if (info.centred) known.push_back("center_mm");
      if (d.type == DefectType::kPocket) known.push_back("wall_mm");
      st = CheckKeys(source, n, where, known);
      if (st.ok()) st = ReadIntIn(source, where + "face", n["face"], kFaceRange, &d.face_id);
      if (!st.ok()) return st;
      const std::string amount_key = where + info.amount_key;
      if (!n[info.amount_key]) return Error(source, n, amount_key + " is required");
      const bool magnitude = info.needs_radius;  // bump/dent/pocket: a positive size
      st = ReadDoubleIn(source, amount_key, n[info.amount_key], magnitude ? kPositive : kNonZero, &d.amount_mm);
      if (st.ok() && info.needs_radius) {
        if (!n["radius_mm"]) return Error(source, n, where + "radius_mm is required");
        st = ReadDoubleIn(source, where + "radius_mm", n["radius_mm"], kPositive, &d.radius_mm);
      }
      if (st.ok() && n["wall_mm"]) st = ReadDoubleIn(source, where + "wall_mm", n["wall_mm"], kPositive, &d.wall_mm);
      if (st.ok() && n["center_mm"]) {
        Eigen::Vector3d c;
        st = ReadVector(source, where + "center_mm", n["center_mm"], 3, c.data());
        d.center_mm = c;
      }
      if (!st.ok()) return st;
      if (d.type == DefectType::kDent || d.type == DefectType::kPocket) d.amount_mm = -d.amount_mm;
      parsed.defects.push_back(d);
    }
  } catch (const YAML::Exception& e) {
    return Status::InvalidInput(source + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  std::string error;
  if (!parsed.Check(&error)) return Status::InvalidInput(source + ": " + error);
  *spec = parsed;
  return Status::Ok();
}

Status LoadDefectSpec(const std::string& path, DefectSpec* spec, int max_defects) {
  std::string text;
  Status st = ReadFileBytes(path, &text);
  if (!st.ok()) return st;
  return ParseDefectSpec(text, path, spec, max_defects);
}

std::string DefectSpecToYaml(const DefectSpec& spec) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << "defects" << YAML::Value << YAML::BeginSeq;
  for (const Defect& d : spec.defects) {
    const TypeName& info = Info(d.type);
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "face" << YAML::Value << d.face_id << YAML::Key
        << "type" << YAML::Value << info.name << YAML::Key << info.amount_key << YAML::Value << YamlAmount(d);
    if (info.needs_radius) out << YAML::Key << "radius_mm" << YAML::Value << d.radius_mm;
    if (d.type == DefectType::kPocket) out << YAML::Key << "wall_mm" << YAML::Value << d.wall_mm;
    if (d.center_mm) {
      out << YAML::Key << "center_mm" << YAML::Value << YAML::Flow << YAML::BeginSeq << d.center_mm->x()
          << d.center_mm->y() << d.center_mm->z() << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

// ---------------------------------------------------------------------------------------------
// DefectField

Status DefectField::Build(const DefectSpec& spec, const CadModel& model, DefectField* field) {
  std::string error;
  if (!spec.Check(&error)) return Status::InvalidInput(error);
  const Mesh& mesh = model.mesh;
  const int num_faces = static_cast<int>(model.faces.size());
  DefectField result;
  result.by_face_.assign(static_cast<size_t>(num_faces) + 1, {});
  for (size_t i = 0; i < spec.defects.size(); ++i) {
    const Defect& d = spec.defects[i];
    const std::string where = "defect " + std::to_string(i) + " (" + ToString(d.type) + ") on face " +
                              std::to_string(d.face_id);
    if (d.face_id > num_faces) {
      return Status::InvalidInput(where + ": no such face, the model has faces 1.." + std::to_string(num_faces));
    }
    const Face& face = model.face(d.face_id);
    Prepared p;
    p.defect = d;
    // Area centroid, area-weighted outward normal and the face's vertices from its triangles.
    double area = 0.0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), normal_sum = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> vertices;  // of the face's triangles (with repeats)
    for (size_t t = 0; t < mesh.num_triangles(); ++t) {
      if (t >= mesh.triangle_face_id.size() || mesh.triangle_face_id[t] != d.face_id) continue;
      const Eigen::Vector3i& tri = mesh.triangles[t];
      const double a = mesh.TriangleArea(t);
      centroid += a * (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
      normal_sum += a * mesh.TriangleNormal(t);
      area += a;
      for (int k = 0; k < 3; ++k) vertices.push_back(mesh.vertices[tri[k]]);
    }
    if (area <= 0.0) return Status::InvalidInput(where + ": the face has no triangles in the tessellation");
    centroid /= area;
    // Bump/dent/pocket centre: the point of the face's tessellation nearest to the given
    // centre or, by default, to the area centroid (which is off a curved face).
    const Eigen::Vector3d target = d.center_mm.value_or(centroid);
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t t = 0; t < mesh.num_triangles(); ++t) {
      if (t >= mesh.triangle_face_id.size() || mesh.triangle_face_id[t] != d.face_id) continue;
      const Eigen::Vector3i& tri = mesh.triangles[t];
      Eigen::Vector3d bary;
      const Eigen::Vector3d q =
          ClosestPointOnTriangle(target, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]], &bary);
      const double dist = (q - target).norm();
      if (dist < nearest) {
        nearest = dist;
        p.center = q;
      }
    }
    if (d.center_mm) {
      const double reach = d.radius_mm + (d.type == DefectType::kPocket ? d.wall_mm : 0.0);
      if (nearest > reach) {
        std::ostringstream s;
        s << where << ": center_mm lies " << nearest << " mm from the face, must be within radius_mm (" << reach
          << " mm) of it";
        return Status::InvalidInput(s.str());
      }
    }
    if (d.type == DefectType::kFlatness) {
      if (face.type != SurfaceType::kPlane) {
        return Status::InvalidInput(where + ": flatness needs a plane face, the face is a " + ToString(face.type));
      }
      p.axis = normal_sum.normalized();
      p.center = centroid;
      p.face_radius_mm = 0.0;
      for (const Eigen::Vector3d& v : vertices) {
        const Eigen::Vector3d r = v - centroid;
        p.face_radius_mm = std::max(p.face_radius_mm, (r - r.dot(p.axis) * p.axis).norm());
      }
      if (p.face_radius_mm <= 0.0) return Status::InvalidInput(where + ": the face has no extent");
    }
    if (d.type == DefectType::kRadius || d.type == DefectType::kTaper) {
      if (face.type != SurfaceType::kCylinder || !face.primitive) {
        return Status::InvalidInput(where + ": " + ToString(d.type) + " needs a cylinder face with a known axis, the face is a " +
                                    ToString(face.type));
      }
      p.axis = face.primitive->axis.normalized();
      p.axis_origin = face.primitive->origin;
      // Outward normal against the radial direction, area-weighted over the triangles.
      double sign_sum = 0.0;
      p.axial_min = std::numeric_limits<double>::infinity();
      p.axial_max = -p.axial_min;
      for (size_t t = 0; t < mesh.num_triangles(); ++t) {
        if (t >= mesh.triangle_face_id.size() || mesh.triangle_face_id[t] != d.face_id) continue;
        const Eigen::Vector3i& tri = mesh.triangles[t];
        const Eigen::Vector3d c = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
        Eigen::Vector3d radial = c - p.axis_origin;
        radial -= radial.dot(p.axis) * p.axis;
        sign_sum += mesh.TriangleArea(t) * mesh.TriangleNormal(t).dot(radial.normalized());
      }
      for (const Eigen::Vector3d& v : vertices) {
        const double s = (v - p.axis_origin).dot(p.axis);
        p.axial_min = std::min(p.axial_min, s);
        p.axial_max = std::max(p.axial_max, s);
      }
      p.outward_radial_sign = sign_sum >= 0.0 ? 1.0 : -1.0;
      if (d.type == DefectType::kTaper && p.axial_max - p.axial_min <= 0.0) {
        return Status::InvalidInput(where + ": the face has no axial extent");
      }
    }
    result.by_face_[static_cast<size_t>(d.face_id)].push_back(static_cast<int>(result.prepared_.size()));
    result.prepared_.push_back(p);
  }
  *field = std::move(result);
  return Status::Ok();
}

double DefectField::Displacement(int face_id, const Eigen::Vector3d& p) const {
  if (face_id <= 0 || static_cast<size_t>(face_id) >= by_face_.size()) return 0.0;
  double total = 0.0;
  for (int index : by_face_[static_cast<size_t>(face_id)]) {
    const Prepared& q = prepared_[static_cast<size_t>(index)];
    const Defect& d = q.defect;
    switch (d.type) {
      case DefectType::kBump:
      case DefectType::kDent:
        total += d.amount_mm * RaisedCosine((p - q.center).norm() / d.radius_mm);
        break;
      case DefectType::kPocket:
        total += d.amount_mm * RaisedCosine(((p - q.center).norm() - d.radius_mm) / d.wall_mm);
        break;
      case DefectType::kOffset:
        total += d.amount_mm;
        break;
      case DefectType::kFlatness: {
        const Eigen::Vector3d r = p - q.center;
        const double rho = std::min((r - r.dot(q.axis) * q.axis).norm() / q.face_radius_mm, 1.0);
        total += d.amount_mm * (1.0 - rho * rho);
        break;
      }
      case DefectType::kRadius:
        total += d.amount_mm * q.outward_radial_sign;
        break;
      case DefectType::kTaper: {
        // Radius unchanged at the face's axial middle, +- amount / 2 at its ends.
        const double s = (p - q.axis_origin).dot(q.axis);
        const double x = std::clamp((s - q.axial_min) / (q.axial_max - q.axial_min), 0.0, 1.0) - 0.5;
        total += d.amount_mm * x * q.outward_radial_sign;
        break;
      }
    }
  }
  return total;
}

bool DefectField::Affects(int face_id) const {
  return face_id > 0 && static_cast<size_t>(face_id) < by_face_.size() &&
         !by_face_[static_cast<size_t>(face_id)].empty();
}

double DefectField::MaxAbsDisplacementMm() const {
  double best = 0.0;
  for (const std::vector<int>& list : by_face_) {
    double sum = 0.0;
    for (int index : list) {
      const Defect& d = prepared_[static_cast<size_t>(index)].defect;
      sum += std::abs(d.amount_mm) * (d.type == DefectType::kTaper ? 0.5 : 1.0);
    }
    best = std::max(best, sum);
  }
  return best;
}

}  // namespace cadinspect
