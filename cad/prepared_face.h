#pragma once
// A face made ready for repeated projections onto its exact surface (NURBS or OpenCASCADE's).

#include <Eigen/Geometry>

#include "cad/cad_model.h"
#include "cad/trim_region.h"

namespace cadinspect {

// A face made ready for repeated projections: its trim accelerator, its parametric box (a NURBS
// face's uv_domain within the surface's domain; an OpenCASCADE face's own uv_domain, one period
// long where it wraps) and which directions close on themselves (a full cylinder's seam), where
// Newton wraps instead of clamping. The face must outlive it.
class PreparedFace {
 public:
  explicit PreparedFace(const Face& face);
  const Face& face() const { return *face_; }
  const TrimRegion& trim() const { return trim_; }
  const Eigen::AlignedBox2d& domain() const { return domain_; }
  bool periodic_u() const { return periodic_[0]; }
  bool periodic_v() const { return periodic_[1]; }
  // True when the trim is the domain rectangle itself (no point-in-trim test needed).
  bool untrimmed() const { return untrimmed_; }

 private:
  const Face* face_;
  TrimRegion trim_;
  Eigen::AlignedBox2d domain_;
  bool periodic_[2] = {false, false};
  bool untrimmed_ = false;
};

}  // namespace cadinspect
