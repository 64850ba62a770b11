#pragma once
// One registration from a starting pose (RunRegistration runs one from the initial pose and
// one from the coarse stage's best): the paper's LMedS stage and least squares on its
// inliers, then the high-breakdown stage on minimal subsets, the M-estimator refinement and
// the defect-aware exclusion of faces whose points sit together off the surface.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"
#include "common/rng.h"
#include "registration/face_offsets.h"
#include "registration/registration.h"
#include "registration/surface_model.h"

namespace cadinspect {

struct Attempt {
  RigidTransform pose;
  double lmeds_score_mm2 = std::numeric_limits<double>::infinity();
  int lmeds_trials = 0;
  double high_breakdown_median_mm = std::numeric_limits<double>::infinity();
  int high_breakdown_subsets = 0;
  double scale_mm = std::numeric_limits<double>::infinity();  // the majority's s at pose
  int iterations = 0;
  bool converged = false;
  bool cancelled = false;
  double lmeds_seconds = 0.0;
  double refine_seconds = 0.0;
  // Faces the pose was fitted on (FaceMask; empty: every face) and those excluded from it
  // as defects, with their offsets at pose.
  FaceMask fit_faces;
  std::vector<FaceOffset> excluded_faces;
  // Another pose, leaving other faces out, explains the scan as well (defect_hypotheses.h).
  bool ambiguous_defect = false;
  RigidTransform alternative_pose;
  std::vector<FaceOffset> alternative_excluded;
  // Faces neither fitted nor at one offset at pose (face_offsets.h UnexplainedFaces).
  std::vector<FaceOffset> unexplained_faces;
  // The refinement's last pass on the final surface, at pose (empty unless it converged there):
  // refine_hits[k] of the refinement set's point k, searched to refine_radius_mm.
  std::vector<SurfacePoint> refine_hits;
  double refine_radius_mm = 0.0;
};

// points: the finite scan points; score and refine: its scoring and refinement subsets (scan
// frame). fine may be &coarse.
Attempt RegisterFrom(const RegistrationOptions& options, const SurfaceModel& coarse, const SurfaceModel& fine,
                     const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& score,
                     const std::vector<Eigen::Vector3d>& refine, const RigidTransform& start, Rng* rng,
                     Progress* progress);

// points[idx[k]] for every k.
std::vector<Eigen::Vector3d> Gather(const std::vector<Eigen::Vector3d>& points, const std::vector<size_t>& idx);

}  // namespace cadinspect
