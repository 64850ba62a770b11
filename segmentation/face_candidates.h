#pragma once
// Candidate faces of a scan point ("Visual system for fast and automated inspection of 3D parts"
// §5.1, docs/references.md): every face whose tessellation lies within the search distance, each
// projected exactly onto its NURBS (cad/projection.h), with the outward normal and the curvatures
// of the surface at the foot point.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "cad/closest_point.h"
#include "cad/projection.h"

namespace cadinspect {

struct FaceCandidate {
  int face_id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();    // mm
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); // outward unit normal at the foot
  double signed_distance_mm = 0.0;  // (p - foot) . normal, + outside the material
  double distance_mm = 0.0;         // |p - foot|
  // Part of p - foot along the tangent plane, mm: ~0 when p lies over the face, the distance
  // beyond the trimming boundary when the foot is clamped to it.
  double tangential_offset_mm = 0.0;
  // K (1/mm^2) and H (1/mm) of the face at the foot w.r.t. the outward normal; valid only when
  // curvature_known (false at singular points and on free-form mesh faces).
  double gaussian_curvature = 0.0;
  double mean_curvature = 0.0;
  bool curvature_known = false;
  bool exact = false;  // from the exact NURBS (false: tessellation)
};

// Faces with a tessellation triangle within radius_mm of p, projected onto their exact
// surface (faces without one keep the triangle's closest point and normal, with curvatures
// from their Primitive when they have one), sorted by distance_mm, nearest first.
// prepared[id - 1] is the PreparedFace of face id (CadProjector::prepared_faces); hits is
// scratch space reused between calls.
void FindFaceCandidates(const CadProjector& projector, const std::vector<PreparedFace>& prepared,
                        const ProjectionOptions& options, const Eigen::Vector3d& p,
                        double radius_mm, std::vector<ClosestPointHit>* hits,
                        std::vector<FaceCandidate>* out);

}  // namespace cadinspect
