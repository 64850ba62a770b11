#pragma once
// The scene stage between acquisition and registration: what a real scanner sees besides the
// part (table, clamps, fixture, neighbouring parts) is set aside before the part is searched
// for, each step optional and logged with the points it removed, every point keeping a
// SceneReason. Steps, in order: crop (scan frame), noise estimate, support planes (RANSAC),
// statistical and radius outlier removal, Euclidean clustering; then the search cloud (voxel
// grid of the kept points with oriented normals) for the global registration. Nothing here
// downsamples the points that are measured.
//
// Every threshold follows from the CAD's size (its bounding-box diagonal) and the scan's own
// statistics (noise sigma from local fits, point spacing): nothing is tuned to a scene.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/status.h"
#include "scene/crop.h"
#include "scene/euclidean_clusters.h"
#include "scene/noise_estimate.h"
#include "scene/outlier_filter.h"
#include "scene/scene_reason.h"
#include "scene/support_plane.h"
#include "scene/voxel_grid.h"

namespace cadinspect {

struct Scan;

enum class SceneMode {
  kAuto,  // a scene when the scan is much larger than the CAD (auto_extent_ratio), else off
  kOn,    // always a scene
  kOff,   // an isolated scan of the part: only an explicit crop applies
};
const char* ToString(SceneMode mode);  // "auto", "on", "off"
bool FromString(const std::string& text, SceneMode* mode);

struct SceneOptions {
  SceneMode mode = SceneMode::kAuto;
  // kAuto: the scan is a scene when the diagonal of its (cropped) bounding box exceeds this
  // multiple of the CAD's. A scan of the part with the table around it spans 1-2.5 CAD
  // diagonals (the demo scans 2.3); a camera's view of a workcell 5-20.
  double auto_extent_ratio = 3.0;
  // The scan's noise sigma, mm (> 0: given, e.g. from the sensor's data sheet; 0: estimated).
  double sigma_mm = 0.0;
  NoiseEstimateOptions noise;
  // Applied whenever set, in every mode (a CAD-frame crop once a pose is known).
  CropOptions crop;
  SupportPlaneOptions support_plane;
  StatisticalOutlierOptions statistical_outliers;
  RadiusOutlierOptions radius_outliers;
  ClusterOptions clusters;
  // Voxel edge of the search cloud, as a fraction of the CAD's bounding-box diagonal, in
  // (0, 0.5] (the point-pair features' sampling distance: Drost et al. use 0.05).
  double search_voxel_ratio = 0.04;
  // The search voxel is at least this many point spacings, so that each holds a few points
  // (and its 3 x 3 x 3 neighbourhood, of which the normal is taken, a dozen or more), >= 1.
  double min_search_voxel_spacings = 1.5;
  bool Check(std::string* error) const;
};

struct SceneStepLog {
  std::string step;       // "crop", "support_plane", ...
  SceneReason reason = SceneReason::kKept;  // the reason the step records
  size_t removed = 0;     // points it removed
  double seconds = 0.0;
  std::string detail;     // the step's figures
};

struct ScenePreprocessingSummary {
  enum class Termination {
    kNotRun,
    kSkipped,       // not a scene (kOff, or kAuto on an isolated scan) and no crop: nothing changed
    kSuccess,       // steps ran, points remain
    kNothingLeft,   // a step removed every remaining point: bad input, message names the step
    kInvalidInput,  // bad options, empty scan
    kCancelled,
  };
  Termination termination = Termination::kNotRun;
  std::string message;
  bool scene = false;          // treated as a scene (mode, or kAuto's extent test)
  size_t num_points = 0;       // scan points
  size_t num_kept = 0;         // with SceneReason::kKept
  double scan_extent_mm = 0.0; // bounding-box diagonal of the finite points (after the crop)
  double cad_extent_mm = 0.0;
  NoiseEstimate noise;         // ok = false when sigma was given and the estimate not needed
  double sigma_mm = 0.0;       // the noise sigma used (given or estimated), mm
  std::vector<SceneStepLog> steps;
  std::vector<SupportPlane> planes;
  std::vector<SceneCluster> clusters;
  double search_voxel_mm = 0.0;
  size_t search_points = 0;
  double seconds = 0.0;

  // Points remain and the later stages may run (skipped or success).
  bool ok() const { return termination == Termination::kSkipped || termination == Termination::kSuccess; }
  std::string BriefReport() const;
  std::string FullReport() const;
};
const char* ToString(ScenePreprocessingSummary::Termination termination);
bool FromString(const std::string& text, ScenePreprocessingSummary::Termination* termination);

// What the later stages take from the scene stage.
struct SceneData {
  // #P reasons (empty when the stage was skipped: every point is kept).
  std::vector<SceneReason> reasons;
  // Voxel grid of the kept points (scene only), normals oriented towards the sensor.
  VoxelCloud search;
  // Where the sensor looked from: one point for all, or one per search point (the scan's
  // sensor origins; else the scan frame's origin when the scan is in a camera's frame; else
  // above the support plane).
  std::vector<Eigen::Vector3d> viewpoints;
  bool kept(size_t i) const { return reasons.empty() || reasons[i] == SceneReason::kKept; }
};

// Runs the scene stage on scan (frame of the scan) for a CAD whose bounding-box diagonal is
// cad_extent_mm. A CAD-frame crop is left to the caller once a pose is known (RemoveKeptPoints). Never throws.
ScenePreprocessingSummary RunScenePreprocessing(const SceneOptions& options, const Scan& scan, double cad_extent_mm,
                                                SceneData* data, Progress* progress = nullptr);

// Marks as `reason` the kept points i with remove[i] != 0 (#P) and logs the step (seconds,
// detail) into summary, which ends kNothingLeft when no point remains. For the steps after
// the global registration (the CAD-frame crops).
void RemoveKeptPoints(const std::string& step, SceneReason reason, const std::vector<uint8_t>& remove,
                      double seconds, const std::string& detail, SceneData* data, ScenePreprocessingSummary* summary);

// Reads the `scene:` section of a scan-setup YAML (text from source_name) into *options
// (keys as the fields, nested maps for the sub-options; unknown keys are errors).
Status ParseSceneOptions(const std::string& yaml_text, const std::string& source_name, SceneOptions* options);
Status LoadSceneOptions(const std::string& path, SceneOptions* options);

}  // namespace cadinspect
