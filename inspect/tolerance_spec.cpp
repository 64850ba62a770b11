#include "inspect/tolerance_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <set>
#include <sstream>

#include "acquisition/yaml_fields.h"
#include "cad/cad_model.h"
#include "common/file_read.h"

namespace cadinspect {
namespace {

namespace yf = yaml_fields;

const yf::Range kAnyLength{-yf::kInf, yf::kInf, true, true};
const yf::Range kNonNegative{0.0, yf::kInf, false, true};
const yf::Range kPositive{0.0, yf::kInf, true, true};
const yf::Range kUnitInterval{0.0, 1.0, false, false};
const yf::Range kFraction{0.0, 1.0, false, true};

const std::vector<std::string> kTopKeys = {"units", "name", "outlier_distance", "default", "faces", "gating",
                                           "alignment"};
const std::vector<std::string> kBandKeys = {"lower", "upper", "inspect", "required", "min_coverage", "min_points",
                                            "max_out_of_band_fraction", "flatness", "cylindricity",
                                            "circularity", "sphericity", "profile", "size"};
const std::vector<std::string> kSizeKeys = {"nominal", "lower", "upper"};
const std::vector<std::string> kAlignmentKeys = {"faces"};
const std::vector<std::string> kGatingKeys = {"require_reliable_registration", "fail_overrides_inconclusive",
                                              "form_errors"};

// Spec errors are usage errors (exit 2), whatever the YAML helpers call them.
Status AsArgument(const Status& st) {
  return st.ok() ? st : Status::InvalidArgument(st.message());
}

// Reads the keys of one band map (default or a face entry) over *out; `where` prefixes keys.
// extra_keys: keys the caller reads itself (a face entry's id / name).
Status ReadBandKeys(const std::string& src, const YAML::Node& map, const std::string& where, double mm,
                    const std::vector<std::string>& extra_keys, FaceTolerance* out) {
  Status st;
  auto length = [&](const char* key, const yf::Range& range, double* value) -> Status {
    const YAML::Node n = map[key];
    if (!n) return Status::Ok();
    double v = 0.0;
    Status s = yf::ReadDoubleIn(src, where + key, n, range, &v);
    if (s.ok()) *value = v * mm;
    return s;
  };
  auto form = [&](const char* key, std::optional<double>* value) -> Status {
    if (!map[key]) return Status::Ok();
    double v = 0.0;
    Status s = length(key, kPositive, &v);
    if (s.ok()) *value = v;
    return s;
  };
  std::vector<std::string> known = kBandKeys;
  known.insert(known.begin(), extra_keys.begin(), extra_keys.end());
  if (!(st = yf::CheckKeys(src, map, where, known)).ok()) return st;
  if (!(st = length("lower", kAnyLength, &out->lower_mm)).ok()) return st;
  if (!(st = length("upper", kAnyLength, &out->upper_mm)).ok()) return st;
  if (map["inspect"] && !(st = yf::ReadBool(src, where + "inspect", map["inspect"], &out->inspect)).ok()) return st;
  if (map["required"] && !(st = yf::ReadBool(src, where + "required", map["required"], &out->required)).ok()) return st;
  if (map["min_coverage"] &&
      !(st = yf::ReadDoubleIn(src, where + "min_coverage", map["min_coverage"], kUnitInterval, &out->min_coverage)).ok())
    return st;
  if (map["min_points"] &&
      !(st = yf::ReadIntIn(src, where + "min_points", map["min_points"], {1.0, 1e9, false, false}, &out->min_points)).ok())
    return st;
  if (map["max_out_of_band_fraction"] &&
      !(st = yf::ReadDoubleIn(src, where + "max_out_of_band_fraction", map["max_out_of_band_fraction"], kFraction,
                              &out->max_out_of_band_fraction)).ok())
    return st;
  if (!(st = form("flatness", &out->form.flatness_mm)).ok()) return st;
  if (!(st = form("cylindricity", &out->form.cylindricity_mm)).ok()) return st;
  if (!(st = form("circularity", &out->form.circularity_mm)).ok()) return st;
  if (!(st = form("sphericity", &out->form.sphericity_mm)).ok()) return st;
  if (!(st = form("profile", &out->form.profile_mm)).ok()) return st;
  if (const YAML::Node size = map["size"]) {
    const std::string w = where + "size.";
    if (!size.IsMap()) return yf::Error(src, size, where + "size must be a map with nominal, lower, upper");
    if (!(st = yf::CheckKeys(src, size, w, kSizeKeys)).ok()) return st;
    if (!size["lower"] || !size["upper"]) return yf::Error(src, size, w + "lower and " + w + "upper are required");
    SizeTolerance t;
    double v = 0.0;
    if (size["nominal"]) {
      if (!(st = yf::ReadDoubleIn(src, w + "nominal", size["nominal"], kPositive, &v)).ok()) return st;
      t.nominal_mm = v * mm;
    }
    if (!(st = yf::ReadDoubleIn(src, w + "lower", size["lower"], kAnyLength, &v)).ok()) return st;
    t.lower_mm = v * mm;
    if (!(st = yf::ReadDoubleIn(src, w + "upper", size["upper"], kAnyLength, &v)).ok()) return st;
    t.upper_mm = v * mm;
    if (!(t.lower_mm < t.upper_mm)) return yf::Error(src, size, w + "lower must be < " + w + "upper");
    out->size = t;
  }
  return Status::Ok();
}

// A name goes into every report (PDF title, result.json): one line of bounded length.
Status CheckName(const std::string& src, const YAML::Node& node, const std::string& key) {
  const std::string& name = node.Scalar();
  if (name.size() > kMaxSpecNameBytes) {
    return yf::Error(src, node, key + " is " + std::to_string(name.size()) + " bytes long, at most " +
                                    std::to_string(kMaxSpecNameBytes) + " (it is printed on every report page)");
  }
  if (name.find_first_of("\n\r") != std::string::npos) return yf::Error(src, node, key + " must be one line");
  return Status::Ok();
}

// text as a YAML double-quoted scalar: backslash, quote and control characters escaped.
std::string YamlQuoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char code[8];
      std::snprintf(code, sizeof(code), "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += code;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Describe(const FaceTolerance& t, size_t index) {
  std::ostringstream s;
  s << "faces[" << index << "]";
  if (t.id > 0) s << " (id " << t.id << ")";
  if (!t.name.empty()) s << " (name \"" << t.name << "\")";
  return s.str();
}

bool CheckFace(const FaceTolerance& t, const std::string& where, std::string* error) {
  std::ostringstream m;
  if (!(t.lower_mm < t.upper_mm)) {
    m << where << ": lower = " << t.lower_mm << " mm must be < upper = " << t.upper_mm << " mm";
  } else if (!(t.min_coverage >= 0.0 && t.min_coverage <= 1.0)) {
    m << where << ": min_coverage = " << t.min_coverage << ", must be in [0, 1]";
  } else if (t.min_points < 1) {
    m << where << ": min_points = " << t.min_points << ", must be >= 1";
  } else if (!(t.max_out_of_band_fraction >= 0.0 && t.max_out_of_band_fraction < 1.0)) {
    m << where << ": max_out_of_band_fraction = " << t.max_out_of_band_fraction << ", must be in [0, 1)";
  } else {
    return true;
  }
  if (error) *error = m.str();
  return false;
}

}  // namespace

const char* ToString(FormErrorPolicy policy) {
  return policy == FormErrorPolicy::kStrict ? "strict" : "removable";
}

bool FromString(const std::string& text, FormErrorPolicy* policy) {
  if (text == "removable") *policy = FormErrorPolicy::kRemovable;
  else if (text == "strict") *policy = FormErrorPolicy::kStrict;
  else return false;
  return true;
}

bool ToleranceSpec::Check(std::string* error) const {
  if (!(outlier_distance_mm > 0.0) || !std::isfinite(outlier_distance_mm)) {
    if (error) *error = "outlier_distance = " + std::to_string(outlier_distance_mm) + " mm, must be > 0";
    return false;
  }
  if (!CheckFace(defaults, "default", error)) return false;
  for (size_t i = 0; i < alignment_face_ids.size(); ++i) {
    if (alignment_face_ids[i] < 1) {
      if (error) {
        *error = "alignment.faces[" + std::to_string(i) + "] = " + std::to_string(alignment_face_ids[i]) +
                 ", must be a face id >= 1";
      }
      return false;
    }
  }
  for (size_t i = 0; i < faces.size(); ++i) {
    if (!CheckFace(faces[i], Describe(faces[i], i), error)) return false;
  }
  return true;
}

Status ToleranceSpec::Resolve(const CadModel& model, std::vector<FaceTolerance>* per_face) const {
  per_face->assign(model.faces.size(), defaults);
  std::vector<int> set_by(model.faces.size(), -1);
  const std::string src = source.empty() ? "tolerances" : source;
  for (size_t i = 0; i < alignment_face_ids.size(); ++i) {
    if (static_cast<size_t>(alignment_face_ids[i]) > model.faces.size()) {
      return Status::InvalidArgument(src + ": alignment.faces[" + std::to_string(i) + "]: no face with id " +
                                     std::to_string(alignment_face_ids[i]) + " (the model has faces 1.." +
                                     std::to_string(model.faces.size()) + ")");
    }
  }
  for (size_t i = 0; i < faces.size(); ++i) {
    const FaceTolerance& entry = faces[i];
    std::vector<size_t> targets;
    if (entry.id > 0) {
      if (static_cast<size_t>(entry.id) > model.faces.size()) {
        return Status::InvalidArgument(src + ": " + Describe(entry, i) + ": no face with id " + std::to_string(entry.id) +
                                       " (the model has faces 1.." + std::to_string(model.faces.size()) + ")");
      }
      targets.push_back(static_cast<size_t>(entry.id - 1));
    } else {
      for (size_t f = 0; f < model.faces.size(); ++f) {
        if (model.faces[f].name == entry.name) targets.push_back(f);
      }
      if (targets.empty()) {
        return Status::InvalidArgument(src + ": " + Describe(entry, i) + ": no face named \"" + entry.name + "\"");
      }
    }
    for (size_t f : targets) {
      if (set_by[f] >= 0) {
        return Status::InvalidArgument(src + ": " + Describe(entry, i) + ": face " + std::to_string(f + 1) +
                                       " already set by " + Describe(faces[set_by[f]], set_by[f]));
      }
      set_by[f] = static_cast<int>(i);
      const SurfaceType type = model.faces[f].type;
      auto wrong_type = [&](const char* key, bool ok) -> Status {
        if (ok) return Status::Ok();
        return Status::InvalidArgument(src + ": " + Describe(entry, i) + ": " + key + " does not apply to face " +
                                       std::to_string(f + 1) + ", a " + ToString(type) + " face");
      };
      Status st;
      const FormTolerances& form = entry.form;
      if (!(st = wrong_type("flatness", !form.flatness_mm || type == SurfaceType::kPlane)).ok()) return st;
      if (!(st = wrong_type("cylindricity", !form.cylindricity_mm || type == SurfaceType::kCylinder)).ok()) return st;
      if (!(st = wrong_type("circularity", !form.circularity_mm || type == SurfaceType::kCylinder ||
                                               type == SurfaceType::kCone || type == SurfaceType::kSphere)).ok())
        return st;
      if (!(st = wrong_type("sphericity", !form.sphericity_mm || type == SurfaceType::kSphere)).ok()) return st;
      if (!(st = wrong_type("size", !entry.size || type == SurfaceType::kCylinder || type == SurfaceType::kSphere ||
                                        type == SurfaceType::kCone)).ok())
        return st;
      FaceTolerance t = entry;
      t.id = static_cast<int>(f + 1);
      t.name = model.faces[f].name;
      (*per_face)[f] = t;
    }
  }
  for (size_t f = 0; f < model.faces.size(); ++f) {
    if (set_by[f] < 0) {
      (*per_face)[f].id = static_cast<int>(f + 1);
      (*per_face)[f].name = model.faces[f].name;
    }
  }
  return Status::Ok();
}

Status ParseToleranceSpec(const std::string& text, const std::string& source_name, ToleranceSpec* spec) {
  const std::string& src = source_name;
  YAML::Node root;
  Status st = yf::LoadText(text, src, &root);
  if (!st.ok()) return AsArgument(st);
  try {
    if (!root.IsMap()) return AsArgument(yf::Error(src, root, "expected a map with units, default, faces"));
    if (!(st = yf::CheckKeys(src, root, "", kTopKeys)).ok()) return AsArgument(st);
    ToleranceSpec out;
    out.source = source_name;
    out.name = source_name.substr(source_name.find_last_of('/') + 1);
    if (const YAML::Node name = root["name"]) {
      if (!name.IsScalar()) return AsArgument(yf::Error(src, name, "name must be a text"));
      if (!(st = CheckName(src, name, "name")).ok()) return AsArgument(st);
      out.name = name.Scalar();
    }
    if (const YAML::Node u = root["units"]) {
      if (!u.IsScalar() || !FromString(u.Scalar(), &out.units)) {
        return AsArgument(yf::Error(src, u, "units = '" + (u.IsScalar() ? u.Scalar() : std::string("?")) +
                                                "', must be one of mm, cm, m, in"));
      }
    }
    const double mm = MillimetresPer(out.units);
    if (root["outlier_distance"]) {
      double v = 0.0;
      if (!(st = yf::ReadDoubleIn(src, "outlier_distance", root["outlier_distance"], kPositive, &v)).ok())
        return AsArgument(st);
      out.outlier_distance_mm = v * mm;
    }
    if (const YAML::Node d = root["default"]) {
      if (!d.IsMap()) return AsArgument(yf::Error(src, d, "default must be a map"));
      if (!(st = ReadBandKeys(src, d, "default.", mm, {}, &out.defaults)).ok()) return AsArgument(st);
      std::string error;
      if (!CheckFace(out.defaults, "default", &error)) return AsArgument(yf::Error(src, d, error));
    }
    if (const YAML::Node faces = root["faces"]) {
      if (!faces.IsSequence()) return AsArgument(yf::Error(src, faces, "faces must be a list"));
      for (size_t i = 0; i < faces.size(); ++i) {
        const YAML::Node f = faces[i];
        const std::string where = "faces[" + std::to_string(i) + "].";
        if (!f.IsMap()) return AsArgument(yf::Error(src, f, where.substr(0, where.size() - 1) + " must be a map"));
        FaceTolerance t = out.defaults;
        t.form = {};  // form and size tolerances are per face, never inherited
        t.size.reset();
        if (f["id"] && f["name"]) return AsArgument(yf::Error(src, f, where + "id and " + where + "name: give one"));
        if (f["id"]) {
          if (!(st = yf::ReadIntIn(src, where + "id", f["id"], {1.0, 1e9, false, false}, &t.id)).ok())
            return AsArgument(st);
        } else if (f["name"]) {
          t.name = f["name"].Scalar();
          if (t.name.empty()) return AsArgument(yf::Error(src, f["name"], where + "name is empty"));
          if (!(st = CheckName(src, f["name"], where + "name")).ok()) return AsArgument(st);
        } else {
          return AsArgument(yf::Error(src, f, where + "id or " + where + "name is required"));
        }
        if (!(st = ReadBandKeys(src, f, where, mm, {"id", "name"}, &t)).ok()) return AsArgument(st);
        std::string error;
        if (!CheckFace(t, where.substr(0, where.size() - 1), &error)) return AsArgument(yf::Error(src, f, error));
        out.faces.push_back(t);
      }
    }
    if (const YAML::Node a = root["alignment"]) {
      if (!a.IsMap()) return AsArgument(yf::Error(src, a, "alignment must be a map"));
      if (!(st = yf::CheckKeys(src, a, "alignment.", kAlignmentKeys)).ok()) return AsArgument(st);
      const YAML::Node ids = a["faces"];
      if (!ids || !ids.IsSequence() || ids.size() == 0) {
        return AsArgument(yf::Error(src, ids ? ids : a, "alignment.faces must be a non-empty list of face ids"));
      }
      for (size_t i = 0; i < ids.size(); ++i) {
        int id = 0;
        const std::string key = "alignment.faces[" + std::to_string(i) + "]";
        if (!(st = yf::ReadIntIn(src, key, ids[i], {1.0, 1e9, false, false}, &id)).ok()) return AsArgument(st);
        if (std::find(out.alignment_face_ids.begin(), out.alignment_face_ids.end(), id) !=
            out.alignment_face_ids.end()) {
          return AsArgument(yf::Error(src, ids[i], key + ": face " + std::to_string(id) + " listed twice"));
        }
        out.alignment_face_ids.push_back(id);
      }
    }
    if (const YAML::Node g = root["gating"]) {
      if (!g.IsMap()) return AsArgument(yf::Error(src, g, "gating must be a map"));
      if (!(st = yf::CheckKeys(src, g, "gating.", kGatingKeys)).ok()) return AsArgument(st);
      if (g["require_reliable_registration"] &&
          !(st = yf::ReadBool(src, "gating.require_reliable_registration", g["require_reliable_registration"],
                              &out.gating.require_reliable_registration)).ok())
        return AsArgument(st);
      if (g["fail_overrides_inconclusive"] &&
          !(st = yf::ReadBool(src, "gating.fail_overrides_inconclusive", g["fail_overrides_inconclusive"],
                              &out.gating.fail_overrides_inconclusive)).ok())
        return AsArgument(st);
      if (const YAML::Node p = g["form_errors"]) {
        if (!p.IsScalar() || !FromString(p.Scalar(), &out.gating.form_errors)) {
          return AsArgument(yf::Error(src, p, "gating.form_errors must be removable or strict"));
        }
      }
    }
    *spec = std::move(out);
  } catch (const YAML::Exception& e) {
    return Status::InvalidArgument(src + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return Status::Ok();
}

Status LoadToleranceSpec(const std::string& path, ToleranceSpec* spec) {
  std::string text;
  Status st = ReadFileBytes(path, &text);
  if (!st.ok()) return st;
  return ParseToleranceSpec(text, path, spec);
}

std::string ToleranceSpecToYaml(const ToleranceSpec& spec) {
  std::ostringstream y;
  y << std::setprecision(17);
  auto band = [&](const FaceTolerance& t, const char* indent) {
    y << indent << "lower: " << t.lower_mm << "\n" << indent << "upper: " << t.upper_mm << "\n";
    y << indent << "inspect: " << (t.inspect ? "true" : "false") << "\n";
    y << indent << "required: " << (t.required ? "true" : "false") << "\n";
    y << indent << "min_coverage: " << t.min_coverage << "\n" << indent << "min_points: " << t.min_points << "\n";
    y << indent << "max_out_of_band_fraction: " << t.max_out_of_band_fraction << "\n";
    const std::pair<const char*, const std::optional<double>*> forms[] = {
        {"flatness", &t.form.flatness_mm}, {"cylindricity", &t.form.cylindricity_mm},
        {"circularity", &t.form.circularity_mm}, {"sphericity", &t.form.sphericity_mm},
        {"profile", &t.form.profile_mm}};
    for (const auto& [key, value] : forms) {
      if (*value) y << indent << key << ": " << **value << "\n";
    }
    if (t.size) {
      y << indent << "size: {";
      if (t.size->nominal_mm) y << "nominal: " << *t.size->nominal_mm << ", ";
      y << "lower: " << t.size->lower_mm << ", upper: " << t.size->upper_mm << "}\n";
    }
  };
  y << "units: mm\n";
  y << "name: " << YamlQuoted(spec.name) << "\n";
  y << "outlier_distance: " << spec.outlier_distance_mm << "\n";
  y << "default:\n";
  band(spec.defaults, "  ");
  if (!spec.faces.empty()) y << "faces:\n";
  for (const FaceTolerance& t : spec.faces) {
    if (t.id > 0) y << "  - id: " << t.id << "\n";
    else y << "  - name: " << YamlQuoted(t.name) << "\n";
    band(t, "    ");
  }
  if (!spec.alignment_face_ids.empty()) {
    y << "alignment:\n  faces: [";
    for (size_t i = 0; i < spec.alignment_face_ids.size(); ++i) y << (i ? ", " : "") << spec.alignment_face_ids[i];
    y << "]\n";
  }
  y << "gating:\n";
  y << "  require_reliable_registration: " << (spec.gating.require_reliable_registration ? "true" : "false") << "\n";
  y << "  fail_overrides_inconclusive: " << (spec.gating.fail_overrides_inconclusive ? "true" : "false") << "\n";
  y << "  form_errors: " << ToString(spec.gating.form_errors) << "\n";
  return y.str();
}

}  // namespace cadinspect
