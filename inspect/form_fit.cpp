#include "inspect/form_fit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/units.h"

namespace cadinspect {
namespace {

constexpr double kMadToSigma = 1.4826;  // 1 / Phi^-1(3/4): MAD -> sigma at the normal law

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  return m;
}

// 1.4826 * median |r - median r| (breakdown point 50 %).
double MadScale(const std::vector<double>& r) {
  const double med = Median(r);
  std::vector<double> dev(r.size());
  for (size_t i = 0; i < r.size(); ++i) dev[i] = std::abs(r[i] - med);
  return kMadToSigma * Median(dev);
}

// A fitted primitive of any kind behind one interface for the IRLS loop.
struct AnyFit {
  SurfaceType type = SurfaceType::kPlane;
  PlaneFit plane;
  SphereFit sphere;
  CylinderFit cylinder;
  ConeFit cone;
  const FitQuality& quality() const {
    switch (type) {
      case SurfaceType::kSphere: return sphere;
      case SurfaceType::kCylinder: return cylinder;
      case SurfaceType::kCone: return cone;
      default: return plane;
    }
  }
};

// One weighted fit, started from prev when it holds a usable fit (else from nominal or the
// fit's own algebraic start).
AnyFit Fit(SurfaceType type, const std::vector<Eigen::Vector3d>& pts, const std::vector<double>* w,
           const Primitive* nominal, const Eigen::Vector3d& plane_outward, const AnyFit* prev,
           const PrimitiveFitOptions& lm) {
  AnyFit out;
  out.type = type;
  const bool warm = prev && prev->quality().ok();
  switch (type) {
    case SurfaceType::kPlane:
      out.plane = FitPlane(pts, w, &plane_outward);
      break;
    case SurfaceType::kSphere: {
      SphereFit start;
      if (!warm && nominal) {
        start.centre = nominal->origin;
        start.radius_mm = nominal->radius_mm;
      }
      const bool have = warm || (nominal && nominal->radius_mm > 0.0);
      out.sphere = FitSphere(pts, w, lm, warm ? &prev->sphere : (have ? &start : nullptr));
      break;
    }
    case SurfaceType::kCylinder: {
      CylinderFit start;
      const Eigen::Vector3d* hint = nominal ? &nominal->axis : nullptr;
      if (!warm && nominal) {
        start.point = nominal->origin;
        start.axis = nominal->axis;
        start.radius_mm = nominal->radius_mm;
      }
      const bool have = warm || (nominal && nominal->radius_mm > 0.0);
      out.cylinder = FitCylinder(pts, w, hint, lm, warm ? &prev->cylinder : (have ? &start : nullptr));
      break;
    }
    case SurfaceType::kCone: {
      ConeFit start;
      const Eigen::Vector3d* hint = nominal ? &nominal->axis : nullptr;
      const bool have = warm || (nominal && nominal->half_angle_rad > 0.0);
      if (!warm && have) {
        // Apex form -> reference-point form at the apex's distance 1 along the axis.
        start.axis = nominal->axis;
        start.point = nominal->origin + nominal->axis;
        start.half_angle_rad = nominal->half_angle_rad;
        start.radius_mm = nominal->radius_mm + std::tan(nominal->half_angle_rad);
      }
      out.cone = FitCone(pts, w, hint, lm, warm ? &prev->cone : (have ? &start : nullptr));
      break;
    }
    default: break;
  }
  return out;
}

// Angle between two directions ignoring sign, degrees.
double AxisAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return DegFromRad(std::acos(c));
}

// Signed orthogonal distances of points to a nominal primitive (the fits' sign conventions;
// a plane's normal is its axis).
std::vector<double> NominalResiduals(SurfaceType type, const Primitive& p, const std::vector<Eigen::Vector3d>& pts) {
  std::vector<double> r(pts.size());
  const Eigen::Vector3d a = p.axis.normalized();
  const double ct = std::cos(p.half_angle_rad);
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d d = pts[i] - p.origin;
    const double h = d.dot(a), rho = (d - h * a).norm();
    switch (type) {
      case SurfaceType::kPlane: r[i] = h; break;
      case SurfaceType::kSphere: r[i] = d.norm() - p.radius_mm; break;
      case SurfaceType::kCylinder: r[i] = rho - p.radius_mm; break;
      default: r[i] = (rho - p.radius_mm - h * std::tan(p.half_angle_rad)) * ct; break;  // cone
    }
  }
  return r;
}

double DistanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d d = p - origin;
  return (d - d.dot(axis) * axis).norm();
}

}  // namespace

const char* ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kLeastSquares: return "least_squares";
    case RobustLoss::kHuber: return "huber";
    case RobustLoss::kTukey: return "tukey";
  }
  return "least_squares";
}

bool FromString(const std::string& text, RobustLoss* loss) {
  for (RobustLoss l : {RobustLoss::kLeastSquares, RobustLoss::kHuber, RobustLoss::kTukey}) {
    if (text == ToString(l)) {
      *loss = l;
      return true;
    }
  }
  return false;
}

double RobustWeight(RobustLoss loss, double r, double s, double tuning) {
  const double u = std::abs(r) / s;
  switch (loss) {
    case RobustLoss::kLeastSquares: return 1.0;
    case RobustLoss::kHuber: return u <= tuning ? 1.0 : tuning / u;
    case RobustLoss::kTukey: {
      if (u >= tuning) return 0.0;
      const double t = 1.0 - (u / tuning) * (u / tuning);
      return t * t;
    }
  }
  return 1.0;
}

bool FormFitOptions::Check(std::string* error) const {
  std::ostringstream m;
  if (!(huber_k > 0.0)) m << "FormFitOptions::huber_k = " << huber_k << ", must be > 0";
  else if (!(tukey_c > 0.0)) m << "FormFitOptions::tukey_c = " << tukey_c << ", must be > 0";
  else if (max_irls_iterations < 1) m << "FormFitOptions::max_irls_iterations = " << max_irls_iterations << ", must be >= 1";
  else if (!(irls_tolerance > 0.0)) m << "FormFitOptions::irls_tolerance = " << irls_tolerance << ", must be > 0";
  else if (!(inlier_sigmas > 0.0)) m << "FormFitOptions::inlier_sigmas = " << inlier_sigmas << ", must be > 0";
  else if (!(min_scale_mm > 0.0)) m << "FormFitOptions::min_scale_mm = " << min_scale_mm << ", must be > 0";
  else return lm.Check(error);
  if (error) *error = m.str();
  return false;
}

bool IsFormFittable(SurfaceType type) {
  return type == SurfaceType::kPlane || type == SurfaceType::kCylinder || type == SurfaceType::kSphere ||
         type == SurfaceType::kCone;
}

double MinimumZoneFlatness(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& start_normal) {
  if (points.size() < 3) return 0.0;
  Eigen::Vector3d normal = start_normal.normalized();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  // Orthogonal width of the points along the normal of slope (a, b) in the frame (e1, e2, n).
  Eigen::Matrix3d frame;
  auto width = [&](const Eigen::Vector2d& ab) {
    const Eigen::Vector3d n = (frame.col(2) - ab(0) * frame.col(0) - ab(1) * frame.col(1)).normalized();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : points) {
      const double h = (p - centroid).dot(n);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
    return hi - lo;
  };
  double extent = 0.0;
  for (const auto& p : points) extent = std::max(extent, (p - centroid).norm());
  double best = 0.0;
  // Nelder–Mead on the two slopes, restarted in a frame re-centred on the best normal: the
  // width is a convex function of the slopes (max minus min of affine functions, divided by a
  // factor that is stationary at the frame's centre), so restarts reach its minimum.
  for (int round = 0; round < 4; ++round) {
    frame.col(2) = normal;
    frame.col(0) = normal.unitOrthogonal();
    frame.col(1) = normal.cross(frame.col(0));
    const double w0 = width(Eigen::Vector2d::Zero());
    const double step = std::max(w0 / std::max(extent, 1e-12), 1e-9);
    std::vector<Eigen::Vector2d> x = {Eigen::Vector2d::Zero(), {step, 0.0}, {0.0, step}};
    std::vector<double> f = {w0, width(x[1]), width(x[2])};
    for (int it = 0; it < 400; ++it) {
      std::vector<int> order = {0, 1, 2};
      std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
      const int b = order[0], m = order[1], w = order[2];
      if ((x[w] - x[b]).norm() < 1e-13 && (x[m] - x[b]).norm() < 1e-13) break;
      const Eigen::Vector2d c = 0.5 * (x[b] + x[m]);
      const Eigen::Vector2d r = c + (c - x[w]);
      const double fr = width(r);
      if (fr < f[b]) {
        const Eigen::Vector2d e = c + 2.0 * (c - x[w]);
        const double fe = width(e);
        if (fe < fr) { x[w] = e; f[w] = fe; } else { x[w] = r; f[w] = fr; }
      } else if (fr < f[m]) {
        x[w] = r;
        f[w] = fr;
      } else {
        const Eigen::Vector2d k = c + 0.5 * (x[w] - c);
        const double fk = width(k);
        if (fk < f[w]) {
          x[w] = k;
          f[w] = fk;
        } else {  // shrink towards the best vertex
          for (int j : {m, w}) {
            x[j] = x[b] + 0.5 * (x[j] - x[b]);
            f[j] = width(x[j]);
          }
        }
      }
    }
    const int b = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
    normal = (frame.col(2) - x[b](0) * frame.col(0) - x[b](1) * frame.col(1)).normalized();
    best = f[b];
  }
  return best;
}

FormFitResult FitForm(SurfaceType type, const std::vector<Eigen::Vector3d>& points_in_cad,
                      const Primitive* nominal, double outward_sign, const FormFitOptions& options) {
  FormFitResult r;
  r.type = type;
  r.points = static_cast<int>(points_in_cad.size());
  if (!IsFormFittable(type)) {
    r.message = std::string("no form fit for a ") + ToString(type) + " face";
    return r;
  }
  const double sign = outward_sign < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector3d plane_outward = nominal ? Eigen::Vector3d(sign * nominal->axis) : Eigen::Vector3d::UnitZ();
  // Residuals in material terms (+ = outside the material) whatever the primitive's own sign.
  const double residual_sign = type == SurfaceType::kPlane ? 1.0 : sign;

  AnyFit fit = Fit(type, points_in_cad, nullptr, nominal, plane_outward, nullptr, options.lm);
  if (!fit.quality().ok()) {
    r.message = "least-squares fit failed: " + fit.quality().message;
    return r;
  }
  r.least_squares_rms_mm = fit.quality().rms_mm;
  // Start of the robust stage: the least-squares fit or the nominal, whichever has the
  // smaller MAD (an LMedS-like choice: with many one-sided outliers the least-squares fit is
  // dragged off while the nominal, placed by a 50 %-breakdown registration, is not).
  std::vector<double> start_residuals = fit.quality().residuals_mm;
  bool start_at_nominal = false;
  if (nominal) {
    const std::vector<double> nominal_residuals = NominalResiduals(type, *nominal, points_in_cad);
    if (MadScale(nominal_residuals) < MadScale(start_residuals)) {
      start_residuals = nominal_residuals;
      start_at_nominal = true;
    }
  }
  double scale = std::max(MadScale(start_residuals), options.min_scale_mm);
  std::vector<double> w(points_in_cad.size(), 1.0);
  // Huber IRLS with the scale re-estimated each round, then Tukey with the scale fixed at the
  // Huber fit's MAD (a redescending loss needs a fixed scale to converge).
  bool first = true;
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kTukey}) {
    const double tuning = loss == RobustLoss::kHuber ? options.huber_k : options.tukey_c;
    double previous_rms = fit.quality().rms_mm;
    for (int it = 0; it < options.max_irls_iterations; ++it) {
      const std::vector<double>& res = first ? start_residuals : fit.quality().residuals_mm;
      for (size_t i = 0; i < w.size(); ++i) w[i] = RobustWeight(loss, res[i], scale, tuning);
      AnyFit next = Fit(type, points_in_cad, &w, nominal, plane_outward, (first && start_at_nominal) ? nullptr : &fit,
                        options.lm);
      first = false;
      if (!next.quality().ok()) break;  // keep the last good fit (e.g. all weights vanished)
      fit = next;
      if (loss == RobustLoss::kHuber) scale = std::max(MadScale(fit.quality().residuals_mm), options.min_scale_mm);
      const double rms = fit.quality().rms_mm;
      if (std::abs(rms - previous_rms) <= options.irls_tolerance * std::max(previous_rms, options.min_scale_mm)) break;
      previous_rms = rms;
    }
  }
  r.loss = RobustLoss::kTukey;
  r.outward_sign = sign;
  r.robust_scale_mm = scale;
  r.fitted = true;

  const std::vector<double>& res = fit.quality().residuals_mm;
  r.residuals_mm.resize(res.size());
  r.inlier.assign(res.size(), 0);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum_sq = 0.0;
  std::vector<Eigen::Vector3d> inlier_points;
  for (size_t i = 0; i < res.size(); ++i) {
    r.residuals_mm[i] = residual_sign * res[i];
    if (std::abs(res[i]) <= options.inlier_sigmas * scale) {
      r.inlier[i] = 1;
      ++r.inliers;
      lo = std::min(lo, r.residuals_mm[i]);
      hi = std::max(hi, r.residuals_mm[i]);
      sum_sq += res[i] * res[i];
      if (type == SurfaceType::kPlane && options.minimum_zone) inlier_points.push_back(points_in_cad[i]);
    }
  }
  if (r.inliers > 0) {
    r.min_residual_mm = lo;
    r.max_residual_mm = hi;
    r.form_error_mm = hi - lo;
    r.rms_mm = std::sqrt(sum_sq / r.inliers);
  }

  switch (type) {
    case SurfaceType::kPlane:
      r.point = fit.plane.point;
      r.axis = fit.plane.normal;
      if (options.minimum_zone && inlier_points.size() >= 3) {
        r.minimum_zone_mm = std::min(MinimumZoneFlatness(inlier_points, r.axis), r.form_error_mm);
      }
      break;
    case SurfaceType::kSphere:
      r.point = fit.sphere.centre;
      r.radius_mm = fit.sphere.radius_mm;
      break;
    case SurfaceType::kCylinder:
      r.point = fit.cylinder.point;
      r.axis = fit.cylinder.axis;
      r.radius_mm = fit.cylinder.radius_mm;
      break;
    case SurfaceType::kCone:
      r.point = fit.cone.point;
      r.axis = fit.cone.axis;
      r.radius_mm = fit.cone.radius_mm;
      r.half_angle_rad = fit.cone.half_angle_rad;
      break;
    default: break;
  }

  if (nominal) {
    r.has_nominal = true;
    const Eigen::Vector3d nominal_axis = nominal->axis.normalized();
    switch (type) {
      case SurfaceType::kPlane:
        r.axis_angle_deg = AxisAngleDeg(r.axis, nominal_axis);
        r.position_mm = (r.point - nominal->origin).dot(plane_outward);
        break;
      case SurfaceType::kSphere:
        r.position_mm = (r.point - nominal->origin).norm();
        r.nominal_radius_mm = nominal->radius_mm;
        break;
      case SurfaceType::kCylinder:
        r.axis_angle_deg = AxisAngleDeg(r.axis, nominal_axis);
        r.position_mm = DistanceToLine(r.point, nominal->origin, nominal_axis);
        r.nominal_radius_mm = nominal->radius_mm;
        break;
      case SurfaceType::kCone: {
        r.axis_angle_deg = AxisAngleDeg(r.axis, nominal_axis);
        r.position_mm = DistanceToLine(r.point, nominal->origin, nominal_axis);
        const double h = (r.point - nominal->origin).dot(nominal_axis);
        r.nominal_radius_mm = nominal->radius_mm + h * std::tan(nominal->half_angle_rad);
        r.half_angle_deviation_deg = DegFromRad(r.half_angle_rad - nominal->half_angle_rad);
        break;
      }
      default: break;
    }
    if (std::isfinite(r.nominal_radius_mm)) {
      r.radius_deviation_mm = r.radius_mm - r.nominal_radius_mm;
      r.size_excess_mm = sign * r.radius_deviation_mm;
    }
  }
  return r;
}

}  // namespace cadinspect
