#pragma once
// Defect-aware alignment: per CAD face, the median signed distance of the scan points whose
// closest point lies on it. A face whose points sit together off the surface (a face machined
// too deep, a boss too high) by more than a few of the majority's noise scales is a defect to
// be measured, not a reference to align on: it leaves the fit, and is measured against the
// pose fitted on the rest.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "common/rigid_transform.h"
#include "registration/surface_model.h"

namespace cadinspect {

struct FaceExclusionOptions {
  // A face whose median signed distance lies beyond this many majority scales s leaves the
  // fit. The median of n points has a standard error of 1.25 s / sqrt(n), 0.23 s at the
  // fewest points judged (min_points), so noise alone never moves a face this far; a
  // structured deviation of 3 s is what the Tukey weights (tukey_factor 4.685 s) still
  // let pull on the pose.
  double exclude_scales = 3.0;
  // ... provided its points sit together: their robust spread about the face's median is at
  // most this many scales s. A uniformly offset face spreads like the noise (1 s; the
  // incidence angle varies it between faces by up to ~1.6 on the NIST scan); a face only
  // partly off (a bump, points of a neighbour or of clutter) spreads wider and stays in the
  // fit, where the Tukey weights take care of its off part.
  double max_spread_scales = 2.0;
  // An excluded face comes back when, against the pose fitted without it, its median lies
  // within this many scales (below exclude_scales, so that a face near the limit does not
  // flip from one round to the next).
  double readmit_scales = 1.5;
  // Faces with fewer points within the search radius are not judged (their median is too
  // uncertain, and they cannot pull the pose much).
  int min_points = 30;
  // Most rounds of (judge every face, refit without the excluded ones).
  int max_rounds = 4;
  // Points up to this far from the surface count towards their face's offset, mm: the largest
  // deviation to be measured (the inspection sets it from the tolerance spec's
  // outlier_distance), so that a face off by up to about half of it is judged on all its points.
  double search_distance_mm = 2.0;
  // A face left in the fit whose points sit off (median beyond exclude_scales * s) without
  // sitting together (spread beyond max_spread_scales * s) is explained neither by the pose
  // nor by one offset (the defect model). Carrying at least this share of the near points, it
  // makes the pose untrusted (RegistrationFlag::kUnexplainedFace): a pose slid along a
  // direction its fitted faces leave free (a cylinder along its axis, a plane in itself) maps
  // such a face onto a neighbour, and the covariance of the fitted points cannot see that. A
  // bump leaves most of its face on the surface (median near 0); a smaller face cannot hold
  // the pose against the rest of the part and is only measured. 1: never.
  double max_unexplained_share = 0.05;
  bool Check(std::string* error) const;
};

// One face's points at a pose.
struct FaceOffset {
  int face_id = 0;
  size_t points = 0;       // points whose closest surface point lies on this face (off its boundary)
  double offset_mm = 0.0;  // their median signed distance, mm (+ outside the material on the exact surface)
  double spread_mm = 0.0;  // 1.4826 x their median absolute deviation from offset_mm, mm
  double share = 0.0;      // points / all points near the surface
};

// The faces of the points (scan frame) at pose within radius_mm of surface, by face id.
// Faces without points are left out; a surface without faces (face_id 0) gives none.
std::vector<FaceOffset> MeasureFaceOffsets(const SurfaceModel& surface, const std::vector<Eigen::Vector3d>& points,
                                           const RigidTransform& pose, double radius_mm);

// The faces to exclude from the fit given their offsets at the pose fitted without excluded
// (sorted ids) and the majority's scale s: beyond exclude_scales * s (readmit_scales * s for
// one excluded before) with a spread of at most max_spread_scales * s. Only faces that take
// part in may_exclude (FaceTakesPart) are judged. Sorted ids.
std::vector<int> FacesToExclude(const FaceExclusionOptions& options, const std::vector<FaceOffset>& offsets,
                                const std::vector<int>& excluded, double scale_mm, const FaceMask& may_exclude);

// The faces, not in excluded and taking part in may_exclude, that sit off without sitting
// together and carry at least options.max_unexplained_share of the near points (see there).
std::vector<FaceOffset> UnexplainedFaces(const FaceExclusionOptions& options, const std::vector<FaceOffset>& offsets,
                                         const std::vector<int>& excluded, double scale_mm,
                                         const FaceMask& may_exclude);

}  // namespace cadinspect
