#pragma once
// A face's surface evaluated by OpenCASCADE itself: the exact form of faces whose surface has no
// exact NURBS (an offset of a free-form surface, a revolved offset curve, a parametrisation no
// closed-form map reaches). Slower to evaluate than NurbsSurface, with the same interface.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cad/nurbs_surface.h"

class Geom_Surface;  // OpenCASCADE; the headers stay out of ours
namespace opencascade {
template <class T>
class handle;
}

namespace cadinspect {

// Immutable and cheap to copy (the OpenCASCADE surface is shared). Const evaluation of Geom
// surfaces keeps no cache, so one object serves every TBB worker at once.
class OcctSurface {
 public:
  // The surface in the model's frame (BRep_Tool::Surface, location applied).
  explicit OcctSurface(const opencascade::handle<Geom_Surface>& surface);

  // Point and derivatives up to `order` (0, 1 or 2) at (u, v), mm per unit parameter; all NaN
  // where OpenCASCADE cannot evaluate (an offset surface at a singular point of its basis).
  SurfaceDerivatives Derivatives(double u, double v, int order = 2) const;
  Eigen::Vector3d Evaluate(double u, double v) const;

  // The surface's own parameter range (infinite where it is unbounded) and periods (0 in a
  // direction that is not periodic).
  const Eigen::AlignedBox2d& bounds() const;
  double period_u() const;
  double period_v() const;
  // OpenCASCADE's class name ("Geom_OffsetSurface", ...).
  std::string type_name() const;

  // The surface as OpenCASCADE's binary BRep record: Deserialize gives it back bit for bit.
  std::string Serialize() const;
  // nullopt with *error when the bytes are no such record.
  static std::optional<OcctSurface> Deserialize(std::string_view bytes, std::string* error);

  const opencascade::handle<Geom_Surface>& handle() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace cadinspect
