#include "cad/projection.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <optional>
#include <cmath>
#include <sstream>

#include "common/logging.h"
#include "common/spatial_order.h"

namespace cadinspect {
namespace {

double Wrap(double x, double lo, double hi) {
  const double period = hi - lo;
  double r = std::fmod(x - lo, period);
  if (r < 0.0) r += period;
  return lo + r;
}

// Outward unit normal at a foot point; where su x sv vanishes (pole, apex) the normal of a
// point moved 1e-6 of the domain towards its centre stands in for the limit normal.
// diff: ComputeDifferential of the derivatives at uv.
template <class Surface>
Eigen::Vector3d OutwardNormal(const PreparedFace& pf, const Surface& s, SurfaceDifferential diff,
                              const Eigen::Vector2d& uv) {
  if (!diff.regular) {
    const Eigen::Vector2d nudged = uv + 1e-6 * (pf.domain().center() - uv);
    diff = ComputeDifferential(s.Derivatives(nudged.x(), nudged.y(), 1));
  }
  return pf.face().OutwardSign() * diff.normal;
}

void SetFoot(const PreparedFace& pf, const Eigen::Vector3d& p, const Eigen::Vector2d& uv,
             const Eigen::Vector3d& foot, const Eigen::Vector3d& normal, SurfaceProjection* out) {
  out->face_id = pf.face().id;
  out->uv = uv;
  out->foot = foot;
  out->normal = normal;
  const Eigen::Vector3d delta = p - foot;
  out->signed_distance_mm = (delta.dot(normal) >= 0.0 ? 1.0 : -1.0) * delta.norm();
}

// Newton step for the free coordinates: the full Hessian when positive definite, otherwise
// Gauss-Newton (J^T J), Levenberg-damped where even that is singular (a pole).
Eigen::Vector2d SolveStep(const Eigen::Matrix2d& hessian, const Eigen::Matrix2d& jtj,
                          const Eigen::Vector2d& g, const bool fixed[2]) {
  Eigen::Vector2d step = Eigen::Vector2d::Zero();
  if (fixed[0] && fixed[1]) return step;
  for (int k = 0; k < 2; ++k) {
    if (fixed[1 - k] && !fixed[k]) {
      double h = hessian(k, k);
      if (!(h > 0.0)) h = jtj(k, k);
      if (h > 0.0) step[k] = -g[k] / h;
      return step;
    }
  }
  if (hessian(0, 0) > 0.0 && hessian.determinant() > 0.0) return -hessian.inverse() * g;
  Eigen::Matrix2d a = jtj;
  const double trace = a.trace();
  // Relative determinant below 1e-12: the tangents are (nearly) parallel or one vanishes.
  if (!(a.determinant() > 1e-12 * trace * trace)) a.diagonal().array() += 1e-6 * trace + 1e-300;
  return -a.inverse() * g;
}

// Slides along the trimming polyline to the point of least 3D distance to p (1D Newton per
// edge in the edge parameter t, moving on to the neighbouring edge at an end).
template <class Surface>
void ProjectOntoBoundary(const PreparedFace& pf, const Surface& s, const Eigen::Vector3d& p,
                         const Eigen::Vector2d& uv, const Eigen::Vector2d& scale,
                         const ProjectionOptions& options, SurfaceProjection* out) {
  const TrimRegion& trim = pf.trim();
  const TrimRegion::BoundaryPoint start = trim.ClosestBoundaryPoint(uv, scale);
  if (start.edge < 0) return;
  int e = start.edge, came_from = 0;  // +1: entered at t = 1 from the next edge, -1: at t = 0
  double t = start.t;
  bool converged = false;
  SurfaceDerivatives d;
  Eigen::Vector2d x = start.uv;
  const int max_steps = 4 * options.max_iterations + 16;
  int steps = 0;
  for (; steps < max_steps; ++steps) {
    const TrimRegion::Edge& edge = trim.edges()[e];
    const Eigen::Vector2d dir = edge.b - edge.a;
    x = edge.a + t * dir;
    d = s.Derivatives(x.x(), x.y(), 2);
    const Eigen::Vector3d r = d.p - p;
    const Eigen::Vector3d tangent = d.su * dir.x() + d.sv * dir.y();
    const double f1 = tangent.dot(r);
    double f2 = tangent.squaredNorm() +
                (d.suu * dir.x() * dir.x() + 2.0 * d.suv * dir.x() * dir.y() + d.svv * dir.y() * dir.y()).dot(r);
    if (!(f2 > 0.0)) f2 = tangent.squaredNorm();
    if (!(f2 > 0.0)) {  // zero-length edge in 3D (e.g. along a pole): move on
      e = f1 > 0.0 ? trim.PreviousEdge(e) : trim.NextEdge(e);
      t = f1 > 0.0 ? 1.0 : 0.0;
      continue;
    }
    if ((came_from == 1 && f1 < 0.0) || (came_from == -1 && f1 > 0.0)) {
      converged = true;  // both edges at this vertex lead uphill: the vertex is the minimum
      break;
    }
    came_from = 0;
    const double t_new = t - f1 / f2;
    if (t_new < 0.0 && t <= 0.0) {
      e = trim.PreviousEdge(e);
      t = 1.0;
      came_from = 1;
      continue;
    }
    if (t_new > 1.0 && t >= 1.0) {
      e = trim.NextEdge(e);
      t = 0.0;
      came_from = -1;
      continue;
    }
    const double clamped = std::clamp(t_new, 0.0, 1.0);
    const double move = std::abs(clamped - t) * tangent.norm();
    t = clamped;
    if (move <= options.step_tolerance_mm) {
      x = edge.a + t * dir;
      converged = true;
      break;
    }
  }
  d = s.Derivatives(x.x(), x.y(), 1);
  SetFoot(pf, p, x, d.p, OutwardNormal(pf, s, ComputeDifferential(d), x), out);
  out->on_boundary = true;
  out->converged = converged;
  out->exact = converged;
  out->iterations += steps;
}

// Outcome of one Newton run from one seed.
struct NewtonResult {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  SurfaceDerivatives d;  // at (or within one converged step of) uv
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();
  double distance = std::numeric_limits<double>::infinity();
  bool converged = false;
  bool bounded = false;  // ended against the domain's edge
  int iterations = 0;
};

// Newton on f(u, v) = |s(u, v) - p|^2 from uv_seed, clamped to the domain (wrapped where periodic),
// with halving of uphill steps ("Visual system for fast and automated inspection of 3D parts" §5.1
// uses the Gauss-Newton part only).
template <class Surface>
NewtonResult RunNewton(const PreparedFace& pf, const Surface& s, const Eigen::Vector3d& p,
                       const Eigen::Vector2d& uv_seed, const ProjectionOptions& options) {
  const Eigen::Vector2d lo = pf.domain().min(), hi = pf.domain().max();
  const bool periodic[2] = {pf.periodic_u(), pf.periodic_v()};
  auto fit = [&](Eigen::Vector2d uv) {
    for (int k = 0; k < 2; ++k) uv[k] = periodic[k] ? Wrap(uv[k], lo[k], hi[k]) : std::clamp(uv[k], lo[k], hi[k]);
    return uv;
  };
  Eigen::Vector2d uv = fit(uv_seed.allFinite() ? uv_seed : pf.domain().center());
  NewtonResult out;
  Eigen::Vector2d prev_uv = uv, prev_step = Eigen::Vector2d::Zero();
  double prev_f = std::numeric_limits<double>::infinity(), prev_move = 0.0;
  SurfaceDerivatives& d = out.d;
  SurfaceDerivatives prev_d;
  bool& converged = out.converged;
  bool& bounded = out.bounded;
  Eigen::Vector3d& foot = out.foot;
  // Rounding of r = s - p is ~4 ulp of the coordinates, so f = |r|^2 is only known to
  // ~8 eps |r| |p| (plus a relative 1e-12); smaller increases are noise, not uphill steps.
  const double f_noise_scale = 8.0 * std::numeric_limits<double>::epsilon() * (1.0 + p.norm());
  for (int it = 1; it <= options.max_iterations; ++it) {
    out.iterations = it;
    d = s.Derivatives(uv.x(), uv.y(), 2);
    const Eigen::Vector3d r = d.p - p;
    const double f = r.squaredNorm();
    if (f > prev_f * (1.0 + 1e-12) + f_noise_scale * std::sqrt(prev_f)) {
      // The last step went uphill (beyond the quadratic model's reach): halve it.
      prev_step *= 0.5;
      prev_move *= 0.5;
      if (prev_move <= options.step_tolerance_mm) {  // the previous point was the minimum
        converged = true;
        uv = prev_uv;
        d = prev_d;
        foot = d.p;
        break;
      }
      uv = fit(prev_uv + prev_step);
      continue;
    }
    const Eigen::Vector2d g(d.su.dot(r), d.sv.dot(r));
    Eigen::Matrix2d jtj;
    jtj << d.su.squaredNorm(), d.su.dot(d.sv), d.su.dot(d.sv), d.sv.squaredNorm();
    Eigen::Matrix2d hessian = jtj;
    hessian(0, 0) += d.suu.dot(r);
    hessian(0, 1) += d.suv.dot(r);
    hessian(1, 0) += d.suv.dot(r);
    hessian(1, 1) += d.svv.dot(r);
    // Active set: a clamped coordinate whose descent direction leaves the domain stays fixed.
    bool fixed[2];
    for (int k = 0; k < 2; ++k)
      fixed[k] = !periodic[k] && ((uv[k] <= lo[k] && g[k] > 0.0) || (uv[k] >= hi[k] && g[k] < 0.0));
    const Eigen::Vector2d step = SolveStep(hessian, jtj, g, fixed);
    const Eigen::Vector2d next = fit(uv + step);
    Eigen::Vector2d applied = step;
    bounded = fixed[0] || fixed[1];
    for (int k = 0; k < 2; ++k) {
      if (periodic[k]) continue;
      applied[k] = next[k] - uv[k];
      bounded = bounded || next[k] != uv[k] + step[k];
    }
    const Eigen::Vector3d move = d.su * applied.x() + d.sv * applied.y();
    prev_uv = uv;
    prev_step = applied;
    prev_f = f;
    prev_move = move.norm();
    prev_d = d;
    uv = next;
    if (move.norm() <= options.step_tolerance_mm) {
      converged = true;
      foot = d.p + move;  // first-order update: the remaining error is O(step^2)
      break;
    }
  }
  if (!converged) {
    d = s.Derivatives(uv.x(), uv.y(), 1);
    foot = d.p;
  }
  out.uv = uv;
  out.distance = (foot - p).norm();
  return out;
}

// Restart seed after Newton stopped on a degenerate point (a sphere's pole, a cone's apex):
// there the collapsed parameter has no effect, so sample it (32 values) at 1e-3 of the other
// parameter's range inside the domain and keep the sample nearest to p.
template <class Surface>
Eigen::Vector2d PoleSeed(const PreparedFace& pf, const Surface& s, const Eigen::Vector3d& p,
                         const NewtonResult& stalled) {
  const int k = stalled.d.su.squaredNorm() < stalled.d.sv.squaredNorm() ? 0 : 1;  // collapsed one
  const int o = 1 - k;
  const Eigen::Vector2d lo = pf.domain().min(), hi = pf.domain().max();
  Eigen::Vector2d uv = stalled.uv;
  const double delta = 1e-3 * (hi[o] - lo[o]);
  uv[o] = std::clamp(uv[o], lo[o] + delta, hi[o] - delta);
  Eigen::Vector2d best = uv;
  double best_d2 = std::numeric_limits<double>::infinity();
  constexpr int kSamples = 32;
  for (int i = 0; i <= kSamples; ++i) {
    uv[k] = lo[k] + (hi[k] - lo[k]) * i / kSamples;
    const double d2 = (s.Evaluate(uv.x(), uv.y()) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = uv;
    }
  }
  return best;
}

// Best point of a 17 x 17 parameter grid: the restart seed when Newton fails to converge.
template <class Surface>
Eigen::Vector2d GridSeed(const PreparedFace& pf, const Surface& s, const Eigen::Vector3d& p) {
  constexpr int kCells = 16;
  const Eigen::Vector2d lo = pf.domain().min(), size = pf.domain().sizes();
  Eigen::Vector2d best = pf.domain().center();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kCells; ++i) {
    for (int j = 0; j <= kCells; ++j) {
      const Eigen::Vector2d uv = lo + Eigen::Vector2d(size.x() * i / kCells, size.y() * j / kCells);
      const double d2 = (s.Evaluate(uv.x(), uv.y()) - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = uv;
      }
    }
  }
  return best;
}

// ProjectOntoFace on the face's surface s (its NURBS or OpenCASCADE's).
template <class Surface>
SurfaceProjection ProjectOntoSurface(const PreparedFace& pf, const Surface& s, const Eigen::Vector3d& p,
                                     const Eigen::Vector2d& uv_seed, const ProjectionOptions& options) {
  SurfaceProjection out;
  NewtonResult newton = RunNewton(pf, s, p, uv_seed, options);
  SurfaceDifferential diff = ComputeDifferential(newton.d);  // of the result's derivatives
  if (!newton.converged || !diff.regular) {
    const Eigen::Vector2d seed = diff.regular ? GridSeed(pf, s, p) : PoleSeed(pf, s, p, newton);
    NewtonResult restart = RunNewton(pf, s, p, seed, options);
    restart.iterations += newton.iterations;
    if (restart.converged && (!newton.converged || restart.distance < newton.distance)) {
      newton = restart;
      diff = ComputeDifferential(newton.d);
    }
  }
  const Eigen::Vector2d& uv = newton.uv;
  const SurfaceDerivatives& d = newton.d;
  // OpenCASCADE could not evaluate there (an offset surface at a singular point of its basis).
  if (!uv.allFinite() || !newton.foot.allFinite()) return out;
  out.iterations = newton.iterations;
  // 1e-9 of the parameter box: well above the rounding of clamped parameters, far below any
  // trim feature.
  const double tolerance_uv = 1e-9 * pf.domain().diagonal().norm();
  if (!pf.untrimmed() && !pf.trim().Contains(uv, tolerance_uv)) {
    const Eigen::Vector2d scale(std::max(d.su.norm(), 1e-12), std::max(d.sv.norm(), 1e-12));
    ProjectOntoBoundary(pf, s, p, uv, scale, options, &out);
    return out;
  }
  SetFoot(pf, p, uv, newton.foot, OutwardNormal(pf, s, diff, uv), &out);
  out.converged = newton.converged;
  out.exact = newton.converged;
  out.on_boundary = newton.bounded;
  return out;
}

}  // namespace

bool ProjectionOptions::Check(std::string* error) const {
  std::ostringstream msg;
  if (max_iterations < 1 || max_iterations > 1000) {
    msg << "ProjectionOptions::max_iterations = " << max_iterations << ", must be in [1, 1000]";
  } else if (!(step_tolerance_mm > 0.0) || !std::isfinite(step_tolerance_mm)) {
    msg << "ProjectionOptions::step_tolerance_mm = " << step_tolerance_mm << ", must be finite and > 0";
  } else {
    return true;
  }
  if (error) *error = msg.str();
  return false;
}

SurfaceProjection ProjectOntoFace(const Face& face, const Eigen::Vector3d& p,
                                  const Eigen::Vector2d& uv_seed, const ProjectionOptions& options) {
  return ProjectOntoFace(PreparedFace(face), p, uv_seed, options);
}

SurfaceProjection ProjectOntoFace(const PreparedFace& pf, const Eigen::Vector3d& p,
                                  const Eigen::Vector2d& uv_seed, const ProjectionOptions& options) {
  if (!p.allFinite()) return {};
  if (pf.face().surface) return ProjectOntoSurface(pf, *pf.face().surface, p, uv_seed, options);
  if (pf.face().occt_surface) return ProjectOntoSurface(pf, *pf.face().occt_surface, p, uv_seed, options);
  return {};
}

CadProjector::CadProjector(const CadModel& model, const ProjectionOptions& options,
                           std::unique_ptr<MeshIndex> index)
    : model_(model), options_(options), index_(std::move(index)) {
  // Prepared in parallel (trim grids, periodicity tests: a serial gap on a many-face model).
  std::vector<std::optional<PreparedFace>> prepared(model.faces.size());
  tbb::parallel_for(size_t{0}, prepared.size(), [&](size_t k) { prepared[k].emplace(model.faces[k]); });
  prepared_.reserve(prepared.size());
  for (std::optional<PreparedFace>& face : prepared) prepared_.push_back(std::move(*face));
  // The tessellation lies within the chord tolerance of the exact faces, so the exact nearest
  // face is within the tessellation distance + 2 chord tolerances; 1e-6 mm covers rounding.
  margin_mm_ = 2.0 * std::max(0.0, model.chord_tolerance_mm) + 1e-6;
}

CadProjector::~CadProjector() = default;

std::unique_ptr<CadProjector> CadProjector::Build(const CadModel& model, const ProjectionOptions& options,
                                                  Status* status) {
  std::string error;
  if (!options.Check(&error)) {
    *status = Status::InvalidArgument(error);
    return nullptr;
  }
  for (size_t k = 0; k < model.faces.size(); ++k) {
    if (model.faces[k].id != static_cast<int>(k) + 1) {
      *status = Status::InvalidInput("CadProjector: faces[" + std::to_string(k) + "].id = " +
                                     std::to_string(model.faces[k].id) + ", must be " + std::to_string(k + 1));
      return nullptr;
    }
  }
  const Mesh& mesh = model.mesh;
  if (mesh.triangle_face_id.size() != mesh.triangles.size()) {
    *status = Status::InvalidInput("CadProjector: the tessellation has no face id per triangle");
    return nullptr;
  }
  const int num_faces = static_cast<int>(model.faces.size());
  for (size_t t = 0; t < mesh.triangle_face_id.size(); ++t) {
    if (mesh.triangle_face_id[t] < 1 || mesh.triangle_face_id[t] > num_faces) {
      *status = Status::InvalidInput("CadProjector: triangle " + std::to_string(t) + " has face id " +
                                     std::to_string(mesh.triangle_face_id[t]) + ", model has " +
                                     std::to_string(num_faces) + " faces");
      return nullptr;
    }
  }
  if (!mesh.vertex_uv.empty() && mesh.vertex_uv.size() != mesh.vertices.size()) {
    *status = Status::InvalidInput("CadProjector: vertex_uv has " + std::to_string(mesh.vertex_uv.size()) +
                                   " entries for " + std::to_string(mesh.vertices.size()) + " vertices");
    return nullptr;
  }
  std::unique_ptr<MeshIndex> index = MeshIndex::Build(mesh, status);
  if (!index) return nullptr;
  return std::unique_ptr<CadProjector>(new CadProjector(model, options, std::move(index)));
}

Eigen::Vector2d CadProjector::SeedUv(const ClosestPointHit& hit) const {
  const Mesh& mesh = model_.mesh;
  if (hit.triangle < 0 || mesh.vertex_uv.empty()) {
    if (hit.face_id < 1) return Eigen::Vector2d::Zero();
    return prepared_[hit.face_id - 1].domain().center();
  }
  const Eigen::Vector3i& tri = mesh.triangles[hit.triangle];
  return hit.barycentric[0] * mesh.vertex_uv[tri[0]] + hit.barycentric[1] * mesh.vertex_uv[tri[1]] +
         hit.barycentric[2] * mesh.vertex_uv[tri[2]];
}

SurfaceProjection CadProjector::ProjectHit(const ClosestPointHit& hit, const Eigen::Vector3d& p) const {
  const PreparedFace& pf = prepared_[hit.face_id - 1];
  if (pf.face().has_exact_surface()) {
    SurfaceProjection exact = ProjectOntoFace(pf, p, SeedUv(hit), options_);
    if (exact.exact) return exact;
  }
  // Tessellation answer: STL regions, or an exact projection that failed.
  SurfaceProjection out;
  out.face_id = hit.face_id;
  out.uv = SeedUv(hit);
  out.foot = hit.point;
  out.normal = model_.mesh.TriangleNormal(static_cast<size_t>(hit.triangle));
  const Eigen::Vector3d delta = p - hit.point;
  out.signed_distance_mm = (delta.dot(out.normal) >= 0.0 ? 1.0 : -1.0) * hit.distance;
  return out;
}

SurfaceProjection CadProjector::Project(const Eigen::Vector3d& p, double max_distance_mm) const {
  const ClosestPointHit hit = index_->Closest(p, max_distance_mm + margin_mm_);
  if (!hit.found() || hit.face_id < 1) return {};
  SurfaceProjection best = ProjectHit(hit, p);
  if (!best.exact || best.on_boundary) {
    // The foot left this face: the nearest point may be on a neighbour.
    std::vector<ClosestPointHit> hits;
    index_->ClosestPerFace(p, hit.distance + margin_mm_, &hits);
    for (const ClosestPointHit& other : hits) {
      if (other.face_id == hit.face_id || other.face_id < 1) continue;
      const SurfaceProjection candidate = ProjectHit(other, p);
      const double a = std::abs(candidate.signed_distance_mm), b = std::abs(best.signed_distance_mm);
      // Exact beats tessellation; then nearer wins, an interior foot winning ties within 1e-9 mm.
      const bool better = (candidate.exact && !best.exact) ||
                          (candidate.exact == best.exact &&
                           (a < b - 1e-9 || (a <= b + 1e-9 && best.on_boundary && !candidate.on_boundary)));
      if (better) best = candidate;
    }
  }
  if (!(std::abs(best.signed_distance_mm) <= max_distance_mm)) return {};
  return best;
}

void CadProjector::ProjectBatch(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
                                std::vector<SurfaceProjection>* out) const {
  out->resize(points.size());
  const std::vector<uint32_t> order = SpatialOrder(points);  // cache locality
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t k = range.begin(); k != range.end(); ++k)
                        (*out)[order[k]] = Project(points[order[k]], max_distance_mm);
                    });
}

}  // namespace cadinspect
