#pragma once
// The synchronised-scan laser range sensor simulator ("Visual system for fast and automated
// inspection of 3D parts" §3, docs/references.md): a profile sensor moved by a gantry over the part
// (and its fixture), optionally in several rotary-table views, measuring the DEFECTIVE part with a
// triangulation error model. It is how every later stage is tested against truth.
//
// Per ray: first hit on the part tessellation (MeshIndex::Intersect) or the fixture; a part hit
// is refined onto the exact NURBS face and then onto the defective surface p = foot + d(foot) n
// (root of the signed distance along the ray, tangent-plane steps with bracketing); dropped
// when outside the depth of field, beyond the maximum incidence, not visible from the
// detector (baseline occlusion) or by random dropout; noise is added along the ray. Spurious
// points (speckle, multipath, thinned fixture clutter) make up outlier_fraction of the result.
//
// Determinism: every profile draws from its own Rng seeded from (seed, view, pass, profile), so
// the output is identical for a seed whatever the thread count.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "acquisition/defect_spec.h"
#include "acquisition/scan.h"
#include "acquisition/scan_plan.h"
#include "acquisition/sensor_options.h"
#include "acquisition/truth_io.h"
#include "cad/cad_model.h"
#include "cad/projection.h"
#include "common/progress.h"
#include "common/rigid_transform.h"

namespace cadinspect {

enum class PoseMode {
  kGiven,   // SimulationOptions::scan_from_cad as is
  kRandom,  // random yaw, tilt <= random_max_tilt_deg, shift <= random_max_shift_mm, from seed
};
const char* ToString(PoseMode mode);  // "given", "random"
bool FromString(const std::string& text, PoseMode* mode);

struct SimulationOptions {
  SensorOptions sensor;
  DefectSpec defects;
  // Where the part sits in the scan (machine, view 0) frame.
  PoseMode pose_mode = PoseMode::kGiven;
  // kGiven: p_in_scan = scan_from_cad * p_in_cad. Identity puts the CAD origin at the machine
  // origin; the sensor height and scan area follow the part wherever it is.
  RigidTransform scan_from_cad;
  // kRandom: largest tilt of the part's z axis from vertical, degrees, in [0, 180] (180: any
  // orientation; the part then rests on the table with whatever side is lowest).
  double random_max_tilt_deg = 20.0;
  // kRandom: largest shift of the part centre from the machine origin in x and y, mm, >= 0.
  double random_max_shift_mm = 20.0;
  // Seed of every random choice (pose, dropouts, noise, outliers).
  uint64_t seed = 1;
  // Newton projection onto the exact faces.
  ProjectionOptions projection;
  // Keep the laser origin of every point in Scan::sensor_origins (scan frame).
  bool keep_sensor_origins = false;
  // The models of sensor.objects, parallel to it (the caller reads them), CAD frame of each.
  std::vector<std::shared_ptr<const Mesh>> object_meshes;
  // Work bounds of the scan plan (profiles, rays): more is refused before anything is cast.
  ScanPlanLimits plan_limits;

  bool Check(std::string* error) const;
};

struct SimulationSummary {
  enum class Termination {
    kNotRun,
    kSuccess,
    kNoPoints,      // every ray missed or was rejected: nothing to write
    kInvalidInput,  // bad options, defect spec not matching the model, model without mesh
    kCancelled,
    kOverLimit,     // the sensor's scan plan exceeds plan_limits (message names the sensor keys)
  };
  Termination termination = Termination::kNotRun;
  std::string message;

  RigidTransform cad_from_scan;
  int views = 0;
  int passes = 0;          // over all views
  int64_t profiles = 0;    // over all views
  int64_t rays = 0;
  // Where the rays went.
  int64_t missed = 0;             // hit nothing (or outside the depth of field)
  int64_t out_of_depth = 0;       // hit outside standoff +- depth_of_field / 2
  int64_t grazing = 0;            // incidence above max_incidence_deg (or back-facing hit)
  int64_t occluded = 0;           // the detector could not see the spot
  int64_t random_dropouts = 0;
  int64_t refine_failed = 0;      // exact-surface refinement did not converge (ray dropped)
  int64_t clutter_thinned = 0;    // fixture returns removed to meet outlier_fraction
  // What was written.
  int64_t points = 0;
  int64_t surface_points = 0;
  int64_t speckle_points = 0;
  int64_t multipath_points = 0;
  int64_t clutter_points = 0;
  double outlier_fraction = 0.0;  // achieved
  int faces_hit = 0;              // faces with at least one surface point
  std::vector<int64_t> points_per_face;  // index face_id - 1
  double min_sigma_mm = 0.0, max_sigma_mm = 0.0;  // range-noise sigma over surface points
  double seconds = 0.0;

  bool ok() const { return termination == Termination::kSuccess; }
  std::string BriefReport() const;
  std::string FullReport() const;
};
const char* ToString(SimulationSummary::Termination termination);
bool FromString(const std::string& text, SimulationSummary::Termination* termination);

// Simulates a scan of model (which needs its tessellation with face ids; exact faces are used
// where present, STL faces stay on their triangles). scan receives the points in the scan
// frame (unorganised, NaN-free); truth the pose and per-point truth, parallel to scan->points.
// Never throws; bad options or a defect spec that does not fit the model end in kInvalidInput
// with scan and truth left empty.
SimulationSummary RunSimulation(const SimulationOptions& options, const CadModel& model,
                                Scan* scan, ScanTruth* truth, Progress* progress = nullptr);

// The pose RunSimulation uses: options.scan_from_cad, or for kRandom the one drawn from seed
// (so a caller can know it without simulating).
RigidTransform SimulationPose(const SimulationOptions& options, const CadModel& model);

}  // namespace cadinspect
