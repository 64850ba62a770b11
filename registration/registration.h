#pragma once
// Registration of a scan to its CAD model (paper §4): optional coarse alignment from any pose,
// LMedS-ICP after Masuda and Yokoya, least-squares ICP on the inliers (point-to-point, then
// point-to-plane on the exact surface), pose covariance and reliability flags.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"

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

struct RegistrationOptions {
  // --- LMedS stage (paper §4.1) ---
  // N_S: points per random subsample on which one ICP runs. Small enough that some subsamples
  // hold few outliers, large enough to constrain all 6 DOF of a free-form part.
  int sample_size = 60;
  // N_T: number of random subsamples (ICP runs) of the LMedS stage.
  int num_trials = 16;
  // tau: ICP convergence tolerance, dimensionless: stop when d_{k-1} - d_k < tau * sigma^2,
  // d_k the mean squared closest-point distance (mm^2), sigma = sqrt(trace(cov)) of the
  // sample (mm) (paper §4.2, with sigma squared so that the rule is unit-consistent).
  double convergence_tolerance = 1e-9;
  // Iteration cap of every ICP run (subsample and final).
  int max_icp_iterations = 60;
  // Points of the fixed random subset on which every candidate's median squared distance is
  // evaluated (0: the whole scan). 20 000 points give the median distance to about 1 % (1 sigma).
  int score_subset_size = 20000;
  // Order statistic used as the LMedS score: 0.5 is the paper's median.
  double score_quantile = 0.5;
  // Inliers: distance <= inlier_factor * s, s = 1.4826 (1 + 5 / (n - 6)) sqrt(median r^2).
  double inlier_factor = 2.5;
  // After the LMedS stage, rounds of (inlier selection, one point-to-plane step on the
  // inliers) on the tessellation and again on the exact surface (inlier_refinement.h): at most
  // this many closest-point passes per surface, and this many rounds on the linearised
  // distances after each pass; every round recomputes s from the inliers' residuals, and a
  // surface is done once the rounds after a pass move the part by less than a fraction of s.
  int refinement_rounds = 20;
  // Points of the inlier set used by the point-to-point and point-to-plane iterations
  // (0: all). The covariance, inlier mask and residuals always use every point.
  int max_refinement_points = 200000;
  // Refine the final pose against the exact NURBS (CadProjector) when one is given; the
  // tessellation's chord error (~0.005 mm) would otherwise bias the pose.
  bool use_exact_surface = true;

  // --- coarse alignment (any initial pose) ---
  CoarseAlignmentMode coarse_alignment = CoarseAlignmentMode::kAuto;
  // Points of the subsample each coarse candidate is refined on (trimmed ICP).
  int coarse_sample_size = 800;

  // --- reliability ---
  // Fewer inliers than this fraction of the finite scan points flags kTooFewInliers.
  double min_inlier_fraction = 0.3;
  // Fewer inliers than this flags kTooFewInliers.
  int min_inliers = 200;
  // Inlier RMS residual above this flags kResidualTooHigh, mm (about 4x the sensor's sigma).
  double max_rms_residual_mm = 0.1;
  // An eigenvalue of the normalised point-to-plane normal matrix below this fraction of the
  // largest flags kUnobservableDof (a plane-only or cylinder-only scan).
  double min_relative_eigenvalue = 1e-3;
  // 1-sigma rotation / translation uncertainty above these flags kUncertainPose.
  double max_rotation_sigma_deg = 0.01;
  double max_translation_sigma_mm = 0.01;
  // Scan bounding-box diagonal more than this factor larger or smaller than the CAD's is bad
  // input (wrong --units).
  double max_extent_ratio = 20.0;

  // Seed of every random choice (subsamples, score subset).
  uint64_t seed = 1;

  bool Check(std::string* error) const;
};

enum class RegistrationTermination {
  kNotRun,
  kConverged,      // final ICP met the paper's stopping rule
  kIterationLimit, // final ICP hit max_icp_iterations (pose still usable; see flags)
  kBadInput,       // empty / tiny / non-finite scan, wrong units, bad options: no pose
  kFailed,         // no candidate produced a pose (e.g. no scan point near the CAD)
  kCancelled,
};
const char* ToString(RegistrationTermination t);  // "not_run", "converged", ...
bool FromString(const std::string& text, RegistrationTermination* t);

// Why a pose must not be trusted; any flag makes the inspection verdict INCONCLUSIVE.
enum class RegistrationFlag {
  kTooFewInliers,    // inlier fraction or count below the options' minimum
  kResidualTooHigh,  // inlier RMS above max_rms_residual_mm
  kUnobservableDof,  // near-zero eigenvalue of the point-to-plane normal matrix
  kUncertainPose,    // 1-sigma rotation or translation uncertainty above the options' limits
  kNotConverged,     // final ICP hit the iteration cap
  kAmbiguousPose,    // coarse alignment: a clearly different pose scores as well
};
const char* ToString(RegistrationFlag flag);  // "too_few_inliers", "residual_too_high", ...
bool FromString(const std::string& text, RegistrationFlag* flag);

struct RegistrationSummary {
  RegistrationTermination termination = RegistrationTermination::kNotRun;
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
  int iterations = 0;            // ICP iterations of the final refinement (all rounds)
  bool exact_surface = false;    // the final refinement used the exact NURBS

  // Inliers (size num_points; 1 = inlier; non-finite points are 0).
  std::vector<uint8_t> inlier_mask;
  size_t num_inliers = 0;
  double inlier_fraction = 0.0;     // num_inliers / num_finite_points
  double robust_scale_mm = 0.0;     // s of the last refinement round
  double median_residual_mm = 0.0;  // median |distance| of the inliers to the CAD
  double rms_residual_mm = 0.0;     // RMS distance of the inliers
  // Probability that one random N_S subsample is outlier-free for the measured inlier
  // fraction w (w^N_S), and that at least one of the N_T trials was (1 - (1 - w^N_S)^N_T).
  double outlier_free_sample_probability = 0.0;
  double outlier_free_trial_probability = 0.0;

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

  // A pose was found, and nothing flagged it.
  bool reliable() const;
  bool has_pose() const {
    return termination == RegistrationTermination::kConverged ||
           termination == RegistrationTermination::kIterationLimit;
  }
  bool HasFlag(RegistrationFlag flag) const;
  // One line: termination, inliers, residual, uncertainty, flags.
  std::string BriefReport() const;
  // Every figure, one per line.
  std::string FullReport() const;
};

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
