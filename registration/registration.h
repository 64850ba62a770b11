#pragma once
// Registration of a scan to its CAD model ("Visual system for fast and automated inspection of 3D parts" §4): optional coarse alignment from any pose,
// LMedS-ICP after Masuda and Yokoya, least-squares ICP on the inliers (point-to-point, then
// point-to-plane on the exact surface), pose covariance and reliability flags.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"
#include "registration/coarse_alignment.h"
#include "registration/defect_hypotheses.h"
#include "registration/face_offsets.h"
#include "registration/icp.h"
#include "registration/inlier_refinement.h"
#include "registration/lmeds_icp.h"
#include "registration/minimal_subset_lmeds.h"

namespace cadinspect {

struct CadModel;
class CadProjector;
class MeshIndex;
struct Scan;
class SurfaceModel;

// When the global (any-pose) coarse alignment runs.
enum class CoarseAlignmentMode {
  kAuto,    // LMedS-ICP from the initial pose, then the coarse candidates with that result
            // among them; a different pose that explains more points replaces it
  kAlways,  // start from the coarse stage's best (the initial pose is one candidate)
  kNever,   // trust the initial pose (within ~10 deg / 5 % of the part size): fastest
};
const char* ToString(CoarseAlignmentMode mode);  // "auto", "always", "never"
bool FromString(const std::string& text, CoarseAlignmentMode* mode);

// When a found pose is trusted: any gate failed adds its RegistrationFlag.
struct RegistrationReliabilityOptions {
  // Fewer inliers than this fraction of the finite scan points flags kTooFewInliers.
  double min_inlier_fraction = 0.3;
  // Fewer inliers than this flags kTooFewInliers.
  int min_inliers = 200;
  // The scan's noise sigma along the surface normal, mm (scene/noise_estimate.h, or the
  // sensor's data sheet); 0: unknown, and the fixed limits max_rms_residual_mm and
  // max_*_sigma_* below apply. When known, the limits follow it: inlier RMS above
  // max_rms_residual_sigmas * sigma, a 1-sigma translation above max_pose_sigma_ratio * sigma
  // or a 1-sigma rotation moving the inliers (at their RMS radius) by more than that flag: at
  // 1 the pose moves a point by less than the noise of a single measurement.
  double noise_sigma_mm = 0.0;
  double max_rms_residual_sigmas = 4.0;
  double max_pose_sigma_ratio = 1.0;
  // Inlier RMS residual above this flags kResidualTooHigh, mm (about 4x the sensor's sigma).
  double max_rms_residual_mm = 0.1;
  // An eigenvalue of the normalised point-to-plane normal matrix below this fraction of the
  // largest flags kUnobservableDof (a plane-only or cylinder-only scan).
  double min_relative_eigenvalue = 1e-3;
  // 1-sigma rotation uncertainty above this flags kUncertainPose, degrees.
  double max_rotation_sigma_deg = 0.01;
  // 1-sigma translation uncertainty above this flags kUncertainPose, mm.
  double max_translation_sigma_mm = 0.01;
  bool Check(std::string* error) const;
};

// Each stage's own options, in the order the stages run (the inspection paper §4).
struct RegistrationOptions {
  // --- LMedS stage (the inspection paper §4.1) ---
  // N_S, N_T, the subsample ICP, the score quantile and the inlier factor on its scale s.
  LmedsOptions lmeds;
  // Points of the fixed random subset on which every candidate's median squared distance is
  // evaluated (0: the whole scan). 20 000 points give the median distance to about 1 % (1 sigma).
  int score_subset_size = 20000;

  // --- least squares on the inliers (the inspection paper §4 step 3) ---
  // Point-to-point (Horn) ICP on the scoring set's inliers of the LMedS pose (distance <=
  // lmeds.inlier_factor * s).
  IcpOptions inlier_icp;
  // At most this many random inliers enter that ICP: it only needs to bring the pose within
  // the refinement's reach, which the point-to-plane rounds then take to the noise level.
  int inlier_icp_max_points = 5000;
  // The high-breakdown stage that follows (minimal_subset_lmeds.h): the majority's pose and
  // scale whatever the LMedS median let in.
  MinimalSubsetOptions high_breakdown;
  // The M-estimator: rounds of (the majority's scale s, Tukey weights, one point-to-plane step)
  // on the tessellation and again on the exact surface (inlier_refinement.h); the final inliers
  // are the points within refinement.inlier_factor * s of its last scale s.
  InlierRefinementOptions refinement;
  // Faces whose points sit together off the surface leave the fit (face_offsets.h).
  FaceExclusionOptions exclusion;
  // When that fit leaves faces off, the largest faces are each tried as the defect instead and
  // the best explanation wins; one as good with another pose flags kAmbiguousDefect.
  DefectHypothesisOptions defects;
  // CAD faces (1-based ids) the pose is fitted on, as for a datum alignment; empty: every face.
  // Points on other faces are measured, not aligned on.
  std::vector<int> alignment_face_ids;
  // Points of the scan used by the point-to-point and point-to-plane iterations (0: all). The
  // covariance, inlier mask and residuals always use every point.
  int max_refinement_points = 200000;
  // Refine the final pose against the exact NURBS (CadProjector) when one is given; the
  // tessellation's chord error (~0.005 mm) would otherwise bias the pose.
  bool use_exact_surface = true;

  // --- coarse alignment (any initial pose) ---
  CoarseAlignmentMode coarse_alignment = CoarseAlignmentMode::kAuto;
  CoarseAlignmentOptions coarse;

  // --- reliability ---
  RegistrationReliabilityOptions reliability;
  // Scan bounding-box diagonal more than this factor larger or smaller than the CAD's is bad
  // input (wrong --units).
  double max_extent_ratio = 20.0;

  // Seed of every random choice (subsamples, score subset; the coarse stage uses seed + 1).
  uint64_t seed = 1;

  bool Check(std::string* error) const;
};

// Why a pose must not be trusted; any flag makes the inspection verdict INCONCLUSIVE.
enum class RegistrationFlag {
  kTooFewInliers,    // inlier fraction or count below the reliability options' minimum
  kResidualTooHigh,  // inlier RMS above reliability.max_rms_residual_mm
  kUnobservableDof,  // near-zero eigenvalue of the point-to-plane normal matrix
  kUncertainPose,    // 1-sigma rotation or translation uncertainty above the reliability limits
  kNotConverged,     // the final refinement hit its pass cap
  kAmbiguousPose,    // coarse alignment: a clearly different pose scores as well
  // The faces left out of the fit carry more points than the rest, or another pose leaving
  // other faces out explains the scan as well: the scan cannot tell which faces are off.
  kAmbiguousDefect,
  // A face carrying a sizeable share of the points sits off the surface at the pose without
  // sitting together (not one offset): neither the pose nor a defect of the offset kind
  // explains it (FaceExclusionOptions::max_unexplained_share).
  kUnexplainedFace,
};
const char* ToString(RegistrationFlag flag);  // "too_few_inliers", "residual_too_high", ...
bool FromString(const std::string& text, RegistrationFlag* flag);

struct RegistrationSummary {
  enum class Termination {
    kNotRun,
    kConverged,       // the final refinement settled
    kIterationLimit,  // the final refinement hit its pass cap (pose still usable; see flags)
    kBadInput,        // empty / tiny / non-finite scan, wrong units, bad options: no pose
    kFailed,          // no candidate produced a pose (e.g. no scan point near the CAD)
    kCancelled,
    kNoPoseFound,     // a scene: the pose explains too little of the CAD's sensor-facing surface (no pose)
  };
  Termination termination = Termination::kNotRun;
  std::string message;

  // p_in_cad = cad_from_scan * p_in_scan (identity unless a pose was found).
  RigidTransform cad_from_scan;

  // Input figures.
  size_t num_points = 0;         // scan points given
  size_t num_finite_points = 0;  // of which finite
  double scan_extent_mm = 0.0;   // bounding-box diagonal of the finite points
  double cad_extent_mm = 0.0;    // bounding-box diagonal of the CAD

  // Stages.
  bool coarse_alignment_run = false;
  int coarse_candidates = 0;     // starting poses tried by the coarse stage (far-off ones stop early)
  int lmeds_trials = 0;          // subsample ICP runs done
  double lmeds_median_mm = 0.0;  // sqrt(quantile of r^2) of the best LMedS candidate (paper's MS)
  int high_breakdown_subsets = 0;          // minimal subsets tried (all attempts)
  double high_breakdown_median_mm = 0.0;   // median distance of the near points after that stage
  int iterations = 0;            // ICP iterations of the final refinement (all rounds)
  bool exact_surface = false;    // the final refinement used the exact NURBS

  // Inliers (size num_points; 1 = inlier; non-finite points are 0).
  std::vector<uint8_t> inlier_mask;
  size_t num_inliers = 0;
  double inlier_fraction = 0.0;     // num_inliers / num_finite_points
  double robust_scale_mm = 0.0;     // the majority's s in the last refinement round (robust_scale.h)
  double median_residual_mm = 0.0;  // median |distance| of the inliers to the CAD
  double rms_residual_mm = 0.0;     // RMS distance of the inliers
  // Probability that one random N_S subsample is outlier-free for the measured inlier
  // fraction w (w^N_S), and that at least one of the N_T trials was (1 - (1 - w^N_S)^N_T).
  double outlier_free_sample_probability = 0.0;
  double outlier_free_trial_probability = 0.0;

  // Faces the pose was fitted on (empty: every face) and the faces left out of the fit as
  // defects ("excluded from alignment"), with their offsets against the final pose.
  std::vector<int> alignment_face_ids;
  std::vector<FaceOffset> excluded_faces;
  // With kAmbiguousDefect from a second explanation: its pose and the faces it leaves out.
  bool has_alternative = false;
  RigidTransform alternative_cad_from_scan;
  std::vector<FaceOffset> alternative_excluded_faces;
  // With kUnexplainedFace: the faces neither fitted nor at one offset, at the final pose.
  std::vector<FaceOffset> unexplained_faces;

  // Uncertainty of the pose, parametrised as a small perturbation applied in the CAD frame
  // about covariance_centre_in_cad: p -> c + (I + [omega]x)(p - c) + tau, x = (omega rad, tau mm).
  // From the point-to-plane normal equations scaled by the residual variance.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d covariance_centre_in_cad = Eigen::Vector3d::Zero();  // inlier centroid, mm
  double rotation_sigma_deg = 0.0;     // sqrt(largest eigenvalue of the rotation block)
  double translation_sigma_mm = 0.0;   // sqrt(largest eigenvalue of the translation block)
  // Eigenvalues of the normal matrix (rotation part scaled by the inliers' RMS radius so both
  // parts are in mm^2), ascending, divided by the largest.
  Eigen::Matrix<double, 6, 1> relative_eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();

  std::vector<RegistrationFlag> flags;
  double seconds = 0.0;
  // Wall time per stage, summed over the attempts (initial pose and coarse candidate), s.
  double lmeds_seconds = 0.0;    // LMedS subsample ICPs and scoring
  double refine_seconds = 0.0;   // inlier rounds on the tessellation and the exact surface
  double coarse_seconds = 0.0;   // coarse alignment candidates
  double finish_seconds = 0.0;   // residuals of every point, inlier mask, covariance

  // A pose was found (converged or at the iteration limit); reliable() says whether to trust it.
  bool ok() const { return termination == Termination::kConverged || termination == Termination::kIterationLimit; }
  // A pose was found, and nothing flagged it.
  bool reliable() const;
  bool HasFlag(RegistrationFlag flag) const;
  // One line: termination, inliers, residual, uncertainty, flags.
  std::string BriefReport() const;
  // Every figure, one per line.
  std::string FullReport() const;
};
const char* ToString(RegistrationSummary::Termination t);  // "not_run", "converged", ...
bool FromString(const std::string& text, RegistrationSummary::Termination* t);

// Registers the scan to the CAD. Correspondences come from the tessellation (index); the final
// refinement uses the exact NURBS through projector when it is non-null and
// options.use_exact_surface. initial_cad_from_scan is the starting estimate (the scan's own
// frame when identity). Never throws; bad input ends with kBadInput and a message.
RegistrationSummary RunRegistration(const RegistrationOptions& options, const CadModel& model,
                                    const MeshIndex& index, const CadProjector* projector,
                                    const Scan& scan, Progress* progress = nullptr,
                                    const RigidTransform& initial_cad_from_scan = RigidTransform::Identity());

// The same on any surface model (registration/surface_model.h): coarse is used for the
// LMedS and coarse stages, fine (nullable: coarse) for the final refinement.
RegistrationSummary RunRegistration(const RegistrationOptions& options, const SurfaceModel& coarse,
                                    const SurfaceModel* fine, const Scan& scan,
                                    Progress* progress = nullptr,
                                    const RigidTransform& initial_cad_from_scan = RigidTransform::Identity());

}  // namespace cadinspect
