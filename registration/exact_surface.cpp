// The exact-NURBS SurfaceModel (kept apart from the tessellation one so that code using only
// the tessellation does not link the projector).
#include <algorithm>
#include <cmath>

#include "cad/cad_model.h"
#include "cad/projection.h"
#include "common/spatial_order.h"
#include "registration/surface_model.h"

namespace cadinspect {
namespace {

class ExactSurface : public SurfaceModel {
 public:
  explicit ExactSurface(const CadProjector& projector) : projector_(projector) {}
  // In rounds of 64 k points taken in Morton order of the whole set (nearby queries together,
  // as ProjectBatch would order them), reusing one projection buffer: projecting all at once
  // into a fresh buffer of ~90 bytes per point costs page faults and scatters the results
  // over it (the registration's final residuals are the largest call).
  void Closest(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
               std::vector<SurfacePoint>* out) const override {
    constexpr size_t kRound = size_t{1} << 16;
    out->assign(points.size(), SurfacePoint{});
    const std::vector<uint32_t> order = SpatialOrder(points);
    std::vector<Eigen::Vector3d> round_points;
    std::vector<SurfaceProjection> proj;
    for (size_t first = 0; first < points.size(); first += kRound) {
      const size_t last = std::min(points.size(), first + kRound);
      round_points.resize(last - first);
      for (size_t k = first; k < last; ++k) round_points[k - first] = points[order[k]];
      projector_.ProjectBatch(round_points, max_distance_mm, &proj);
      for (size_t k = 0; k < proj.size(); ++k) {
        const SurfaceProjection& p = proj[k];
        if (!p.found() || !std::isfinite(p.signed_distance_mm)) continue;
        const double d = (round_points[k] - p.foot).norm();
        if (d > max_distance_mm) continue;
        (*out)[order[first + k]] = {p.foot, p.normal, d, true, p.on_boundary, p.face_id};
      }
    }
  }
  Eigen::AlignedBox3d BoundingBox() const override { return projector_.model().BoundingBox(); }
  std::vector<Eigen::Vector3d> SamplePoints(size_t count, uint64_t seed) const override {
    return SampleMeshSurface(projector_.model().mesh, count, seed);
  }
  int NumFaces() const override { return static_cast<int>(projector_.model().faces.size()); }

 private:
  const CadProjector& projector_;
};

}  // namespace

std::unique_ptr<SurfaceModel> MakeExactSurface(const CadProjector& projector) {
  return std::make_unique<ExactSurface>(projector);
}

}  // namespace cadinspect
