#pragma once
// The geometry of a simulated scan: rotary-table views, gantry passes and profiles, the laser
// rays of a profile, the detector position, and the fixture (table plane, clamp boxes). No
// physics here: simulator.cpp casts the rays. Frames as in sensor_options.h.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "acquisition/sensor_options.h"
#include "cad/closest_point.h"
#include "cad/mesh.h"
#include "common/rigid_transform.h"
#include "common/status.h"

namespace cadinspect {

// A model standing on the table (SceneObject), scaled, with its ray index.
struct FixtureObject {
  std::shared_ptr<const Mesh> mesh;        // in the object's own frame, scale applied
  std::shared_ptr<const MeshIndex> index;  // on mesh
  RigidTransform scan_from_object;
};

// Table plane, clamp boxes and other models, in the scan frame (they ride on the rotary table
// with the part).
struct Fixture {
  bool table = false;
  double table_z_mm = 0.0;                  // the table's top face is z = table_z_mm, normal +z
  // Half the table top's extent in x and y about the machine origin, mm (0: unbounded).
  Eigen::Vector2d table_half_size_mm = Eigen::Vector2d::Zero();
  std::vector<Eigen::AlignedBox3d> clamps;  // axis-aligned in the scan frame
  std::vector<FixtureObject> objects;

  // First hit of origin + t * direction (unit) with t in (t_min, t_max): t and the outward
  // unit normal there. False when nothing is hit.
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                 double t_max, double* t, Eigen::Vector3d* normal) const;
  bool empty() const { return !table && clamps.empty() && objects.empty(); }
};

// One rotary-table orientation and its gantry passes, in that view's machine frame.
struct ViewPlan {
  RigidTransform scan_from_machine;  // inverse rotary-table motion: maps view points to the scan frame
  RigidTransform cad_from_machine;
  Eigen::Vector3d scan_dir = Eigen::Vector3d::UnitY();     // machine frame, unit
  Eigen::Vector3d profile_dir = Eigen::Vector3d::UnitX();  // machine frame, unit
  double sensor_z_mm = 0.0;    // height of the laser origin
  double scan_start_mm = 0.0;  // scan-direction coordinate of profile 0
  double profile_step_mm = 0.0;
  int num_profiles = 0;        // per pass
  std::vector<double> pass_offsets_mm;  // profile-direction coordinate of each pass
};

// A profile to shoot: its view, pass and index along the pass.
struct ProfileJob {
  int view = 0;
  int pass = 0;
  int profile = 0;
};

// A camera-like sensor (SensorKind::kCamera): one view, one profile job per pixel row.
struct CameraPlan {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // centre of projection, machine frame
  // Columns: the camera's x (right), y (down), z (optical axis) in the machine frame.
  Eigen::Matrix3d machine_from_camera = Eigen::Matrix3d::Identity();
  double focal_px = 1.0;  // focal length in pixels
  int columns = 0, rows = 0;
};

struct ScanPlan {
  std::vector<ViewPlan> views;
  bool camera = false;  // rays from camera_plan instead of a gantry's profiles
  CameraPlan camera_plan;
  std::vector<ProfileJob> jobs;  // every profile of every pass of every view, in scan order
  Fixture fixture;
  int points_per_profile = 0;
  double half_fov_rad = 0.0;
  double baseline_mm = 0.0;

  int num_passes() const;
  // Laser origin of a profile, machine frame of its view.
  Eigen::Vector3d LaserOrigin(const ProfileJob& job) const;
  // Detector position for a laser origin (machine frame).
  Eigen::Vector3d Detector(const ProfileJob& job, const Eigen::Vector3d& laser_origin) const;
  // Unit direction of ray `sample` (0 .. points_per_profile - 1) of a profile, machine frame.
  Eigen::Vector3d RayDirection(const ProfileJob& job, int sample) const;
};

// Work bounds of a scan plan, checked before its profiles are laid out: a sensor file with
// profile_step_mm: 1e-5 asks for tens of millions of profiles (and gigabytes), and
// points_per_profile multiplies the rays. The defaults allow ~100 times the rays of a
// million-point scan.
struct ScanPlanLimits {
  // Most profiles over every view and pass (bookkeeping ~0.2 kB each before a ray is cast), > 0.
  int64_t max_profiles = 2'000'000;
  // Most rays, profiles x points_per_profile (~1 us of one core each, ~0.2 kB per return), > 0.
  int64_t max_rays = 200'000'000;
  bool Check(std::string* error) const;
};

// kInvalidInput naming the sensor keys (profile_step_mm, scan_margin_mm, points_per_profile,
// views; camera_columns/rows for a camera) when the scan of mesh at scan_from_cad would exceed
// limits. From the part's extent alone: nothing of the plan is allocated. Call it before
// BuildScanPlan, which lays out whatever it is given.
Status CheckScanPlanSize(const SensorOptions& sensor, const Mesh& mesh, const RigidTransform& scan_from_cad,
                         const ScanPlanLimits& limits);

// Lays out the scan of a part whose tessellation is mesh (CAD frame) placed at scan_from_cad:
// for each view, the part's footprint (plus scan_margin_mm) is covered by passes along the
// scan direction, the sensor height puts the stand-off at the part's mid-height, and the
// fixture is placed under the part's lowest point of view 0 with the clamps and the other
// models (object_meshes, parallel to sensor.objects, each set down on the table) around the
// footprint centre. A camera (sensor.kind) instead looks at the table point below the machine
// origin from standoff_mm away, one job per pixel row. *status: why an object cannot be used.
ScanPlan BuildScanPlan(const SensorOptions& sensor, const Mesh& mesh, const RigidTransform& scan_from_cad,
                       const std::vector<std::shared_ptr<const Mesh>>& object_meshes = {},
                       Status* status = nullptr);

}  // namespace cadinspect
