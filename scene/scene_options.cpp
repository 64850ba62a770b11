// SceneOptions: the mode's names, Check, and the `scene:` section of a scan-setup YAML.
#include <yaml-cpp/yaml.h>

#include <functional>

#include "acquisition/yaml_fields.h"
#include "common/file_read.h"
#include "scene/scene_preprocessing.h"

namespace cadinspect {
namespace {

using yaml_fields::kInf;
using yaml_fields::Range;

// One key of a map: its reader into the options being parsed.
struct Key {
  std::string name;
  std::function<Status(const std::string& source, const std::string& where, const YAML::Node& node)> read;
};

Key Number(const std::string& name, double* v) {
  return {name, [=](const std::string& src, const std::string& where, const YAML::Node& n) {
            return yaml_fields::ReadDouble(src, where + name, n, v);
          }};
}
Key Integer(const std::string& name, int* v) {
  return {name, [=](const std::string& src, const std::string& where, const YAML::Node& n) {
            return yaml_fields::ReadIntIn(src, where + name, n, Range{-2e9, 2e9, false, false}, v);
          }};
}
Key Flag(const std::string& name, bool* v) {
  return {name, [=](const std::string& src, const std::string& where, const YAML::Node& n) {
            return yaml_fields::ReadBool(src, where + name, n, v);
          }};
}
Key Vector(const std::string& name, Eigen::Vector3d* v) {
  return {name, [=](const std::string& src, const std::string& where, const YAML::Node& n) {
            return yaml_fields::ReadVector(src, where + name, n, 3, v->data());
          }};
}
template <class E>
Key Enum(const std::string& name, E* v, const std::string& allowed) {
  return {name, [=](const std::string& src, const std::string& where, const YAML::Node& n) {
            if (!n.IsScalar() || !FromString(n.Scalar(), v)) {
              return yaml_fields::Error(src, n, where + name + " must be one of " + allowed);
            }
            return Status::Ok();
          }};
}

Status ReadMap(const std::string& source, const YAML::Node& map, const std::string& where, const std::vector<Key>& keys) {
  if (!map.IsMap()) return yaml_fields::Error(source, map, (where.empty() ? "scene" : where.substr(0, where.size() - 1)) + " must be a map");
  std::vector<std::string> names;
  for (const Key& k : keys) names.push_back(k.name);
  Status st = yaml_fields::CheckKeys(source, map, where, names);
  for (const Key& k : keys) {
    if (st.ok() && map[k.name]) st = k.read(source, where, map[k.name]);
  }
  return st;
}

Key Section(const std::string& name, std::vector<Key> keys) {
  return {name, [=](const std::string& src, const std::string& where, const YAML::Node& n) {
            return ReadMap(src, n, where + name + ".", keys);
          }};
}

}  // namespace

const char* ToString(SceneMode mode) {
  switch (mode) {
    case SceneMode::kAuto: return "auto";
    case SceneMode::kOn: return "on";
    case SceneMode::kOff: return "off";
  }
  return "auto";
}

bool FromString(const std::string& text, SceneMode* mode) {
  for (SceneMode m : {SceneMode::kAuto, SceneMode::kOn, SceneMode::kOff}) {
    if (text == ToString(m)) {
      *mode = m;
      return true;
    }
  }
  return false;
}

bool SceneOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "SceneOptions::" + m;
    return false;
  };
  if (!(auto_extent_ratio >= 1.0)) return fail("auto_extent_ratio = " + std::to_string(auto_extent_ratio) + ", must be >= 1");
  if (!(sigma_mm >= 0.0) || !std::isfinite(sigma_mm)) return fail("sigma_mm = " + std::to_string(sigma_mm) + ", must be >= 0");
  if (!(search_voxel_ratio > 0.0 && search_voxel_ratio <= 0.5)) {
    return fail("search_voxel_ratio = " + std::to_string(search_voxel_ratio) + ", must be in (0, 0.5]");
  }
  if (!(min_search_voxel_spacings >= 1.0)) {
    return fail("min_search_voxel_spacings = " + std::to_string(min_search_voxel_spacings) + ", must be >= 1");
  }
  return noise.Check(error) && crop.Check(error) && support_plane.Check(error) && statistical_outliers.Check(error) &&
         radius_outliers.Check(error) && clusters.Check(error);
}

Status ParseSceneOptions(const std::string& yaml_text, const std::string& source, SceneOptions* options) {
  YAML::Node root;
  Status st = yaml_fields::LoadText(yaml_text, source, &root);
  if (!st.ok()) return st;
  SceneOptions o = *options;
  if (root.IsNull()) return Status::Ok();
  if (!root.IsMap()) return yaml_fields::Error(source, root, "a scan-setup file must be a map of sections");
  st = yaml_fields::CheckKeys(source, root, "", {"scene"});
  if (!st.ok()) return st;
  if (!root["scene"]) return Status::Ok();
  const std::vector<Key> keys = {
      Enum("mode", &o.mode, "auto, on, off"),
      Number("auto_extent_ratio", &o.auto_extent_ratio),
      Number("sigma_mm", &o.sigma_mm),
      Number("search_voxel_ratio", &o.search_voxel_ratio),
      Number("min_search_voxel_spacings", &o.min_search_voxel_spacings),
      Section("noise", {Integer("sample_size", &o.noise.sample_size), Integer("neighbours", &o.noise.neighbours)}),
      Section("crop", {Enum("shape", &o.crop.shape, "none, box, sphere, cylinder"),
                       Enum("frame", &o.crop.frame, "scan, cad"), Vector("min_mm", &o.crop.min_mm),
                       Vector("max_mm", &o.crop.max_mm), Vector("center_mm", &o.crop.center_mm),
                       Number("radius_mm", &o.crop.radius_mm), Vector("axis", &o.crop.axis),
                       Number("length_mm", &o.crop.length_mm)}),
      Section("support_plane",
              {Flag("enabled", &o.support_plane.enabled), Integer("max_planes", &o.support_plane.max_planes),
               Number("distance_sigmas", &o.support_plane.distance_sigmas),
               Flag("remove_behind", &o.support_plane.remove_behind),
               Number("max_normal_angle_deg", &o.support_plane.max_normal_angle_deg),
               Number("min_span_ratio", &o.support_plane.min_span_ratio)}),
      Section("statistical_outliers",
              {Flag("enabled", &o.statistical_outliers.enabled),
               Integer("neighbours", &o.statistical_outliers.neighbours),
               Number("sigmas", &o.statistical_outliers.sigmas)}),
      Section("radius_outliers",
              {Flag("enabled", &o.radius_outliers.enabled),
               Number("radius_spacings", &o.radius_outliers.radius_spacings),
               Integer("min_neighbours", &o.radius_outliers.min_neighbours)}),
      Section("clusters", {Flag("enabled", &o.clusters.enabled),
                           Number("tolerance_voxels", &o.clusters.tolerance_voxels),
                           Number("min_extent_ratio", &o.clusters.min_extent_ratio)}),
  };
  try {
    st = ReadMap(source, root["scene"], "", keys);
  } catch (const YAML::Exception& e) {
    return Status::InvalidInput(source + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!st.ok()) return st;
  std::string error;
  if (!o.Check(&error)) return Status::InvalidInput(source + ": scene: " + error);
  *options = o;
  return Status::Ok();
}

Status LoadSceneOptions(const std::string& path, SceneOptions* options) {
  std::string text;
  Status st = ReadFileBytes(path, &text);
  if (!st.ok()) return st;
  return ParseSceneOptions(text, path, options);
}

}  // namespace cadinspect
