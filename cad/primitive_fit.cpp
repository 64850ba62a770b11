#include "cad/primitive_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cadinspect {
namespace {

using Termination = FitQuality::Termination;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this distance to the axis (in units of the data scale) a point's radial direction is
// undefined; its Jacobian row then uses a zero radial direction.
constexpr double kTinyRadius = 1e-14;

// Points moved to their weighted centroid and divided by their RMS spread, so that every LM
// parameter is dimensionless and of order one (tolerances then apply uniformly).
struct Normalised {
  std::vector<Eigen::Vector3d> q;
  std::vector<double> w;  // all ones when the caller passed none
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();  // of q, weighted, divided by sum w
};

// Validates inputs and normalises; returns false with termination/message set on failure.
bool Prepare(const std::vector<Eigen::Vector3d>& points, const std::vector<double>* weights,
             int min_points, const char* what, Normalised* n, FitQuality* quality) {
  auto fail = [&](Termination t, const std::string& m) {
    quality->termination = t;
    quality->message = std::string(what) + ": " + m;
    return false;
  };
  if (weights && weights->size() != points.size()) {
    std::ostringstream m;
    m << weights->size() << " weights for " << points.size() << " points";
    return fail(Termination::kDegenerate, m.str());
  }
  n->w.assign(points.size(), 1.0);
  int positive = 0;
  double sum_w = 0.0;
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    if (weights) n->w[i] = (*weights)[i];
    if (!std::isfinite(n->w[i]) || n->w[i] < 0.0) return fail(Termination::kDegenerate, "weight " + std::to_string(i) + " is negative or not finite");
    if (!points[i].allFinite()) return fail(Termination::kDegenerate, "point " + std::to_string(i) + " is not finite");
    if (n->w[i] > 0.0) ++positive;
    sum_w += n->w[i];
    sum_p += n->w[i] * points[i];
  }
  if (positive < min_points) {
    return fail(Termination::kTooFewPoints, std::to_string(positive) + " points with positive weight, need " +
                                                   std::to_string(min_points));
  }
  n->centroid = sum_p / sum_w;
  double spread = 0.0;
  for (size_t i = 0; i < points.size(); ++i) spread += n->w[i] * (points[i] - n->centroid).squaredNorm();
  n->scale = std::sqrt(spread / sum_w);
  if (!(n->scale > 0.0)) return fail(Termination::kDegenerate, "all points coincide");
  n->q.resize(points.size());
  n->scatter.setZero();
  for (size_t i = 0; i < points.size(); ++i) {
    n->q[i] = (points[i] - n->centroid) / n->scale;
    n->scatter += n->w[i] * n->q[i] * n->q[i].transpose();
  }
  n->scatter /= sum_w;
  return true;
}

void FinishQuality(const std::vector<double>& w, FitQuality* quality) {
  double sum = 0.0, sum_w = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    sum += w[i] * quality->residuals_mm[i] * quality->residuals_mm[i];
    sum_w += w[i];
  }
  quality->rms_mm = sum_w > 0.0 ? std::sqrt(sum / sum_w) : 0.0;
}

// Levenberg–Marquardt with Marquardt's diagonal scaling on a state that is updated by a
// model-specific retraction (the cylinder and cone live on a moving frame). Model::At(state)
// gives an evaluator with what is constant over the points (transposed frame, cos/sin of the
// cone angle) worked out once: Residual(q), and ResidualAndRow(q, &row) with row = d residual
// / d delta at 0.
template <int N, class Model>
double RunLevenbergMarquardt(const Model& model, const Normalised& n, const PrimitiveFitOptions& options,
                             typename Model::State* state, FitQuality* quality) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  auto cost_of = [&](const typename Model::State& s) {
    const typename Model::At at(s);
    double c = 0.0;
    for (size_t i = 0; i < n.q.size(); ++i) {
      if (n.w[i] == 0.0) continue;
      const double r = at.Residual(n.q[i]);
      c += n.w[i] * r * r;
    }
    return c;
  };
  double cost = cost_of(*state);
  if (!std::isfinite(cost)) {
    quality->termination = Termination::kDegenerate;
    quality->message = "start is not finite";
    return kInf;
  }
  double lambda = -1.0;
  quality->termination = Termination::kMaxIterations;
  quality->iterations = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    quality->iterations = it + 1;
    Mat a = Mat::Zero();
    Vec g = Vec::Zero();
    Vec row;
    const typename Model::At at(*state);
    for (size_t i = 0; i < n.q.size(); ++i) {
      if (n.w[i] == 0.0) continue;
      const double r = at.ResidualAndRow(n.q[i], &row);
      a.noalias() += n.w[i] * row * row.transpose();
      g.noalias() += n.w[i] * r * row;
    }
    const double mean_diag = a.trace() / N;
    if (!(mean_diag > 0.0) || !std::isfinite(mean_diag)) {
      quality->termination = Termination::kDegenerate;
      quality->message = "Jacobian vanishes";
      return cost;
    }
    if (lambda < 0.0) lambda = options.initial_damping;
    bool accepted = false;
    while (!accepted) {
      Mat damped = a;
      for (int k = 0; k < N; ++k) damped(k, k) += lambda * std::max(a(k, k), 1e-12 * mean_diag);
      const Vec delta = damped.ldlt().solve(-g);
      if (!delta.allFinite()) {
        lambda *= 10.0;
      } else {
        const typename Model::State candidate = model.Retract(*state, delta);
        const double c = cost_of(candidate);
        if (std::isfinite(c) && c <= cost) {
          accepted = true;
          const bool small_step = delta.cwiseAbs().maxCoeff() < options.step_tolerance;
          const bool small_gain = cost - c <= options.cost_tolerance * cost;
          *state = candidate;
          cost = c;
          lambda = std::max(lambda * 0.1, 1e-15);
          if (small_step || small_gain) {
            quality->termination = Termination::kConverged;
            return cost;
          }
        } else {
          lambda *= 10.0;
        }
      }
      // No step decreases the cost any more within rounding: a stationary point.
      if (!accepted && lambda > 1e14) {
        quality->termination = Termination::kConverged;
        return cost;
      }
    }
  }
  return cost;
}

// ---------------------------------------------------------------------------------------------
// Sphere: state (centre, radius) in normalised coordinates; delta = (dc, dr).

struct SphereModel {
  struct State {
    Eigen::Vector3d c;
    double r;
  };
  struct At {
    explicit At(const State& state) : s(state) {}
    State s;
    double Residual(const Eigen::Vector3d& q) const { return (q - s.c).norm() - s.r; }
    double ResidualAndRow(const Eigen::Vector3d& q, Eigen::Matrix<double, 4, 1>* row) const {
      const Eigen::Vector3d d = q - s.c;
      const double len = d.norm();
      const Eigen::Vector3d u = len > kTinyRadius ? Eigen::Vector3d(d / len) : Eigen::Vector3d::Zero();
      *row << -u, -1.0;
      return len - s.r;
    }
  };
  State Retract(const State& s, const Eigen::Matrix<double, 4, 1>& delta) const {
    return {s.c + delta.head<3>(), s.r + delta(3)};
  }
};

// ---------------------------------------------------------------------------------------------
// Cylinder and cone: a local frame (columns e1, e2, axis) at a point c on the axis nearest the
// centroid (the origin of normalised coordinates). delta = (x0, y0, alpha, beta, dr[, dtheta]):
// new point c + R (x0, y0, 0), new axis R (alpha, beta, 1)/|.| (NPL/Forbes parametrisation).

struct AxisFrame {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();  // local -> normalised
  Eigen::Vector3d axis() const { return rot.col(2); }
};

Eigen::Matrix3d FrameWithAxis(const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized());
  return q.toRotationMatrix();
}

// Moves the frame by (x0, y0, alpha, beta); returns the axial shift t applied when re-centring.
double MoveFrame(AxisFrame* f, double x0, double y0, double alpha, double beta) {
  const Eigen::Vector3d c1 = f->c + f->rot * Eigen::Vector3d(x0, y0, 0.0);
  const Eigen::Vector3d a_local = Eigen::Vector3d(alpha, beta, 1.0).normalized();
  f->rot = f->rot * Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), a_local).toRotationMatrix();
  const Eigen::Vector3d a = f->axis();
  const double t = (Eigen::Vector3d::Zero() - c1).dot(a);
  f->c = c1 + t * a;
  return t;
}

struct CylinderModel {
  struct State {
    AxisFrame frame;
    double r;
  };
  // Normalised coordinates are of order one: sqrt(x^2 + y^2) needs no hypot (which costs
  // several times more and guards against overflow that cannot happen here).
  struct At {
    explicit At(const State& s) : rt(s.frame.rot.transpose()), c(s.frame.c), r(s.r) {}
    Eigen::Matrix3d rt;
    Eigen::Vector3d c;
    double r;
    double Residual(const Eigen::Vector3d& q) const {
      const Eigen::Vector3d l = rt * (q - c);
      return std::sqrt(l.x() * l.x() + l.y() * l.y()) - r;
    }
    double ResidualAndRow(const Eigen::Vector3d& q, Eigen::Matrix<double, 5, 1>* row) const {
      const Eigen::Vector3d l = rt * (q - c);
      const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
      const double ux = rho > kTinyRadius ? l.x() / rho : 0.0;
      const double uy = rho > kTinyRadius ? l.y() / rho : 0.0;
      *row << -ux, -uy, -ux * l.z(), -uy * l.z(), -1.0;
      return rho - r;
    }
  };
  State Retract(const State& s, const Eigen::Matrix<double, 5, 1>& d) const {
    State out = s;
    MoveFrame(&out.frame, d(0), d(1), d(2), d(3));
    out.r += d(4);
    return out;
  }
};

struct ConeModel {
  struct State {
    AxisFrame frame;
    double r;
    double theta;
  };
  struct At {
    explicit At(const State& s)
        : rt(s.frame.rot.transpose()), c(s.frame.c), r(s.r), ct(std::cos(s.theta)), st(std::sin(s.theta)) {}
    Eigen::Matrix3d rt;
    Eigen::Vector3d c;
    double r, ct, st;
    double Residual(const Eigen::Vector3d& q) const {
      const Eigen::Vector3d l = rt * (q - c);
      const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
      return (rho - r) * ct - l.z() * st;
    }
    double ResidualAndRow(const Eigen::Vector3d& q, Eigen::Matrix<double, 6, 1>* row) const {
      const Eigen::Vector3d l = rt * (q - c);
      const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
      const double ux = rho > kTinyRadius ? l.x() / rho : 0.0;
      const double uy = rho > kTinyRadius ? l.y() / rho : 0.0;
      *row << -ux * ct, -uy * ct, -ux * l.z() * ct - l.x() * st, -uy * l.z() * ct - l.y() * st, -ct,
          -(rho - r) * st - l.z() * ct;
      return (rho - r) * ct - l.z() * st;
    }
  };
  State Retract(const State& s, const Eigen::Matrix<double, 6, 1>& d) const {
    State out = s;
    out.r += d(4);
    out.theta += d(5);
    const double t = MoveFrame(&out.frame, d(0), d(1), d(2), d(3));
    // Re-centring slides the reference point along the axis; the radius follows the cone.
    out.r += t * std::tan(out.theta);
    if (out.theta < 0.0) {  // the cone opens the other way: flip the axis (residuals unchanged)
      out.frame.rot = out.frame.rot * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
      out.theta = -out.theta;
    }
    out.theta = std::min(out.theta, 0.5 * M_PI - 1e-9);
    return out;
  }
};

// Weighted algebraic circle fit (Kåsa) of the points projected on the plane normal to the
// frame's axis: x^2 + y^2 = 2 a x + 2 b y + k. Returns false when the projection is a line.
bool CircleStart(const Normalised& n, const AxisFrame& frame, Eigen::Vector2d* centre, double* radius) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n.q.size(); ++i) {
    const Eigen::Vector3d l = frame.rot.transpose() * (n.q[i] - frame.c);
    const Eigen::Vector3d row(2.0 * l.x(), 2.0 * l.y(), 1.0);
    a += n.w[i] * row * row.transpose();
    b += n.w[i] * row * (l.x() * l.x() + l.y() * l.y());
  }
  Eigen::LDLT<Eigen::Matrix3d> ldlt(a);
  if (ldlt.info() != Eigen::Success || std::abs(ldlt.vectorD().minCoeff()) < 1e-12 * a.trace()) return false;
  const Eigen::Vector3d x = ldlt.solve(b);
  const double r2 = x(2) + x(0) * x(0) + x(1) * x(1);
  if (!x.allFinite() || !(r2 > 0.0)) return false;
  *centre = x.head<2>();
  *radius = std::sqrt(r2);
  return true;
}

std::vector<Eigen::Vector3d> CandidateAxes(const Normalised& n, const Eigen::Vector3d* hint) {
  std::vector<Eigen::Vector3d> axes;
  if (hint && hint->allFinite() && hint->norm() > 0.0) axes.push_back(hint->normalized());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(n.scatter);
  for (int k = 2; k >= 0; --k) axes.push_back(eig.eigenvectors().col(k));
  return axes;
}

// Orients a unit axis: along the hint when given, else with its largest component positive
// (a deterministic convention for sign-free directions).
Eigen::Vector3d OrientAxis(const Eigen::Vector3d& axis, const Eigen::Vector3d* hint) {
  if (hint && hint->allFinite() && hint->norm() > 0.0) return axis.dot(*hint) < 0.0 ? Eigen::Vector3d(-axis) : axis;
  int k = 0;
  axis.cwiseAbs().maxCoeff(&k);
  return axis(k) < 0.0 ? Eigen::Vector3d(-axis) : axis;
}

bool FitCylinderNormalised(const Normalised& n, const Eigen::Vector3d* hint, const PrimitiveFitOptions& options,
                           const CylinderModel::State* start, CylinderModel::State* best, FitQuality* quality) {
  CylinderModel model;
  double best_cost = kInf;
  FitQuality best_quality;
  std::vector<CylinderModel::State> starts;
  if (start) {
    starts.push_back(*start);
  } else {
    for (const Eigen::Vector3d& axis : CandidateAxes(n, hint)) {
      CylinderModel::State s{AxisFrame{Eigen::Vector3d::Zero(), FrameWithAxis(axis)}, 1.0};
      Eigen::Vector2d centre;
      if (!CircleStart(n, s.frame, &centre, &s.r)) continue;
      MoveFrame(&s.frame, centre.x(), centre.y(), 0.0, 0.0);
      starts.push_back(s);
    }
  }
  for (CylinderModel::State s : starts) {
    FitQuality q;
    const double cost = RunLevenbergMarquardt<5>(model, n, options, &s, &q);
    if (q.ok() && cost < best_cost) {
      best_cost = cost;
      *best = s;
      best_quality = q;
    }
  }
  if (!std::isfinite(best_cost)) {
    quality->termination = Termination::kDegenerate;
    quality->message = "no start converged (points on a line or a plane?)";
    return false;
  }
  quality->termination = best_quality.termination;
  quality->iterations = best_quality.iterations;
  return true;
}

}  // namespace

const char* ToString(FitQuality::Termination termination) {
  switch (termination) {
    case Termination::kNotRun: return "not_run";
    case Termination::kConverged: return "converged";
    case Termination::kMaxIterations: return "max_iterations";
    case Termination::kTooFewPoints: return "too_few_points";
    case Termination::kDegenerate: return "degenerate";
  }
  return "not_run";
}

bool FromString(const std::string& text, Termination* termination) {
  for (Termination t : {Termination::kNotRun, Termination::kConverged, Termination::kMaxIterations,
                           Termination::kTooFewPoints, Termination::kDegenerate}) {
    if (text == ToString(t)) {
      *termination = t;
      return true;
    }
  }
  return false;
}

bool PrimitiveFitOptions::Check(std::string* error) const {
  std::ostringstream m;
  if (max_iterations < 1) {
    m << "PrimitiveFitOptions::max_iterations = " << max_iterations << ", must be >= 1";
  } else if (!(step_tolerance > 0.0)) {
    m << "PrimitiveFitOptions::step_tolerance = " << step_tolerance << ", must be > 0";
  } else if (!(cost_tolerance >= 0.0)) {
    m << "PrimitiveFitOptions::cost_tolerance = " << cost_tolerance << ", must be >= 0";
  } else if (!(initial_damping > 0.0)) {
    m << "PrimitiveFitOptions::initial_damping = " << initial_damping << ", must be > 0";
  } else {
    return true;
  }
  if (error) *error = m.str();
  return false;
}

Eigen::Vector3d ConeFit::Apex() const {
  const double t = std::tan(half_angle_rad);
  if (!(t > 0.0)) return Eigen::Vector3d::Constant(kInf);
  return point - radius_mm / t * axis;
}

PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points, const std::vector<double>* weights,
                  const Eigen::Vector3d* normal_hint) {
  PlaneFit fit;
  Normalised n;
  if (!Prepare(points, weights, 3, "plane fit", &n, &fit)) return fit;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(n.scatter);
  const Eigen::Vector3d values = eig.eigenvalues();
  // Collinear points: the two smallest spreads vanish (to rounding, ~1e-16 relative) and the
  // normal is undetermined; 1e-14 still accepts a strip of aspect ratio 1e7.
  if (!(values(1) > 1e-14 * values(2))) {
    fit.termination = Termination::kDegenerate;
    fit.message = "plane fit: points are collinear";
    return fit;
  }
  fit.point = n.centroid;
  fit.normal = OrientAxis(eig.eigenvectors().col(0).normalized(), normal_hint);
  fit.residuals_mm.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) fit.residuals_mm[i] = (points[i] - fit.point).dot(fit.normal);
  FinishQuality(n.w, &fit);
  fit.termination = Termination::kConverged;
  return fit;
}

SphereFit FitSphere(const std::vector<Eigen::Vector3d>& points, const std::vector<double>* weights,
                    const PrimitiveFitOptions& options, const SphereFit* start) {
  SphereFit fit;
  Normalised n;
  if (!Prepare(points, weights, 4, "sphere fit", &n, &fit)) return fit;
  SphereModel::State s{Eigen::Vector3d::Zero(), 1.0};
  if (start) {
    s = {(start->centre - n.centroid) / n.scale, start->radius_mm / n.scale};
  } else {
    // Algebraic start |q|^2 = 2 c.q + k (the thesis solves four points; all points are steadier).
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    for (size_t i = 0; i < n.q.size(); ++i) {
      const Eigen::Vector4d row(2.0 * n.q[i].x(), 2.0 * n.q[i].y(), 2.0 * n.q[i].z(), 1.0);
      a += n.w[i] * row * row.transpose();
      b += n.w[i] * row * n.q[i].squaredNorm();
    }
    const Eigen::Vector4d x = a.ldlt().solve(b);
    const double r2 = x(3) + x.head<3>().squaredNorm();
    if (x.allFinite() && r2 > 0.0) s = {x.head<3>(), std::sqrt(r2)};
  }
  RunLevenbergMarquardt<4>(SphereModel{}, n, options, &s, &fit);
  if (!fit.ok()) return fit;
  fit.centre = n.centroid + n.scale * s.c;
  fit.radius_mm = n.scale * s.r;
  fit.residuals_mm.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) fit.residuals_mm[i] = (points[i] - fit.centre).norm() - fit.radius_mm;
  FinishQuality(n.w, &fit);
  return fit;
}

CylinderFit FitCylinder(const std::vector<Eigen::Vector3d>& points, const std::vector<double>* weights,
                        const Eigen::Vector3d* axis_hint, const PrimitiveFitOptions& options,
                        const CylinderFit* start) {
  CylinderFit fit;
  Normalised n;
  if (!Prepare(points, weights, 5, "cylinder fit", &n, &fit)) return fit;
  CylinderModel::State s0{AxisFrame{}, 0.0}, best{AxisFrame{}, 0.0};
  if (start) {
    s0.frame.rot = FrameWithAxis(start->axis);
    s0.frame.c = (start->point - n.centroid) / n.scale;
    s0.r = start->radius_mm / n.scale;
    MoveFrame(&s0.frame, 0.0, 0.0, 0.0, 0.0);  // re-centre on the centroid
  }
  if (!FitCylinderNormalised(n, axis_hint, options, start ? &s0 : nullptr, &best, &fit)) {
    fit.message = "cylinder fit: " + fit.message;
    return fit;
  }
  fit.axis = OrientAxis(best.frame.axis(), axis_hint ? axis_hint : (start ? &start->axis : nullptr));
  fit.point = n.centroid + n.scale * best.frame.c;
  fit.radius_mm = n.scale * best.r;
  fit.residuals_mm.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - fit.point;
    fit.residuals_mm[i] = (d - d.dot(fit.axis) * fit.axis).norm() - fit.radius_mm;
  }
  FinishQuality(n.w, &fit);
  return fit;
}

ConeFit FitCone(const std::vector<Eigen::Vector3d>& points, const std::vector<double>* weights,
                const Eigen::Vector3d* axis_hint, const PrimitiveFitOptions& options, const ConeFit* start) {
  ConeFit fit;
  Normalised n;
  if (!Prepare(points, weights, 6, "cone fit", &n, &fit)) return fit;
  std::vector<ConeModel::State> starts;
  // A start on a given frame: radius and angle from the line fit rho = r0 + h tan(theta).
  auto add_start = [&](const AxisFrame& frame) {
    double sw = 0, sh = 0, sr = 0, shh = 0, shr = 0;
    for (size_t i = 0; i < n.q.size(); ++i) {
      const Eigen::Vector3d l = frame.rot.transpose() * (n.q[i] - frame.c);
      const double rho = std::hypot(l.x(), l.y());
      sw += n.w[i]; sh += n.w[i] * l.z(); sr += n.w[i] * rho; shh += n.w[i] * l.z() * l.z(); shr += n.w[i] * l.z() * rho;
    }
    const double var_h = shh / sw - (sh / sw) * (sh / sw);
    const double slope = var_h > 1e-12 ? (shr / sw - (sh / sw) * (sr / sw)) / var_h : 0.0;
    ConeModel::State s{frame, sr / sw - slope * sh / sw, std::atan(slope)};
    if (s.theta < 0.0) {
      s.frame.rot = s.frame.rot * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
      s.theta = -s.theta;
    }
    starts.push_back(s);
  };
  if (start) {
    AxisFrame f{(start->point - n.centroid) / n.scale, FrameWithAxis(start->axis)};
    const double t = MoveFrame(&f, 0.0, 0.0, 0.0, 0.0);
    starts.push_back({f, (start->radius_mm + n.scale * t * std::tan(start->half_angle_rad)) / n.scale,
                      start->half_angle_rad});
  } else {
    for (const Eigen::Vector3d& axis : CandidateAxes(n, axis_hint)) {
      AxisFrame f{Eigen::Vector3d::Zero(), FrameWithAxis(axis)};
      Eigen::Vector2d centre;
      double radius;
      if (!CircleStart(n, f, &centre, &radius)) continue;
      MoveFrame(&f, centre.x(), centre.y(), 0.0, 0.0);
      add_start(f);
    }
    CylinderModel::State cyl;
    FitQuality cyl_quality;
    if (FitCylinderNormalised(n, axis_hint, options, nullptr, &cyl, &cyl_quality)) add_start(cyl.frame);
  }
  double best_cost = kInf;
  ConeModel::State best{AxisFrame{}, 0.0, 0.0};
  for (ConeModel::State s : starts) {
    FitQuality q;
    const double cost = RunLevenbergMarquardt<6>(ConeModel{}, n, options, &s, &q);
    if (q.ok() && cost < best_cost) {
      best_cost = cost;
      best = s;
      fit.termination = q.termination;
      fit.iterations = q.iterations;
    }
  }
  if (!std::isfinite(best_cost)) {
    fit.termination = Termination::kDegenerate;
    fit.message = "cone fit: no start converged";
    return fit;
  }
  fit.axis = best.frame.axis();
  fit.point = n.centroid + n.scale * best.frame.c;
  fit.radius_mm = n.scale * best.r;
  fit.half_angle_rad = best.theta;
  const double ct = std::cos(fit.half_angle_rad), st = std::sin(fit.half_angle_rad);
  fit.residuals_mm.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - fit.point;
    const double h = d.dot(fit.axis);
    fit.residuals_mm[i] = ((d - h * fit.axis).norm() - fit.radius_mm) * ct - h * st;
  }
  FinishQuality(n.w, &fit);
  return fit;
}

Eigen::Vector3d AxisFromNormals(const std::vector<Eigen::Vector3d>& normals) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& v : normals) m += v * v.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  return OrientAxis(eig.eigenvectors().col(0).normalized(), nullptr);
}

Primitive ToPrimitive(const PlaneFit& fit) {
  Primitive p;
  p.origin = fit.point;
  p.axis = fit.normal;
  return p;
}

Primitive ToPrimitive(const SphereFit& fit) {
  Primitive p;
  p.origin = fit.centre;
  p.radius_mm = fit.radius_mm;
  return p;
}

Primitive ToPrimitive(const CylinderFit& fit) {
  Primitive p;
  p.origin = fit.point;
  p.axis = fit.axis;
  p.radius_mm = fit.radius_mm;
  return p;
}

Primitive ToPrimitive(const ConeFit& fit) {
  Primitive p;
  p.origin = fit.Apex();
  p.axis = fit.axis;
  p.radius_mm = 0.0;
  p.half_angle_rad = fit.half_angle_rad;
  return p;
}

}  // namespace cadinspect
