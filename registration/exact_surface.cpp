// The exact-NURBS SurfaceModel (kept apart from the tessellation one so that code using only
// the tessellation does not link the projector).
#include <cmath>

#include "cad/cad_model.h"
#include "cad/projection.h"
#include "registration/surface_model.h"

namespace cadinspect {
namespace {

class ExactSurface : public SurfaceModel {
 public:
  explicit ExactSurface(const CadProjector& projector) : projector_(projector) {}
  void Closest(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
               std::vector<SurfacePoint>* out) const override {
    std::vector<SurfaceProjection> proj;
    projector_.ProjectBatch(points, max_distance_mm, &proj);
    out->assign(points.size(), SurfacePoint{});
    for (size_t i = 0; i < points.size(); ++i) {
      const SurfaceProjection& p = proj[i];
      if (!p.found() || !std::isfinite(p.signed_distance_mm)) continue;
      const double d = (points[i] - p.foot).norm();
      if (d > max_distance_mm) continue;
      (*out)[i] = {p.foot, p.normal, d, true, p.on_boundary};
    }
  }
  Eigen::AlignedBox3d BoundingBox() const override { return projector_.model().BoundingBox(); }
  std::vector<Eigen::Vector3d> SamplePoints(size_t count, uint64_t seed) const override {
    return SampleMeshSurface(projector_.model().mesh, count, seed);
  }

 private:
  const CadProjector& projector_;
};

}  // namespace

std::unique_ptr<SurfaceModel> MakeExactSurface(const CadProjector& projector) {
  return std::make_unique<ExactSurface>(projector);
}

}  // namespace cadinspect
