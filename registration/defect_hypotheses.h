#pragma once
// Which faces are the defects. A pose that fits a large offset face (a translation along its
// normal) and leaves the faces around it off can fit more points than the true pose, which
// leaves only that face off: counting points cannot tell them apart. What tells them apart is
// what each leaves unexplained once every excluded face may sit at its own offset (the defect
// model: one offset per face): the true pose explains every point to the noise, the other
// leaves faces that no single offset fits. The faces carrying the most points are each tried
// as the defect, and the hypothesis explaining the scan best wins; when another explains it
// as well (a flat plate whose two faces carry equal shares: either may be the offset one)
// the scan cannot tell, and the pose is flagged, not guessed.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/rigid_transform.h"
#include "registration/face_offsets.h"
#include "registration/surface_model.h"

namespace cadinspect {

struct DefectHypothesisOptions {
  // Faces tried as the defect: the largest by share of the near points, at most max_faces of
  // them (0: none tried), each with at least min_share of the near points (a smaller face
  // cannot hold the pose against the rest of the part).
  int max_faces = 3;
  double min_share = 0.05;
  // Two hypotheses whose costs differ by less than tie_sigmas standard errors of their paired
  // per-point difference explain the scan equally well.
  double tie_sigmas = 3.0;
  bool Check(std::string* error) const;
};

// Per point (scan frame) at pose: Tukey's rho, 0 at 0 and 1 beyond c_mm, of its signed
// distance less the offset of its face when that face is in excluded (the defect model);
// points without a foot within radius_mm, or on a face boundary, count 1.
std::vector<double> ExplanationCosts(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                                     const RigidTransform& pose, double radius_mm,
                                     const std::vector<FaceOffset>& excluded, double c_mm);

// sum(a - b) over paired costs, and the standard error of that sum.
struct CostDifference {
  double sum = 0.0;
  double standard_error = 0.0;
};
CostDifference CompareCosts(const std::vector<double>& a, const std::vector<double>& b);

// The faces to try as the defect at a fit with offsets (every face's, at its pose) and
// excluded faces: the largest ones not excluded, by share; only faces taking part in
// may_exclude.
std::vector<int> CandidateDefectFaces(const DefectHypothesisOptions& options, const std::vector<FaceOffset>& offsets,
                                      const std::vector<int>& excluded, const FaceMask& may_exclude);

// Whether a fit leaves anything to explain: a face excluded, or a face of at least
// min_points whose median lies beyond exclude_scales * s.
bool LeavesFacesOff(const FaceExclusionOptions& exclusion, const std::vector<FaceOffset>& offsets,
                    const std::vector<int>& excluded, double scale_mm);

}  // namespace cadinspect
