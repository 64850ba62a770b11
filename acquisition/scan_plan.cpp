#include "acquisition/scan_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace cadinspect {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Slab test; the normal is that of the slab the ray enters last.
bool IntersectBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double t_min, double t_max, double* t, Eigen::Vector3d* normal) {
  double enter = -std::numeric_limits<double>::infinity();
  double exit = std::numeric_limits<double>::infinity();
  int enter_axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < box.min()[k] || o[k] > box.max()[k]) return false;
      continue;
    }
    double a = (box.min()[k] - o[k]) / d[k];
    double b = (box.max()[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    if (a > enter) {
      enter = a;
      enter_axis = k;
    }
    exit = std::min(exit, b);
  }
  // A ray starting inside the box (enter <= t_min) does not hit its outside.
  if (enter_axis < 0 || enter > exit || enter <= t_min || enter >= t_max) return false;
  *t = enter;
  *normal = Eigen::Vector3d::Zero();
  (*normal)[enter_axis] = d[enter_axis] > 0 ? -1.0 : 1.0;
  return true;
}

}  // namespace

bool Fixture::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
                        double* t, Eigen::Vector3d* normal) const {
  bool found = false;
  double best = t_max;
  if (table && d.z() < 0.0 && o.z() > table_z_mm) {
    const double tt = (table_z_mm - o.z()) / d.z();
    const Eigen::Vector3d p = o + tt * d;
    const bool on_top = table_half_size_mm.x() <= 0.0 ||
                        (std::abs(p.x()) <= table_half_size_mm.x() && std::abs(p.y()) <= table_half_size_mm.y());
    if (on_top && tt > t_min && tt < best) {
      best = tt;
      *normal = Eigen::Vector3d::UnitZ();
      found = true;
    }
  }
  for (const FixtureObject& object : objects) {
    const RigidTransform object_from_scan = object.scan_from_object.Inverse();
    const RayHit hit = object.index->Intersect(object_from_scan * o, object_from_scan.Rotate(d), t_min, best);
    if (hit.found() && hit.t < best) {
      best = hit.t;
      *normal = object.scan_from_object.Rotate(object.mesh->TriangleNormal(static_cast<size_t>(hit.triangle)));
      found = true;
    }
  }
  for (const Eigen::AlignedBox3d& box : clamps) {
    double tt = 0.0;
    Eigen::Vector3d n;
    if (IntersectBox(box, o, d, t_min, best, &tt, &n)) {
      best = tt;
      *normal = n;
      found = true;
    }
  }
  if (found) *t = best;
  return found;
}

int ScanPlan::num_passes() const {
  int n = 0;
  for (const ViewPlan& v : views) n += static_cast<int>(v.pass_offsets_mm.size());
  return n;
}

Eigen::Vector3d ScanPlan::LaserOrigin(const ProfileJob& job) const {
  if (camera) return camera_plan.centre;
  const ViewPlan& v = views[static_cast<size_t>(job.view)];
  const double s = v.scan_start_mm + job.profile * v.profile_step_mm;
  const double p = v.pass_offsets_mm[static_cast<size_t>(job.pass)];
  return s * v.scan_dir + p * v.profile_dir + v.sensor_z_mm * Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d ScanPlan::Detector(const ProfileJob& job, const Eigen::Vector3d& laser_origin) const {
  if (camera) return laser_origin + baseline_mm * camera_plan.machine_from_camera.col(0);
  return laser_origin + baseline_mm * views[static_cast<size_t>(job.view)].profile_dir;
}

Eigen::Vector3d ScanPlan::RayDirection(const ProfileJob& job, int sample) const {
  if (camera) {
    const CameraPlan& c = camera_plan;
    const Eigen::Vector3d pixel((sample + 0.5 - 0.5 * c.columns) / c.focal_px, (job.profile + 0.5 - 0.5 * c.rows) / c.focal_px, 1.0);
    return (c.machine_from_camera * pixel).normalized();
  }
  const ViewPlan& v = views[static_cast<size_t>(job.view)];
  const double f = points_per_profile > 1 ? static_cast<double>(sample) / (points_per_profile - 1) : 0.5;
  const double angle = -half_fov_rad + 2.0 * half_fov_rad * f;
  return (std::sin(angle) * v.profile_dir - std::cos(angle) * Eigen::Vector3d::UnitZ()).normalized();
}

namespace {

// Places the other models: each turned, scaled and set down on the table with its footprint
// centre at centre + center_mm.
Status PlaceObjects(const SensorOptions& sensor, const std::vector<std::shared_ptr<const Mesh>>& meshes,
                    const Eigen::Vector3d& centre, Fixture* fixture) {
  if (meshes.size() != sensor.objects.size()) {
    return Status::InvalidInput(std::to_string(sensor.objects.size()) + " objects in the sensor options but " +
                                std::to_string(meshes.size()) + " models given");
  }
  for (size_t k = 0; k < meshes.size(); ++k) {
    const SceneObject& spec = sensor.objects[k];
    if (!meshes[k] || meshes[k]->num_triangles() == 0) {
      return Status::InvalidInput("objects[" + std::to_string(k) + "] (" + spec.path + "): the model has no triangles");
    }
    auto scaled = std::make_shared<Mesh>(*meshes[k]);
    for (Eigen::Vector3d& v : scaled->vertices) v *= spec.scale;
    const Eigen::Matrix3d r = RigidTransform::FromTranslationEulerDeg(Eigen::Vector3d::Zero(), spec.rotation_deg).rotation();
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : scaled->vertices) box.extend(r * v);
    const Eigen::Vector3d foot(box.center().x(), box.center().y(), box.min().z());
    const Eigen::Vector3d target(centre.x() + spec.center_mm.x(), centre.y() + spec.center_mm.y(), fixture->table_z_mm);
    Status st;
    std::unique_ptr<MeshIndex> index = MeshIndex::Build(*scaled, &st);
    if (!index || !st.ok()) return Status::InvalidInput("objects[" + std::to_string(k) + "] (" + spec.path + "): " + st.message());
    FixtureObject object;
    object.scan_from_object = RigidTransform(r, target - foot);
    object.index = std::move(index);
    object.mesh = std::move(scaled);
    fixture->objects.push_back(std::move(object));
  }
  return Status::Ok();
}

// The camera at standoff_mm from the table point below the machine origin, its optical axis
// turned from vertical about the machine x axis by camera_tilt_deg.
CameraPlan PlaceCamera(const SensorOptions& sensor, double table_z_mm) {
  CameraPlan c;
  const double t = sensor.camera_tilt_deg * kDegToRad;
  const Eigen::Vector3d forward(0.0, std::sin(t), -std::cos(t));
  const Eigen::Vector3d right = Eigen::Vector3d::UnitX();
  c.machine_from_camera.col(0) = right;
  c.machine_from_camera.col(1) = forward.cross(right);
  c.machine_from_camera.col(2) = forward;
  c.centre = Eigen::Vector3d(0.0, 0.0, table_z_mm) - sensor.standoff_mm * forward;
  c.columns = sensor.camera_columns;
  c.rows = sensor.camera_rows;
  c.focal_px = 0.5 * c.columns / std::tan(0.5 * sensor.field_of_view_deg * kDegToRad);
  return c;
}

// The part's vertices in the scan frame (view 0) and their bounding box.
Eigen::AlignedBox3d PartInScan(const Mesh& mesh, const RigidTransform& scan_from_cad, std::vector<Eigen::Vector3d>* in_scan) {
  in_scan->clear();
  in_scan->reserve(mesh.vertices.size());
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    in_scan->push_back(scan_from_cad * v);
    box.extend(in_scan->back());
  }
  return box;
}

// Where the part lies in one gantry view: the view's table motion and the part's extent (plus
// scan_margin_mm) along the scan and profile directions and in height, machine frame.
struct ViewExtent {
  RigidTransform machine_from_scan;
  Eigen::Vector3d scan_dir, profile_dir;  // machine frame, unit
  double s_lo = 0.0, s_hi = 0.0, p_lo = 0.0, p_hi = 0.0, z_lo = 0.0, z_hi = 0.0;
  // Counts in double: before the limits are checked they may not fit an int.
  double passes = 0.0;
  double profiles_per_pass = 0.0;
};

ViewExtent MeasureView(const SensorOptions& sensor, const std::vector<Eigen::Vector3d>& in_scan,
                       const Eigen::Vector3d& centre, const RotaryView& view) {
  ViewExtent e;
  const double a = sensor.scan_direction_deg * kDegToRad;
  e.scan_dir = Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0);
  e.profile_dir = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);  // scan_dir turned by -90 deg
  // The table turns about its vertical axis through the footprint centre, then tilts about
  // the machine x axis through the same point.
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(view.tilt_deg * kDegToRad, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(view.rotation_deg * kDegToRad, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  e.machine_from_scan = RigidTransform(r, centre - r * centre);
  e.s_lo = e.p_lo = e.z_lo = std::numeric_limits<double>::infinity();
  e.s_hi = e.p_hi = e.z_hi = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : in_scan) {
    const Eigen::Vector3d m = e.machine_from_scan * v;
    e.s_lo = std::min(e.s_lo, m.dot(e.scan_dir));
    e.s_hi = std::max(e.s_hi, m.dot(e.scan_dir));
    e.p_lo = std::min(e.p_lo, m.dot(e.profile_dir));
    e.p_hi = std::max(e.p_hi, m.dot(e.profile_dir));
    e.z_lo = std::min(e.z_lo, m.z());
    e.z_hi = std::max(e.z_hi, m.z());
  }
  e.s_lo -= sensor.scan_margin_mm;
  e.s_hi += sensor.scan_margin_mm;
  e.p_lo -= sensor.scan_margin_mm;
  e.p_hi += sensor.scan_margin_mm;
  const double swath_mm = 2.0 * sensor.standoff_mm * std::tan(0.5 * sensor.field_of_view_deg * kDegToRad);
  const double pass_spacing_mm = swath_mm * (1.0 - sensor.pass_overlap);
  const double width = e.p_hi - e.p_lo;
  e.passes = width <= swath_mm ? 1.0 : std::ceil((width - swath_mm) / pass_spacing_mm) + 1.0;
  e.profiles_per_pass = std::floor((e.s_hi - e.s_lo) / sensor.profile_step_mm) + 1.0;
  return e;
}

// count: of what (profiles or rays), at least that many when views remain uncounted.
Status OverLimit(double count, const char* what, bool at_least, const std::string& detail, const char* limit_name,
                 int64_t limit, const char* remedy) {
  char text[640];
  std::snprintf(text, sizeof(text), "the scan plan needs %s%.3g %s (%s), more than ScanPlanLimits::%s = %lld; %s",
                at_least ? "at least " : "", count, what, detail.c_str(), limit_name, static_cast<long long>(limit),
                remedy);
  return Status::InvalidInput(text);
}

}  // namespace

bool ScanPlanLimits::Check(std::string* error) const {
  std::string m;
  if (!(max_profiles > 0 && max_profiles <= std::numeric_limits<int>::max())) {
    m = "ScanPlanLimits::max_profiles = " + std::to_string(max_profiles) + ", must be in [1, 2^31 - 1]";
  } else if (!(max_rays > 0)) {
    m = "ScanPlanLimits::max_rays = " + std::to_string(max_rays) + ", must be > 0";
  }
  if (m.empty()) return true;
  if (error) *error = m;
  return false;
}

Status CheckScanPlanSize(const SensorOptions& sensor, const Mesh& mesh, const RigidTransform& scan_from_cad,
                         const ScanPlanLimits& limits) {
  if (sensor.kind == SensorKind::kCamera) {
    const double rays = static_cast<double>(sensor.camera_columns) * sensor.camera_rows;
    if (rays <= static_cast<double>(limits.max_rays)) return Status::Ok();
    return OverLimit(rays, "rays", false,
                     "camera_columns = " + std::to_string(sensor.camera_columns) +
                         " x camera_rows = " + std::to_string(sensor.camera_rows),
                     "max_rays", limits.max_rays, "lower camera_columns or camera_rows");
  }
  std::vector<Eigen::Vector3d> in_scan;
  const Eigen::AlignedBox3d box = PartInScan(mesh, scan_from_cad, &in_scan);
  if (in_scan.empty()) return Status::Ok();
  const Eigen::Vector3d centre(box.center().x(), box.center().y(), box.min().z());
  double total_profiles = 0.0;  // over the views so far
  for (size_t k = 0; k < sensor.views.size(); ++k) {
    const ViewExtent e = MeasureView(sensor, in_scan, centre, sensor.views[k]);
    total_profiles += e.passes * e.profiles_per_pass;
    const double rays = total_profiles * sensor.points_per_profile;
    const bool profiles_over = !(total_profiles <= static_cast<double>(limits.max_profiles));
    if (!profiles_over && rays <= static_cast<double>(limits.max_rays)) continue;
    char detail[320];
    std::snprintf(detail, sizeof(detail),
                  "view %zu of %zu: %.0f pass(es) x %.4g profiles, profile_step_mm = %g over %.4g mm of scan length "
                  "with scan_margin_mm = %g",
                  k + 1, sensor.views.size(), e.passes,
                  e.profiles_per_pass, sensor.profile_step_mm, e.s_hi - e.s_lo, sensor.scan_margin_mm);
    const bool at_least = k + 1 < sensor.views.size();
    if (profiles_over) {
      return OverLimit(total_profiles, "profiles", at_least, detail, "max_profiles", limits.max_profiles,
                       "raise profile_step_mm or lower scan_margin_mm");
    }
    return OverLimit(rays, "rays", at_least,
                     std::string(detail) + ", points_per_profile = " + std::to_string(sensor.points_per_profile),
                     "max_rays", limits.max_rays, "raise profile_step_mm or lower points_per_profile");
  }
  return Status::Ok();
}

ScanPlan BuildScanPlan(const SensorOptions& sensor, const Mesh& mesh, const RigidTransform& scan_from_cad,
                       const std::vector<std::shared_ptr<const Mesh>>& object_meshes, Status* status) {
  ScanPlan plan;
  if (status) *status = Status::Ok();
  plan.points_per_profile = sensor.points_per_profile;
  plan.half_fov_rad = 0.5 * sensor.field_of_view_deg * kDegToRad;
  plan.baseline_mm = sensor.baseline_mm;

  // The part's vertices in the scan frame (view 0): footprint centre and lowest point.
  std::vector<Eigen::Vector3d> in_scan;
  const Eigen::AlignedBox3d box = PartInScan(mesh, scan_from_cad, &in_scan);
  if (in_scan.empty()) return plan;
  const Eigen::Vector3d centre(box.center().x(), box.center().y(), box.min().z());

  plan.fixture.table = sensor.table;
  plan.fixture.table_z_mm = box.min().z();
  for (const ClampBox& c : sensor.clamps) {
    const Eigen::Vector3d lo(centre.x() + c.center_mm.x() - 0.5 * c.size_mm.x(),
                             centre.y() + c.center_mm.y() - 0.5 * c.size_mm.y(), box.min().z());
    plan.fixture.clamps.emplace_back(lo, lo + c.size_mm);
  }
  plan.fixture.table_half_size_mm = 0.5 * sensor.table_size_mm;
  const Status placed = PlaceObjects(sensor, object_meshes, centre, &plan.fixture);
  if (!placed.ok()) {
    if (status) *status = placed;
    return plan;
  }
  if (sensor.kind == SensorKind::kCamera) {
    plan.camera = true;
    plan.camera_plan = PlaceCamera(sensor, plan.fixture.table_z_mm);
    plan.points_per_profile = sensor.camera_columns;
    ViewPlan vp;
    vp.cad_from_machine = scan_from_cad.Inverse();
    vp.num_profiles = sensor.camera_rows;
    vp.pass_offsets_mm = {0.0};
    for (int j = 0; j < vp.num_profiles; ++j) plan.jobs.push_back({0, 0, j});
    plan.views.push_back(vp);
    return plan;
  }

  const double swath_mm = 2.0 * sensor.standoff_mm * std::tan(plan.half_fov_rad);
  const double pass_spacing_mm = swath_mm * (1.0 - sensor.pass_overlap);
  for (size_t k = 0; k < sensor.views.size(); ++k) {
    const ViewExtent e = MeasureView(sensor, in_scan, centre, sensor.views[k]);
    ViewPlan vp;
    vp.scan_from_machine = e.machine_from_scan.Inverse();
    vp.cad_from_machine = scan_from_cad.Inverse() * vp.scan_from_machine;
    vp.scan_dir = e.scan_dir;
    vp.profile_dir = e.profile_dir;
    vp.sensor_z_mm = 0.5 * (e.z_lo + e.z_hi) + sensor.standoff_mm;
    vp.scan_start_mm = e.s_lo;
    vp.profile_step_mm = sensor.profile_step_mm;
    vp.num_profiles = static_cast<int>(e.profiles_per_pass);
    const int passes = static_cast<int>(e.passes);
    const double mid = 0.5 * (e.p_lo + e.p_hi);
    for (int i = 0; i < passes; ++i) vp.pass_offsets_mm.push_back(mid + (i - 0.5 * (passes - 1)) * pass_spacing_mm);
    for (int i = 0; i < passes; ++i) {
      for (int j = 0; j < vp.num_profiles; ++j) plan.jobs.push_back({static_cast<int>(k), i, j});
    }
    plan.views.push_back(vp);
  }
  return plan;
}

}  // namespace cadinspect
