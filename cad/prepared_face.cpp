#include "cad/prepared_face.h"

#include <cmath>

namespace cadinspect {
namespace {

// True when the face spans the surface's whole range `full` along direction k (domain is the
// face's box) and the surface closes on itself there: seam points coincide to closure_mm.
template <class Surface>
bool ClosesAcross(const Surface& s, const Eigen::AlignedBox2d& full, const Eigen::AlignedBox2d& domain,
                  int k, double closure_mm) {
  const double range = full.max()[k] - full.min()[k];
  if (!std::isfinite(range) || std::abs(domain.min()[k] - full.min()[k]) > 1e-12 * range ||
      std::abs(domain.max()[k] - full.max()[k]) > 1e-12 * range)
    return false;
  for (int i = 0; i <= 4; ++i) {
    const double o = full.min()[1 - k] + (full.max()[1 - k] - full.min()[1 - k]) * i / 4.0;
    const Eigen::Vector3d a = k == 0 ? s.Evaluate(full.min()[0], o) : s.Evaluate(o, full.min()[1]);
    const Eigen::Vector3d b = k == 0 ? s.Evaluate(full.max()[0], o) : s.Evaluate(o, full.max()[1]);
    if (!((a - b).norm() <= closure_mm)) return false;
  }
  return true;
}

}  // namespace

PreparedFace::PreparedFace(const Face& face) : face_(&face), trim_(face) {
  domain_ = face.uv_domain;
  if (face.surface) {
    const NurbsSurface& s = *face.surface;
    const Eigen::AlignedBox2d full(Eigen::Vector2d(s.u_min(), s.v_min()), Eigen::Vector2d(s.u_max(), s.v_max()));
    domain_ = face.uv_domain.isEmpty() ? full : face.uv_domain.intersection(full);
    if (domain_.isEmpty()) domain_ = full;
    Eigen::AlignedBox3d net;
    for (const Eigen::Vector3d& c : s.control_points()) net.extend(c);
    const double closure_mm = 1e-9 * (1.0 + net.diagonal().norm());
    for (int k = 0; k < 2; ++k) periodic_[k] = ClosesAcross(s, full, domain_, k, closure_mm);
  } else if (face.occt_surface) {
    // The face's own parameters: OpenCASCADE evaluates there even where the pcurves reach a
    // little past a B-spline's knots, so the domain is not cut to the surface's bounds.
    const OcctSurface& s = *face.occt_surface;
    const double closure_mm = 1e-9 * (1.0 + face.bbox.diagonal().norm());
    for (int k = 0; k < 2; ++k) {
      const double period = k == 0 ? s.period_u() : s.period_v();
      if (period > 0.0 && domain_.sizes()[k] >= period * (1.0 - 1e-12)) {
        domain_.max()[k] = domain_.min()[k] + period;
        periodic_[k] = true;
      } else {
        // The surface's range along k, the face's along the other direction (which may be
        // unbounded on the surface, an extrusion's).
        Eigen::AlignedBox2d full = domain_;
        full.min()[k] = s.bounds().min()[k];
        full.max()[k] = s.bounds().max()[k];
        periodic_[k] = ClosesAcross(s, full, domain_, k, closure_mm);
      }
    }
  }
  untrimmed_ = face.has_exact_surface() && trim_.is_rectangle() && trim_.bounds().contains(domain_);
}

}  // namespace cadinspect
