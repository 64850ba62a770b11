#pragma once
// Least-squares refinement on the inliers after the LMedS stage (paper §4 step 3): rounds of
// (select the points within inlier_factor * s, one point-to-plane step on them), on the
// tessellation and then on the exact surface. Closest-point passes are the expensive part, so
// between two passes the rounds run on the linearised distances of the last pass (its foot
// points and tangent planes) until they settle; a pass is then repeated at the new pose, and
// the refinement ends when the rounds after a pass no longer move the part.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"
#include "registration/surface_model.h"

namespace cadinspect {

struct InlierRefinementOptions {
  // Inliers: distance <= inlier_factor * s, s the robust scale (mm) of the previous inliers.
  double inlier_factor = 2.5;
  // Most closest-point passes per surface; hitting it ends the refinement unconverged.
  int max_passes = 20;
  // Most linearised rounds (inlier selection + point-to-plane step) after one pass.
  int max_rounds_per_pass = 20;
  // The refinement on a surface has settled when the rounds after a pass move no point of the
  // part by more than this fraction of s. On the tessellation when the exact surface follows:
  // 0.5, as the tessellation's chord error biases the pose at about that level anyway (0.005
  // mm, 0.26 s, on NIST CTC-02) and the exact surface's passes (at least two) take the pose
  // the rest of the way. On the final surface 1e-3 (about 5 % of a typical 1-sigma pose
  // uncertainty).
  double coarse_settle_fraction = 0.5;
  double fine_settle_fraction = 1e-3;
  bool Check(std::string* error) const;
};

struct InlierRefinementResult {
  RigidTransform cad_from_scan;  // the pose of the last pass
  double scale_mm = std::numeric_limits<double>::infinity();  // s of the inliers at that pass
  int iterations = 0;      // point-to-plane steps, all rounds and surfaces
  int passes = 0;          // closest-point passes over the refinement set, all surfaces
  bool converged = false;  // the final surface settled within max_passes
  bool cancelled = false;
  // The last pass on the final surface, at cad_from_scan: hits[i] of refine[i], searched to
  // search_radius_mm (a caller may reuse every hit within that radius).
  std::vector<SurfacePoint> hits;
  double search_radius_mm = 0.0;
};

// refine: scan points (scan frame) to refine on; start: pose after the LMedS stage, with s
// start_scale_mm. fine may be &coarse (one surface only). Never throws.
InlierRefinementResult RefineOnInliers(const InlierRefinementOptions& options, const SurfaceModel& coarse,
                                       const SurfaceModel& fine, const std::vector<Eigen::Vector3d>& refine,
                                       const RigidTransform& start, double start_scale_mm,
                                       Progress* progress = nullptr);

}  // namespace cadinspect
