#pragma once
// Registration of a scan that may be a scene: the scene stage (scene/scene_preprocessing.h)
// sets the table, small clusters and outliers aside, then the robust fine registration
// (RunRegistration, with its coarse alignment from any pose) runs on the points it kept, its
// reliability limits following the scan's noise when the scene stage measured it (or it was
// given). A crop in the CAD frame applies once that pose is known: the points outside it are
// set aside and the registration is repeated from the pose. An isolated scan without a crop
// goes to RunRegistration exactly as before.
//
// In a scene a pose must also explain at least min_visible_coverage of the CAD's
// sensor-facing surface (registration/visible_coverage.h) with scan points within
// explained_sigmas noise sigmas; otherwise "no pose found" (RegistrationSummary::Termination::
// kNoPoseFound): a pose that fits clutter, a scene without the part or a different part in its
// place leaves most of the facing surface unexplained, however well its inliers fit. A pose
// that explains enough is still flagged kAmbiguousPose: its search compared starting poses
// on the kept points, clutter included, and no other pose the clutter allows was ruled out.

#include <string>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"
#include "registration/registration.h"
#include "scene/scene_preprocessing.h"

namespace cadinspect {

class CadProjector;
class MeshIndex;
struct CadModel;
struct Scan;

struct SceneRegistrationOptions {
  SceneOptions scene;
  RegistrationOptions registration;
  // A CAD sample is explained by a scan point within this many noise sigmas across the
  // surface (plus the tessellation's chord error) and 1.5 point spacings along it, > 0.
  double explained_sigmas = 3.0;
  // A scene's pose is found when it explains at least this share of the CAD's sensor-facing
  // surface, in (0, 1]. The part on the table with a clamp or two hiding some of it explains
  // 0.7-0.95; a pose off by a feature, or another part, far less.
  double min_visible_coverage = 0.5;
  // Seed of the CAD's surface samples.
  uint64_t seed = 1;
  bool Check(std::string* error) const;
};

struct SceneRegistrationSummary {
  ScenePreprocessingSummary scene;
  // The registration of the kept points; its inlier_mask is over the whole scan.
  RegistrationSummary registration;
  // In a scene: the CAD samples facing the sensor at the pose, and the share of them the scan
  // explains (0 when not measured).
  int facing_samples = 0;
  double visible_coverage = 0.0;
  bool pose_found() const { return registration.ok(); }
  std::string BriefReport() const;  // the registration's, with the scene stage's when it ran
};

// Registers scan (its own frame) to model (index: its tessellation; projector, nullable: the
// exact surface). data receives the scene stage's per-point reasons (empty for an isolated
// scan without a crop). Never throws; bad input ends with registration.termination kBadInput
// and a message naming the step.
SceneRegistrationSummary RunSceneRegistration(const SceneRegistrationOptions& options, const CadModel& model,
                                              const MeshIndex& index, const CadProjector* projector, const Scan& scan,
                                              SceneData* data, Progress* progress = nullptr,
                                              const RigidTransform& initial_cad_from_scan = RigidTransform::Identity());

}  // namespace cadinspect
