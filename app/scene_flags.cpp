#include "app/scene_flags.h"

#include <CLI/CLI.hpp>

#include <sstream>
#include <vector>

#include "common/text_parse.h"
#include "scene/scene_preprocessing.h"

namespace cadinspect {
namespace {

// Comma-separated finite numbers, exactly `count` of them.
bool ParseList(const std::string& text, size_t count, std::vector<double>* out) {
  out->clear();
  std::stringstream in(text);
  std::string token;
  while (std::getline(in, token, ',')) {
    double v = 0.0;
    if (!ParseDoubleToken(Trim(token), &v) || !std::isfinite(v)) return false;
    out->push_back(v);
  }
  return out->size() == count;
}

bool OnOff(const std::string& text, bool* value) {
  if (text == "on") *value = true;
  else if (text == "off") *value = false;
  else return false;
  return true;
}

}  // namespace

void AddSceneFlags(CLI::App& app, SceneFlags* f) {
  app.add_option("--setup", f->setup_path, "scan-setup YAML whose scene: section configures the scene stage");
  app.add_option("--scene", f->mode, "scene stage: auto (a scan much larger than the CAD), on, off");
  app.add_option("--sigma", f->sigma_mm, "the scan's noise sigma, mm (default: estimated from local fits)");
  app.add_option("--crop-box", f->crop_box, "keep points in the box x0,y0,z0,x1,y1,z1 (mm)");
  app.add_option("--crop-sphere", f->crop_sphere, "keep points in the sphere cx,cy,cz,r (mm)");
  app.add_option("--crop-cylinder", f->crop_cylinder, "keep points in the cylinder cx,cy,cz,ax,ay,az,r,length (mm; length 0: unbounded)");
  app.add_option("--crop-frame", f->crop_frame, "frame of the crop: scan, or cad (applied at the found pose)");
  app.add_option("--support-plane", f->support_plane, "remove the support plane (table): on, off");
  app.add_option("--outliers", f->outliers, "outlier removal in a scene: none, statistical, radius, both");
  app.add_option("--clusters", f->clusters, "leave out clusters too small for the part: on, off");
}

Status ApplySceneFlags(const SceneFlags& f, SceneOptions* o) {
  if (!f.setup_path.empty()) {
    Status st = LoadSceneOptions(f.setup_path, o);
    if (!st.ok()) return st;
  }
  if (!f.mode.empty() && !FromString(f.mode, &o->mode)) {
    return Status::InvalidArgument("--scene " + f.mode + ": must be auto, on or off");
  }
  if (f.sigma_mm < 0.0 || !std::isfinite(f.sigma_mm)) return Status::InvalidArgument("--sigma must be >= 0");
  if (f.sigma_mm > 0.0) o->sigma_mm = f.sigma_mm;
  const int crops = !f.crop_box.empty() + !f.crop_sphere.empty() + !f.crop_cylinder.empty();
  if (crops > 1) return Status::InvalidArgument("--crop-box, --crop-sphere and --crop-cylinder: give one");
  std::vector<double> v;
  if (!f.crop_box.empty()) {
    if (!ParseList(f.crop_box, 6, &v)) return Status::InvalidArgument("--crop-box '" + f.crop_box + "': must be x0,y0,z0,x1,y1,z1 (mm)");
    o->crop.shape = CropShape::kBox;
    o->crop.min_mm = Eigen::Vector3d(v[0], v[1], v[2]).cwiseMin(Eigen::Vector3d(v[3], v[4], v[5]));
    o->crop.max_mm = Eigen::Vector3d(v[0], v[1], v[2]).cwiseMax(Eigen::Vector3d(v[3], v[4], v[5]));
  }
  if (!f.crop_sphere.empty()) {
    if (!ParseList(f.crop_sphere, 4, &v) || !(v[3] > 0.0)) {
      return Status::InvalidArgument("--crop-sphere '" + f.crop_sphere + "': must be cx,cy,cz,r (mm, r > 0)");
    }
    o->crop.shape = CropShape::kSphere;
    o->crop.center_mm = Eigen::Vector3d(v[0], v[1], v[2]);
    o->crop.radius_mm = v[3];
  }
  if (!f.crop_cylinder.empty()) {
    if (!ParseList(f.crop_cylinder, 8, &v) || !(v[6] > 0.0) || v[7] < 0.0 || Eigen::Vector3d(v[3], v[4], v[5]).norm() == 0.0) {
      return Status::InvalidArgument("--crop-cylinder '" + f.crop_cylinder +
                                     "': must be cx,cy,cz,ax,ay,az,r,length (mm, axis non-zero, r > 0, length >= 0)");
    }
    o->crop.shape = CropShape::kCylinder;
    o->crop.center_mm = Eigen::Vector3d(v[0], v[1], v[2]);
    o->crop.axis = Eigen::Vector3d(v[3], v[4], v[5]);
    o->crop.radius_mm = v[6];
    o->crop.length_mm = v[7];
  }
  if (!f.crop_frame.empty() && !FromString(f.crop_frame, &o->crop.frame)) {
    return Status::InvalidArgument("--crop-frame " + f.crop_frame + ": must be scan or cad");
  }
  if (!f.support_plane.empty() && !OnOff(f.support_plane, &o->support_plane.enabled)) {
    return Status::InvalidArgument("--support-plane " + f.support_plane + ": must be on or off");
  }
  if (!f.clusters.empty() && !OnOff(f.clusters, &o->clusters.enabled)) {
    return Status::InvalidArgument("--clusters " + f.clusters + ": must be on or off");
  }
  if (!f.outliers.empty()) {
    if (f.outliers != "none" && f.outliers != "statistical" && f.outliers != "radius" && f.outliers != "both") {
      return Status::InvalidArgument("--outliers " + f.outliers + ": must be none, statistical, radius or both");
    }
    o->statistical_outliers.enabled = f.outliers == "statistical" || f.outliers == "both";
    o->radius_outliers.enabled = f.outliers == "radius" || f.outliers == "both";
  }
  std::string error;
  if (!o->Check(&error)) return Status::InvalidArgument(error);
  return Status::Ok();
}

}  // namespace cadinspect
