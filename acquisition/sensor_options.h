#pragma once
// The simulated laser profile sensor, its gantry motion, rotary-table views, error model and
// fixture ("Visual system for fast and automated inspection of 3D parts" §3: synchronised scanning,
// profile sensor moved by a CMM gantry; error sources from "Design and analysis of a 3D laser
// scanner" and "Numerically Controlled Machining From Three Dimensional Machine Vision Data" §1.2;
// see docs/references.md). Loadable from YAML (sensor.yaml).
//
// Frames. The machine (gantry) frame has z up; the sensor looks down along -z and its laser
// fans in the x-z plane (the profile direction is x), the gantry moves it along the scan
// direction in the x-y plane. The triangulation baseline lies in the profile plane (as in the
// synchronised-scanning geometry of paper 002 Fig. 1): the detector sits at the laser origin
// + baseline_mm * profile direction. The scan frame is the machine frame of view 0: points of
// every rotary-table view are mapped back into it with the (known) table angle.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/status.h"

namespace cadinspect {

// One orientation of the rotary (tilting) table that carries the part and its fixture.
struct RotaryView {
  double rotation_deg = 0.0;  // about the table's vertical axis through the part centre, degrees
  double tilt_deg = 0.0;      // then about the machine x axis through the part centre, degrees, |tilt| <= 60
};

// What kind of sensor is simulated.
enum class SensorKind {
  kProfile,  // a laser profile sensor moved by a gantry over the part (the default)
  kCamera,   // a fixed camera-like sensor (time of flight, stereo, structured light) seeing the
             // whole scene: one ray per pixel from one centre of projection
};
const char* ToString(SensorKind kind);  // "profile", "camera"
bool FromString(const std::string& text, SensorKind* kind);

// Another model standing on the table near the part (a neighbouring part, a fixture): it
// returns clutter and casts shadows. The caller reads the model (SimulationOptions::object_meshes).
struct SceneObject {
  std::string path;  // CAD or mesh file, as given (relative paths: to the sensor file's folder)
  // x, y of its footprint centre on the table relative to the part's footprint centre, mm.
  Eigen::Vector2d center_mm = Eigen::Vector2d::Zero();
  // XYZ Euler angles (R = Rz Ry Rx) it is turned by before it is set down on the table, degrees.
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();
  // Uniform scale of the model, > 0.
  double scale = 1.0;
};

// An axis-aligned clamp box standing on the table, placed in the table frame relative to the
// part's footprint centre (x, y in mm); it casts clutter points and shadows.
struct ClampBox {
  Eigen::Vector2d center_mm = Eigen::Vector2d::Zero();     // x, y of the box centre on the table, mm
  Eigen::Vector3d size_mm = Eigen::Vector3d(10, 10, 10);   // extent along x, y, z, mm, each > 0
};

struct SensorOptions {
  SensorKind kind = SensorKind::kProfile;
  // --- optics ---
  // Laser samples per profile (rays of one fan), >= 2.
  int points_per_profile = 400;
  // Full fan angle of the profile in the x-z plane, degrees, in (0, 120].
  double field_of_view_deg = 30.0;
  // Range (distance along the ray) at the middle of the depth of field, mm, > 0.
  double standoff_mm = 150.0;
  // Measured ranges lie in standoff_mm +- depth_of_field_mm / 2, mm, in (0, 2 * standoff_mm).
  double depth_of_field_mm = 80.0;
  // Laser-to-detector distance along the profile direction, mm, >= 0 (0: no triangulation
  // occlusion).
  double baseline_mm = 40.0;

  // --- camera (kind: camera) ---
  // The camera looks at the table point below the machine origin from standoff_mm away;
  // field_of_view_deg is its horizontal field of view (the vertical one follows from the
  // pixel grid); points_per_profile, the gantry motion and the views do not apply.
  // Pixels per row and rows, >= 2 each.
  int camera_columns = 320;
  int camera_rows = 240;
  // Optical axis from vertical, turned about the machine x axis, degrees, in [0, 80].
  double camera_tilt_deg = 0.0;
  // Write the points in the camera frame (x right, y down, z along the optical axis, origin at
  // the centre of projection) instead of the machine frame.
  bool camera_frame = false;
  // Probability that a pixel beside a depth jump returns a range between the two surfaces (a
  // time-of-flight camera's mixed pixels), in [0, 1]; such points count as speckle.
  double mixed_pixel_probability = 0.0;

  // --- gantry motion ---
  // Scan direction in the machine x-y plane: angle from +y, counter-clockwise seen from +z,
  // degrees, in [-360, 360]. The profile direction is the scan direction turned by -90 deg.
  double scan_direction_deg = 0.0;
  // Distance between successive profiles along the scan direction, mm, > 0.
  double profile_step_mm = 0.5;
  // Fraction of the swath width (at stand-off) shared by neighbouring passes, in [0, 0.9].
  double pass_overlap = 0.2;
  // Extra scanned border around the part's footprint, mm, >= 0.
  double scan_margin_mm = 5.0;
  // Rotary-table orientations; every view is a full set of passes. At least one.
  std::vector<RotaryView> views = {RotaryView{}};

  // --- error model ---
  // Range noise sigma along the ray at range standoff_mm and normal incidence, mm, in
  // [0, depth_of_field_mm) (0.025 mm: the sensor class of the inspection paper). Grows as
  // (range / standoff)^2 (triangulation) and as cos(incidence)^-noise_incidence_exponent.
  double range_sigma_mm = 0.025;
  // Exponent of the incidence growth of sigma, in [0, 4]. With 1 the noise measured along the
  // surface normal is independent of the incidence angle.
  double noise_incidence_exponent = 1.0;
  // Rays meeting a surface at more than this angle from its normal return nothing, degrees,
  // in (0, 90].
  double max_incidence_deg = 75.0;
  // Probability that a valid return is lost anyway (dark or specular spot), in [0, 1).
  double dropout_probability = 0.0;
  // Total fraction of spurious points (speckle spikes, multipath, fixture clutter) among all
  // points written, in [0, 0.8] (0: fixture returns are all thinned away).
  double outlier_fraction = 0.0;
  // At most this share of the outliers are fixture returns (table, clamps); fixture returns
  // beyond it are thinned and speckle/multipath make up the rest, in [0, 1].
  double clutter_share = 0.5;
  // Speckle spikes move the point along the ray by a magnitude uniform in
  // [speckle_min_mm, speckle_max_mm] and a random sign, mm, 0 < min <= max <= depth_of_field_mm.
  double speckle_min_mm = 0.5;
  double speckle_max_mm = 5.0;
  // Share of the spurious surface outliers that are multipath where a concave neighbour
  // makes one possible (the rest are speckle spikes), in [0, 1].
  double multipath_share = 0.3;
  // A specular reflection of the spot reaching another part surface within this distance can
  // produce a multipath point, mm, > 0.
  double multipath_max_distance_mm = 15.0;

  // --- fixture ---
  // A table plane under the part (touching its lowest point in view 0) returns clutter.
  bool table = true;
  // Size of the table top in x and y, centred on the machine origin, mm (0 x 0: unbounded).
  Eigen::Vector2d table_size_mm = Eigen::Vector2d::Zero();
  // Clamp boxes standing on the table.
  std::vector<ClampBox> clamps;
  // Other models standing on the table.
  std::vector<SceneObject> objects;
  // Keep every fixture and object return (a scene): none is thinned, and outlier_fraction
  // counts only the speckle and multipath points that replace part returns.
  bool keep_all_clutter = false;

  bool Check(std::string* error) const;
};

// Range-noise sigma along the ray, mm, at range_mm and cos_incidence (in (0, 1]) for these
// options: range_sigma_mm * (range_mm / standoff_mm)^2 * cos_incidence^-noise_incidence_exponent.
double RangeSigmaMm(const SensorOptions& options, double range_mm, double cos_incidence);

// Parses sensor YAML text (all keys optional, defaults above; unknown keys, wrong types and
// out-of-range values are errors naming the key, the allowed range and the source).
// Layout: flat keys of SensorOptions plus `views: [{rotation_deg, tilt_deg}]`,
// `clamps: [{center_mm: [x, y], size_mm: [sx, sy, sz]}]`, `table_size_mm: [x, y]` and
// `objects: [{path, center_mm: [x, y], rotation_deg: [rx, ry, rz], scale}]`. kInvalidInput on any error.
Status ParseSensorOptions(const std::string& yaml_text, const std::string& source_name,
                          SensorOptions* options);
// Reads and parses a sensor YAML file (source name = path).
Status LoadSensorOptions(const std::string& path, SensorOptions* options);
// YAML text of options that ParseSensorOptions reads back to the same values.
std::string SensorOptionsToYaml(const SensorOptions& options);

}  // namespace cadinspect
