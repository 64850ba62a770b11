#pragma once
// Robust least-squares refinement after the LMedS stage ("Visual system for fast and automated inspection of 3D parts" §4 step 3, as an M-estimator):
// rounds of (the majority's scale s, Tukey weights within tukey_factor * s, one weighted
// point-to-plane step), on the tessellation and then on the exact surface. Closest-point
// passes are the expensive part, so between two passes the rounds run on the linearised
// distances of the last pass (its foot points and tangent planes) until they settle; a pass is
// then repeated at the new pose, and the refinement ends when the rounds after a pass no
// longer move the part.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"
#include "registration/surface_model.h"

namespace cadinspect {

struct InlierRefinementOptions {
  // Inliers: distance <= inlier_factor * s, s the majority's scale (robust_scale.h, mm); the
  // passes search to 2 inlier_factor * s.
  double inlier_factor = 2.5;
  // Tukey's biweight constant c in units of s: weights fall to 0 at c s. 4.685 gives 95 %
  // efficiency on Gaussian noise, and a 0.3 mm offset at 0.025 mm noise (12 s) no weight.
  double tukey_factor = 4.685;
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
  double scale_mm = std::numeric_limits<double>::infinity();  // the majority's s at that pass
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
// start_scale_mm. fine may be &coarse (one surface only). Only points whose foot lies on a face
// of fit_faces take part in the scale and the fit (empty: every face). Never throws.
InlierRefinementResult RefineOnInliers(const InlierRefinementOptions& options, const SurfaceModel& coarse,
                                       const SurfaceModel& fine, const std::vector<Eigen::Vector3d>& refine,
                                       const RigidTransform& start, double start_scale_mm,
                                       const FaceMask& fit_faces = FaceMask(), Progress* progress = nullptr);

}  // namespace cadinspect
