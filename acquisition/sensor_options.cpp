#include "acquisition/sensor_options.h"

#include "acquisition/yaml_fields.h"
#include "common/file_read.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cadinspect {
namespace {

using yaml_fields::FieldError;
using yaml_fields::kInf;
using yaml_fields::Range;

struct DoubleField {
  const char* name;
  double SensorOptions::*member;
  Range range;
};

const std::vector<DoubleField>& DoubleFields() {
  static const std::vector<DoubleField> kFields = {
      {"field_of_view_deg", &SensorOptions::field_of_view_deg, {0, 120, true, false}},
      {"standoff_mm", &SensorOptions::standoff_mm, {0, kInf, true, true}},
      {"depth_of_field_mm", &SensorOptions::depth_of_field_mm, {0, kInf, true, true}},
      {"baseline_mm", &SensorOptions::baseline_mm, {0, kInf, false, true}},
      {"scan_direction_deg", &SensorOptions::scan_direction_deg, {-360, 360, false, false}},
      {"profile_step_mm", &SensorOptions::profile_step_mm, {0, kInf, true, true}},
      {"pass_overlap", &SensorOptions::pass_overlap, {0, 0.9, false, false}},
      {"scan_margin_mm", &SensorOptions::scan_margin_mm, {0, kInf, false, true}},
      {"range_sigma_mm", &SensorOptions::range_sigma_mm, {0, kInf, false, true}},
      {"noise_incidence_exponent", &SensorOptions::noise_incidence_exponent, {0, 4, false, false}},
      {"max_incidence_deg", &SensorOptions::max_incidence_deg, {0, 90, true, false}},
      {"dropout_probability", &SensorOptions::dropout_probability, {0, 1, false, true}},
      {"outlier_fraction", &SensorOptions::outlier_fraction, {0, 0.8, false, false}},
      {"clutter_share", &SensorOptions::clutter_share, {0, 1, false, false}},
      {"speckle_min_mm", &SensorOptions::speckle_min_mm, {0, kInf, true, true}},
      {"speckle_max_mm", &SensorOptions::speckle_max_mm, {0, kInf, true, true}},
      {"multipath_share", &SensorOptions::multipath_share, {0, 1, false, false}},
      {"multipath_max_distance_mm", &SensorOptions::multipath_max_distance_mm, {0, kInf, true, true}},
      {"camera_tilt_deg", &SensorOptions::camera_tilt_deg, {0, 80, false, false}},
      {"mixed_pixel_probability", &SensorOptions::mixed_pixel_probability, {0, 1, false, false}},
  };
  return kFields;
}

constexpr Range kPointsPerProfileRange{2, 100000, false, false};
constexpr Range kCameraPixelsRange{2, 100000, false, false};
constexpr Range kTableSizeRange{0, kInf, false, true};
constexpr Range kScaleRange{0, kInf, true, true};
constexpr Range kTiltRange{-60, 60, false, false};
constexpr Range kRotationRange{-360, 360, false, false};
constexpr Range kClampSizeRange{0, kInf, true, true};

Status ParseViews(const std::string& source, const YAML::Node& node, std::vector<RotaryView>* views) {
  using namespace yaml_fields;
  if (!node.IsSequence() || node.size() == 0) {
    return Error(source, node, "views must be a non-empty list of {rotation_deg, tilt_deg}");
  }
  views->clear();
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node v = node[i];
    const std::string where = "views[" + std::to_string(i) + "].";
    if (!v.IsMap()) return Error(source, v, where + " must be a map");
    Status st = CheckKeys(source, v, where, {"rotation_deg", "tilt_deg"});
    RotaryView view;
    if (st.ok() && v["rotation_deg"]) {
      st = ReadDoubleIn(source, where + "rotation_deg", v["rotation_deg"], kRotationRange, &view.rotation_deg);
    }
    if (st.ok() && v["tilt_deg"]) st = ReadDoubleIn(source, where + "tilt_deg", v["tilt_deg"], kTiltRange, &view.tilt_deg);
    if (!st.ok()) return st;
    views->push_back(view);
  }
  return Status::Ok();
}

Status ParseClamps(const std::string& source, const YAML::Node& node, std::vector<ClampBox>* clamps) {
  using namespace yaml_fields;
  if (!node.IsSequence()) return Error(source, node, "clamps must be a list of {center_mm, size_mm}");
  clamps->clear();
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node c = node[i];
    const std::string where = "clamps[" + std::to_string(i) + "].";
    if (!c.IsMap()) return Error(source, c, where + " must be a map");
    Status st = CheckKeys(source, c, where, {"center_mm", "size_mm"});
    if (!st.ok()) return st;
    if (!c["center_mm"] || !c["size_mm"]) {
      return Error(source, c, where + "center_mm and " + where + "size_mm are required");
    }
    ClampBox box;
    st = ReadVector(source, where + "center_mm", c["center_mm"], 2, box.center_mm.data());
    if (st.ok()) st = ReadVector(source, where + "size_mm", c["size_mm"], 3, box.size_mm.data());
    if (!st.ok()) return st;
    for (int k = 0; k < 3; ++k) {
      if (!kClampSizeRange.Contains(box.size_mm[k])) {
        return Error(source, c["size_mm"],
                     FieldError(where + "size_mm[" + std::to_string(k) + "]", box.size_mm[k], kClampSizeRange));
      }
    }
    clamps->push_back(box);
  }
  return Status::Ok();
}

Status ParseObjects(const std::string& source, const YAML::Node& node, std::vector<SceneObject>* objects) {
  using namespace yaml_fields;
  if (!node.IsSequence()) return Error(source, node, "objects must be a list of {path, center_mm, rotation_deg, scale}");
  objects->clear();
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node o = node[i];
    const std::string where = "objects[" + std::to_string(i) + "].";
    if (!o.IsMap()) return Error(source, o, where + " must be a map");
    Status st = CheckKeys(source, o, where, {"path", "center_mm", "rotation_deg", "scale"});
    if (!st.ok()) return st;
    if (!o["path"] || !o["path"].IsScalar()) return Error(source, o, where + "path (a model file) is required");
    SceneObject object;
    object.path = o["path"].Scalar();
    if (o["center_mm"]) st = ReadVector(source, where + "center_mm", o["center_mm"], 2, object.center_mm.data());
    if (st.ok() && o["rotation_deg"]) st = ReadVector(source, where + "rotation_deg", o["rotation_deg"], 3, object.rotation_deg.data());
    if (st.ok() && o["scale"]) st = ReadDoubleIn(source, where + "scale", o["scale"], kScaleRange, &object.scale);
    if (!st.ok()) return st;
    objects->push_back(object);
  }
  return Status::Ok();
}

}  // namespace

const char* ToString(SensorKind kind) { return kind == SensorKind::kCamera ? "camera" : "profile"; }

bool FromString(const std::string& text, SensorKind* kind) {
  if (text == "profile") *kind = SensorKind::kProfile;
  else if (text == "camera") *kind = SensorKind::kCamera;
  else return false;
  return true;
}

bool SensorOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = "SensorOptions::" + message;
    return false;
  };
  if (!kPointsPerProfileRange.Contains(points_per_profile)) {
    return fail(FieldError("points_per_profile", points_per_profile, kPointsPerProfileRange));
  }
  for (const DoubleField& f : DoubleFields()) {
    if (!f.range.Contains(this->*f.member)) return fail(FieldError(f.name, this->*f.member, f.range));
  }
  if (depth_of_field_mm >= 2.0 * standoff_mm) {
    return fail(FieldError("depth_of_field_mm", depth_of_field_mm, Range{0, 2.0 * standoff_mm, true, true}) +
                " (below 2 * standoff_mm)");
  }
  // Noise or spikes beyond the measuring range are not a sensor: the points would land anywhere.
  if (range_sigma_mm >= depth_of_field_mm) {
    return fail(FieldError("range_sigma_mm", range_sigma_mm, Range{0, depth_of_field_mm, false, true}) +
                " (below depth_of_field_mm)");
  }
  if (speckle_max_mm > depth_of_field_mm) {
    return fail(FieldError("speckle_max_mm", speckle_max_mm, Range{0, depth_of_field_mm, true, false}) +
                " (at most depth_of_field_mm)");
  }
  if (speckle_min_mm > speckle_max_mm) {
    return fail(FieldError("speckle_min_mm", speckle_min_mm, Range{0, speckle_max_mm, true, false}) +
                " (at most speckle_max_mm)");
  }
  if (views.empty()) return fail("views is empty, must hold at least one view");
  if (kind == SensorKind::kCamera) {
    if (!kCameraPixelsRange.Contains(camera_columns)) return fail(FieldError("camera_columns", camera_columns, kCameraPixelsRange));
    if (!kCameraPixelsRange.Contains(camera_rows)) return fail(FieldError("camera_rows", camera_rows, kCameraPixelsRange));
    if (views.size() != 1 || views[0].rotation_deg != 0.0 || views[0].tilt_deg != 0.0) {
      return fail("views: a camera sees the scene in one view (views apply to the profile sensor)");
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (!kTableSizeRange.Contains(table_size_mm[k])) {
      return fail(FieldError("table_size_mm[" + std::to_string(k) + "]", table_size_mm[k], kTableSizeRange));
    }
  }
  if ((table_size_mm[0] > 0.0) != (table_size_mm[1] > 0.0)) return fail("table_size_mm: both sizes > 0, or both 0 (unbounded)");
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "].";
    if (!kScaleRange.Contains(objects[i].scale)) return fail(FieldError(where + "scale", objects[i].scale, kScaleRange));
    if (!objects[i].center_mm.allFinite() || !objects[i].rotation_deg.allFinite()) {
      return fail(where + "center_mm / rotation_deg must be finite");
    }
  }
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string where = "views[" + std::to_string(i) + "].";
    if (!kRotationRange.Contains(views[i].rotation_deg)) {
      return fail(FieldError(where + "rotation_deg", views[i].rotation_deg, kRotationRange));
    }
    if (!kTiltRange.Contains(views[i].tilt_deg)) return fail(FieldError(where + "tilt_deg", views[i].tilt_deg, kTiltRange));
  }
  for (size_t i = 0; i < clamps.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!kClampSizeRange.Contains(clamps[i].size_mm[k])) {
        return fail(FieldError("clamps[" + std::to_string(i) + "].size_mm[" + std::to_string(k) + "]",
                               clamps[i].size_mm[k], kClampSizeRange));
      }
    }
    if (!clamps[i].center_mm.allFinite()) return fail("clamps[" + std::to_string(i) + "].center_mm must be finite");
  }
  return true;
}

double RangeSigmaMm(const SensorOptions& options, double range_mm, double cos_incidence) {
  const double r = range_mm / options.standoff_mm;
  const double c = std::clamp(cos_incidence, 1e-6, 1.0);
  return options.range_sigma_mm * r * r * std::pow(c, -options.noise_incidence_exponent);
}

Status ParseSensorOptions(const std::string& yaml_text, const std::string& source, SensorOptions* options) {
  using namespace yaml_fields;
  YAML::Node root;
  Status st = LoadText(yaml_text, source, &root);
  if (!st.ok()) return st;
  SensorOptions parsed;
  if (root.IsNull()) {
    *options = parsed;
    return Status::Ok();
  }
  if (!root.IsMap()) return Error(source, root, "a sensor file must be a map of keys");
  std::vector<std::string> known = {"points_per_profile", "table", "views", "clamps", "kind", "camera_columns",
                                    "camera_rows", "camera_frame", "table_size_mm", "objects", "keep_all_clutter"};
  for (const DoubleField& f : DoubleFields()) known.push_back(f.name);
  st = CheckKeys(source, root, "", known);
  try {
    for (const DoubleField& f : DoubleFields()) {
      if (st.ok() && root[f.name]) st = ReadDoubleIn(source, f.name, root[f.name], f.range, &(parsed.*f.member));
    }
    if (st.ok() && root["points_per_profile"]) {
      st = ReadIntIn(source, "points_per_profile", root["points_per_profile"], kPointsPerProfileRange,
                     &parsed.points_per_profile);
    }
    if (st.ok() && root["table"]) st = ReadBool(source, "table", root["table"], &parsed.table);
    if (st.ok() && root["views"]) st = ParseViews(source, root["views"], &parsed.views);
    if (st.ok() && root["clamps"]) st = ParseClamps(source, root["clamps"], &parsed.clamps);
    if (st.ok() && root["kind"] && (!root["kind"].IsScalar() || !FromString(root["kind"].Scalar(), &parsed.kind))) {
      st = Error(source, root["kind"], "kind must be profile or camera");
    }
    if (st.ok() && root["camera_columns"]) {
      st = ReadIntIn(source, "camera_columns", root["camera_columns"], kCameraPixelsRange, &parsed.camera_columns);
    }
    if (st.ok() && root["camera_rows"]) st = ReadIntIn(source, "camera_rows", root["camera_rows"], kCameraPixelsRange, &parsed.camera_rows);
    if (st.ok() && root["camera_frame"]) st = ReadBool(source, "camera_frame", root["camera_frame"], &parsed.camera_frame);
    if (st.ok() && root["table_size_mm"]) st = ReadVector(source, "table_size_mm", root["table_size_mm"], 2, parsed.table_size_mm.data());
    if (st.ok() && root["objects"]) st = ParseObjects(source, root["objects"], &parsed.objects);
    if (st.ok() && root["keep_all_clutter"]) st = ReadBool(source, "keep_all_clutter", root["keep_all_clutter"], &parsed.keep_all_clutter);
  } catch (const YAML::Exception& e) {
    return Status::InvalidInput(source + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!st.ok()) return st;
  std::string error;
  if (!parsed.Check(&error)) return Status::InvalidInput(source + ": " + error);
  *options = parsed;
  return Status::Ok();
}

Status LoadSensorOptions(const std::string& path, SensorOptions* options) {
  std::string text;
  Status st = ReadFileBytes(path, &text);
  if (!st.ok()) return st;
  return ParseSensorOptions(text, path, options);
}

std::string SensorOptionsToYaml(const SensorOptions& o) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "points_per_profile" << YAML::Value << o.points_per_profile;
  for (const DoubleField& f : DoubleFields()) out << YAML::Key << f.name << YAML::Value << o.*f.member;
  out << YAML::Key << "table" << YAML::Value << o.table;
  out << YAML::Key << "views" << YAML::Value << YAML::BeginSeq;
  for (const RotaryView& v : o.views) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "rotation_deg" << YAML::Value << v.rotation_deg
        << YAML::Key << "tilt_deg" << YAML::Value << v.tilt_deg << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "clamps" << YAML::Value << YAML::BeginSeq;
  for (const ClampBox& c : o.clamps) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "center_mm" << YAML::Value << YAML::Flow
        << YAML::BeginSeq << c.center_mm.x() << c.center_mm.y() << YAML::EndSeq << YAML::Key << "size_mm"
        << YAML::Value << YAML::Flow << YAML::BeginSeq << c.size_mm.x() << c.size_mm.y() << c.size_mm.z()
        << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "kind" << YAML::Value << ToString(o.kind);
  out << YAML::Key << "camera_columns" << YAML::Value << o.camera_columns;
  out << YAML::Key << "camera_rows" << YAML::Value << o.camera_rows;
  out << YAML::Key << "camera_frame" << YAML::Value << o.camera_frame;
  out << YAML::Key << "table_size_mm" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.table_size_mm.x()
      << o.table_size_mm.y() << YAML::EndSeq;
  out << YAML::Key << "keep_all_clutter" << YAML::Value << o.keep_all_clutter;
  out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const SceneObject& s : o.objects) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "path" << YAML::Value << s.path << YAML::Key << "center_mm"
        << YAML::Value << YAML::Flow << YAML::BeginSeq << s.center_mm.x() << s.center_mm.y() << YAML::EndSeq
        << YAML::Key << "rotation_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << s.rotation_deg.x()
        << s.rotation_deg.y() << s.rotation_deg.z() << YAML::EndSeq << YAML::Key << "scale" << YAML::Value << s.scale
        << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace cadinspect
