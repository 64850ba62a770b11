#pragma once
// Coarse alignment from any initial pose: the paper's "several initial conditions" made
// automatic. Principal axes of the scan matched to those of the CAD under the 24 proper
// (det +1) axis permutations and sign flips (plus rotations about the distinct axis when two
// principal moments are nearly equal), each refined by trimmed ICP and scored by the LMedS
// median; starts left far behind the best after the first ICP round stop there. Parts with
// symmetries yield several equally good, equivalent candidates.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/rigid_transform.h"
#include "common/rng.h"

namespace cadinspect {

class SurfaceModel;

struct CoarseAlignmentOptions {
  // Scan points each candidate's ICP runs on.
  int sample_size = 800;
  // Point-to-point ICP iterations per candidate.
  int max_icp_iterations = 40;
  // Scan points every candidate is scored on (median of r^2).
  int score_subset_size = 4000;
  // CAD surface points for the CAD's principal axes and the symmetry test.
  int cad_sample_size = 20000;
  // Two principal moments closer than this relative difference count as equal (the axes in
  // their plane are then arbitrary, so rotations about the third axis are tried every 30 deg).
  double degenerate_moment_ratio = 0.15;
  // A candidate whose score is within this factor of the best, whose pose is not equivalent
  // under a symmetry of the CAD, makes the result ambiguous.
  double ambiguity_score_ratio = 1.5;
  // Two poses closer than this rotation (degrees) and this fraction of the CAD's bounding-box
  // diagonal (translation at the part's centre) are the same pose: the candidates' quick
  // refinement leaves equivalent starts that far apart, and a real alternative (a turn onto
  // a symmetry, a boss misfitted) is tens of degrees or a feature's size away.
  double same_pose_rotation_deg = 2.0;
  double same_pose_translation_fraction = 0.01;
  bool Check(std::string* error) const;
};

struct CoarseCandidate {
  RigidTransform cad_from_scan;
  double score_mm2 = 0.0;  // median r^2 over the score subset after refinement
};

struct CoarseAlignmentResult {
  std::vector<CoarseCandidate> candidates;  // refined, best first (the starts not stopped early)
  int num_starts = 0;         // starting poses tried
  int num_stopped_early = 0;  // of which stopped within or after the first ICP round (far off)
  bool ambiguous = false;  // a non-equivalent pose scores nearly as well as the best
  std::string ambiguity;   // which, for the message
  bool cancelled = false;
};

// Whether two poses e apart (ComparePoses) count as the same under options' same_pose_*
// limits, on a CAD whose bounding-box diagonal is cad_extent_mm.
bool IsSamePose(const CoarseAlignmentOptions& options, const PoseError& e, double cad_extent_mm);

// The 24 rotation matrices with entries in {-1, 0, 1} (signed permutations with det +1).
std::vector<Eigen::Matrix3d> ProperAxisPermutations();

// Centroid and principal axes (columns, descending moment, right-handed) of points; moments
// are the eigenvalues of the covariance, descending.
void PrincipalAxes(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* centroid,
                   Eigen::Matrix3d* axes, Eigen::Vector3d* moments);

// True when cad_from_cad maps the CAD onto itself: the 0.999-quantile distance of the moved
// CAD samples to the surface is below tolerance_mm (strict, so that a turn that misfits only a
// small feature, a boss on a block, is not taken for a symmetry).
bool IsSymmetry(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& cad_samples,
                const RigidTransform& cad_from_cad, double tolerance_mm);

// points: finite scan points (scan frame). initial_cad_from_scan is added as a candidate.
CoarseAlignmentResult RunCoarseAlignment(const CoarseAlignmentOptions& options,
                                         const SurfaceModel& surface,
                                         const std::vector<Eigen::Vector3d>& points,
                                         const RigidTransform& initial_cad_from_scan, uint64_t seed,
                                         Progress* progress = nullptr);

}  // namespace cadinspect
