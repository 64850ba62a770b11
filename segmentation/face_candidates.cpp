#include "segmentation/face_candidates.h"

#include <algorithm>
#include <cmath>

#include "cad/nurbs_surface.h"

namespace cadinspect {
namespace {

// Curvatures of an analytic face without exact surface (mesh faces classified by primitive
// fits), w.r.t. the outward normal at the foot.
void PrimitiveCurvature(const Face& face, FaceCandidate* c) {
  if (!face.primitive) return;
  const Primitive& prim = *face.primitive;
  if (face.type == SurfaceType::kPlane) {
    c->gaussian_curvature = 0.0;
    c->mean_curvature = 0.0;
    c->curvature_known = true;
    return;
  }
  if (!(prim.radius_mm > 0.0)) return;
  if (face.type == SurfaceType::kCylinder) {
    const Eigen::Vector3d d = c->foot - prim.origin;
    const Eigen::Vector3d radial = d - d.dot(prim.axis) * prim.axis;
    // Convex (shaft) when the outward normal points away from the axis: H = -1 / (2 R).
    const double sign = c->normal.dot(radial) > 0.0 ? -1.0 : 1.0;
    c->gaussian_curvature = 0.0;
    c->mean_curvature = sign / (2.0 * prim.radius_mm);
    c->curvature_known = true;
  } else if (face.type == SurfaceType::kSphere) {
    const double sign = c->normal.dot(c->foot - prim.origin) > 0.0 ? -1.0 : 1.0;
    c->gaussian_curvature = 1.0 / (prim.radius_mm * prim.radius_mm);
    c->mean_curvature = sign / prim.radius_mm;
    c->curvature_known = true;
  }
}

void Finish(const Eigen::Vector3d& p, FaceCandidate* c) {
  const Eigen::Vector3d d = p - c->foot;
  c->signed_distance_mm = d.dot(c->normal);
  c->distance_mm = d.norm();
  c->tangential_offset_mm = (d - c->signed_distance_mm * c->normal).norm();
}

}  // namespace

void FindFaceCandidates(const CadProjector& projector, const std::vector<PreparedFace>& prepared,
                        const ProjectionOptions& options, const Eigen::Vector3d& p,
                        double radius_mm, std::vector<ClosestPointHit>* hits,
                        std::vector<FaceCandidate>* out) {
  out->clear();
  const CadModel& model = projector.model();
  // The tessellation lies within the chord tolerance of the faces.
  projector.index().ClosestPerFace(p, radius_mm + model.chord_tolerance_mm, hits);
  for (const ClosestPointHit& hit : *hits) {
    if (hit.face_id < 1 || hit.face_id > static_cast<int>(model.faces.size())) continue;
    const Face& face = model.face(hit.face_id);
    FaceCandidate c;
    c.face_id = hit.face_id;
    bool projected = false;
    if (face.has_exact_surface() && static_cast<size_t>(hit.face_id) <= prepared.size()) {
      const SurfaceProjection proj =
          ProjectOntoFace(prepared[hit.face_id - 1], p, projector.SeedUv(hit), options);
      if (proj.found() && proj.exact && proj.foot.allFinite() && proj.normal.allFinite()) {
        c.uv = proj.uv;
        c.foot = proj.foot;
        c.normal = proj.normal;
        c.exact = true;
        projected = true;
        const SurfaceDifferential diff =
            ComputeDifferential(face.SurfaceDerivativesAt(proj.uv.x(), proj.uv.y(), 2));
        if (diff.regular && std::isfinite(diff.mean_curvature) &&
            std::isfinite(diff.gaussian_curvature)) {
          // K does not depend on the normal's side; H changes sign with it.
          c.gaussian_curvature = diff.gaussian_curvature;
          c.mean_curvature = diff.normal.dot(c.normal) >= 0.0 ? diff.mean_curvature
                                                               : -diff.mean_curvature;
          c.curvature_known = true;
        }
      }
    }
    if (!projected) {
      const Mesh& mesh = projector.index().mesh();
      c.foot = hit.point;
      c.normal = mesh.TriangleNormal(static_cast<size_t>(hit.triangle));
      if (!(c.normal.squaredNorm() > 0.5)) continue;  // degenerate triangle: no normal
      c.uv = projector.SeedUv(hit);
      PrimitiveCurvature(face, &c);
    }
    Finish(p, &c);
    out->push_back(c);
  }
  std::sort(out->begin(), out->end(), [](const FaceCandidate& a, const FaceCandidate& b) {
    return a.distance_mm < b.distance_mm || (a.distance_mm == b.distance_mm && a.face_id < b.face_id);
  });
}

}  // namespace cadinspect
