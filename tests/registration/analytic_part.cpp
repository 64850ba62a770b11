#include "tests/registration/analytic_part.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cad/cad_model.h"

namespace cadinspect::testing {
namespace {

Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d t = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(t).normalized();
}

Patch Round(Patch::Kind kind, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, double radius,
            double height = 0.0) {
  Patch p;
  p.kind = kind;
  p.origin = origin;
  p.a = axis.normalized();
  p.radius = radius;
  p.size_a = radius;
  p.size_b = height;
  return p;
}

std::vector<Patch> BlockPatches() {
  using V = Eigen::Vector3d;
  const V x = V::UnitX(), y = V::UnitY(), z = V::UnitZ();
  return {Rect({-60, -40, 20}, x, y, 120, 80),         Rect({-60, -40, -20}, y, x, 80, 120, false),
          Rect({60, -40, -20}, y, z, 80, 40),          Rect({-60, -40, -20}, z, y, 40, 80),
          Rect({-60, 40, -20}, z, x, 40, 120),         Rect({-60, -40, -20}, x, z, 120, 40)};
}

}  // namespace

Patch Rect(const Eigen::Vector3d& corner, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double sa, double sb,
           bool scanned) {
  Patch p;
  p.kind = Patch::Kind::kRectangle;
  p.origin = corner;
  p.a = a;
  p.b = b;
  p.size_a = sa;
  p.size_b = sb;
  p.scanned = scanned;
  return p;
}

double Patch::Area() const {
  switch (kind) {
    case Kind::kRectangle: return size_a * size_b;
    case Kind::kCylinder: return 2.0 * M_PI * size_a * size_b;
    case Kind::kDisc: return M_PI * radius * radius;
    case Kind::kSphereCap: return 2.0 * M_PI * radius * radius;
  }
  return 0.0;
}

void Patch::Closest(const Eigen::Vector3d& p, Eigen::Vector3d* q, Eigen::Vector3d* n) const {
  const Eigen::Vector3d d = p - origin;
  switch (kind) {
    case Kind::kRectangle: {
      const double u = std::clamp(d.dot(a), 0.0, size_a), v = std::clamp(d.dot(b), 0.0, size_b);
      *q = origin + u * a + v * b;
      *n = a.cross(b);
      return;
    }
    case Kind::kCylinder: {
      const double h = std::clamp(d.dot(a), 0.0, size_b);
      Eigen::Vector3d r = d - d.dot(a) * a;
      r = r.norm() > 1e-300 ? Eigen::Vector3d(r.normalized()) : AnyPerpendicular(a);
      *q = origin + h * a + size_a * r;
      *n = r;
      return;
    }
    case Kind::kDisc: {
      Eigen::Vector3d w = d - d.dot(a) * a;
      if (w.norm() > radius) w *= radius / w.norm();
      *q = origin + w;
      *n = a;
      return;
    }
    case Kind::kSphereCap: {
      Eigen::Vector3d u = d;
      if (d.dot(a) < 0.0) u = d - d.dot(a) * a;  // below the rim plane: nearest is on the rim
      u = u.norm() > 1e-300 ? Eigen::Vector3d(u.normalized()) : a;
      *q = origin + radius * u;
      *n = u;
      return;
    }
  }
}

Eigen::Vector3d Patch::Sample(Rng* rng) const {
  const Eigen::Vector3d e1 = AnyPerpendicular(a), e2 = a.cross(e1);
  switch (kind) {
    case Kind::kRectangle: return origin + rng->Uniform(0, size_a) * a + rng->Uniform(0, size_b) * b;
    case Kind::kCylinder: {
      const double t = rng->Uniform(0, 2 * M_PI);
      return origin + rng->Uniform(0, size_b) * a + size_a * (std::cos(t) * e1 + std::sin(t) * e2);
    }
    case Kind::kDisc: {
      const double r = radius * std::sqrt(rng->Uniform()), t = rng->Uniform(0, 2 * M_PI);
      return origin + r * (std::cos(t) * e1 + std::sin(t) * e2);
    }
    case Kind::kSphereCap: {
      const double h = rng->Uniform(), t = rng->Uniform(0, 2 * M_PI), r = std::sqrt(1 - h * h);
      return origin + radius * (h * a + r * (std::cos(t) * e1 + std::sin(t) * e2));
    }
  }
  return origin;
}

void AnalyticSurface::Closest(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
                              std::vector<SurfacePoint>* out) const {
  out->assign(points.size(), SurfacePoint{});
  tbb::parallel_for(size_t{0}, points.size(), [&](size_t i) {
    SurfacePoint best;
    for (size_t k = 0; k < patches_.size(); ++k) {
      Eigen::Vector3d q, n;
      patches_[k].Closest(points[i], &q, &n);
      const double d = (points[i] - q).norm();
      if (d < best.distance_mm) best = {q, n, d, true, false, static_cast<int>(k + 1)};
    }
    if (best.distance_mm <= max_distance_mm) (*out)[i] = best;
  });
}

Eigen::AlignedBox3d AnalyticSurface::BoundingBox() const {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : SamplePoints(20000, 7)) box.extend(p);
  return box;
}

std::vector<Eigen::Vector3d> AnalyticSurface::SamplePoints(size_t count, uint64_t seed) const {
  Rng rng(seed);
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Patch& p : patches_) cumulative.push_back(total += p.Area());
  std::vector<Eigen::Vector3d> out;
  while (out.size() < count) {
    const double a = rng.Uniform() * total;
    const size_t k = std::min(patches_.size() - 1, static_cast<size_t>(std::upper_bound(
                                                        cumulative.begin(), cumulative.end(), a) - cumulative.begin()));
    out.push_back(patches_[k].Sample(&rng));
  }
  return out;
}

AnalyticSurface MakeBlock() { return AnalyticSurface(BlockPatches()); }

AnalyticSurface MakeBracket() {
  std::vector<Patch> patches = BlockPatches();
  const Eigen::Vector3d boss(30, 15, 20), bump(60, -20, 0);
  patches[0].exclude_centre = boss;
  patches[0].exclude_radius = 12;
  patches[2].exclude_centre = bump;
  patches[2].exclude_radius = 10;
  patches.push_back(Round(Patch::Kind::kCylinder, boss, Eigen::Vector3d::UnitZ(), 12, 15));
  patches.push_back(Round(Patch::Kind::kDisc, boss + Eigen::Vector3d(0, 0, 15), Eigen::Vector3d::UnitZ(), 12));
  patches.push_back(Round(Patch::Kind::kSphereCap, bump, Eigen::Vector3d::UnitX(), 10));
  return AnalyticSurface(patches);
}

AnalyticSurface MakePlaneOnly() { return AnalyticSurface({BlockPatches()[0]}); }

AnalyticSurface MakeCylinderOnly() {
  return AnalyticSurface({Round(Patch::Kind::kCylinder, {0, 0, -30}, Eigen::Vector3d::UnitZ(), 20, 60)});
}

AnalyticSurface MakeBall() {
  return AnalyticSurface({Round(Patch::Kind::kSphereCap, {0, 0, 0}, Eigen::Vector3d::UnitZ(), 50),
                          Round(Patch::Kind::kSphereCap, {0, 0, 0}, -Eigen::Vector3d::UnitZ(), 50)});
}

void AddClutter(const Eigen::AlignedBox3d& box, size_t count, double sigma_mm, Rng* rng,
                std::vector<Eigen::Vector3d>* points) {
  // 40 % a fixture plate under the part (outside its footprint), 30 % a clutter object beside
  // it, 30 % uniform in the enlarged bounding box.
  const Eigen::Vector3d lo = box.min(), hi = box.max(), size = box.sizes();
  for (size_t i = 0; i < count; ++i) {
    const double kind = rng->Uniform();
    Eigen::Vector3d x;
    if (kind < 0.4) {
      do {
        x = Eigen::Vector3d(rng->Uniform(lo.x() - 0.4 * size.x(), hi.x() + 0.4 * size.x()),
                            rng->Uniform(lo.y() - 0.4 * size.y(), hi.y() + 0.4 * size.y()),
                            lo.z() + sigma_mm * rng->Normal());
      } while (x.x() > lo.x() && x.x() < hi.x() && x.y() > lo.y() && x.y() < hi.y());
    } else if (kind < 0.7) {
      x = Eigen::Vector3d(rng->Uniform(hi.x() + 10, hi.x() + 60), rng->Uniform(lo.y(), hi.y()),
                          rng->Uniform(lo.z(), hi.z()));
    } else {
      x = Eigen::Vector3d(rng->Uniform(lo.x() - 0.2 * size.x(), hi.x() + 0.2 * size.x()),
                          rng->Uniform(lo.y() - 0.2 * size.y(), hi.y() + 0.2 * size.y()),
                          rng->Uniform(lo.z() - 0.2 * size.z(), hi.z() + 0.2 * size.z()));
    }
    points->push_back(x);
  }
}

Scan MakeScan(const AnalyticSurface& part, const ScanSpec& spec, Rng* rng, std::vector<bool>* is_outlier) {
  std::vector<const Patch*> scanned;
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Patch& p : part.patches()) {
    if (!p.scanned) continue;
    scanned.push_back(&p);
    cumulative.push_back(total += p.Area());
  }
  std::vector<Eigen::Vector3d> cad_points;
  std::vector<bool> outlier;
  while (cad_points.size() < spec.surface_points) {
    const double a = rng->Uniform() * total;
    const size_t k = std::min(scanned.size() - 1, static_cast<size_t>(std::upper_bound(
                                                      cumulative.begin(), cumulative.end(), a) - cumulative.begin()));
    const Patch& patch = *scanned[k];
    Eigen::Vector3d x = patch.Sample(rng);
    if (patch.exclude_radius > 0 && (x - patch.exclude_centre).norm() < patch.exclude_radius) continue;
    if (patch.offset_mm != 0.0) {
      Eigen::Vector3d q, n;
      patch.Closest(x, &q, &n);
      x += patch.offset_mm * n;
    }
    cad_points.push_back(x + spec.sigma_mm * Eigen::Vector3d(rng->Normal(), rng->Normal(), rng->Normal()));
    outlier.push_back(false);
  }
  const size_t n_out = static_cast<size_t>(std::llround(
      spec.outlier_fraction / (1.0 - spec.outlier_fraction) * static_cast<double>(spec.surface_points)));
  AddClutter(part.BoundingBox(), n_out, spec.sigma_mm, rng, &cad_points);
  outlier.resize(cad_points.size(), true);
  // Shuffle so that outliers are not a contiguous block.
  std::vector<size_t> order(cad_points.size());
  std::iota(order.begin(), order.end(), size_t{0});
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng->UniformIndex(i)]);
  Scan scan;
  scan.points.reserve(order.size());
  if (is_outlier) is_outlier->clear();
  for (size_t i : order) {
    scan.points.push_back(spec.scan_from_cad * cad_points[i]);
    if (is_outlier) is_outlier->push_back(outlier[i]);
  }
  return scan;
}

Scan SampleExactScan(const CadProjector& projector, size_t surface_points, double sigma_mm,
                     double outlier_fraction, Rng* rng, size_t exact_count,
                     std::vector<Eigen::Vector3d>* exact_points, std::vector<Eigen::Vector3d>* exact_normals) {
  const CadModel& model = projector.model();
  // 10 % spare samples for the few that do not project (on faces without a surface).
  const size_t want = surface_points + exact_count;
  std::vector<Eigen::Vector3d> raw = SampleMeshSurface(model.mesh, want + want / 10, rng->NextU64());
  std::vector<SurfaceProjection> proj;
  projector.ProjectBatch(raw, 1.0, &proj);
  Scan scan;
  for (size_t i = 0; i < raw.size(); ++i) {
    if (!proj[i].found() || !proj[i].exact) continue;
    if (scan.points.size() < surface_points) {
      scan.points.push_back(proj[i].foot + rng->Normal(0.0, sigma_mm) * proj[i].normal);
    } else if (exact_points && exact_points->size() < exact_count) {
      exact_points->push_back(proj[i].foot);
      if (exact_normals) exact_normals->push_back(proj[i].normal);
    }
  }
  const size_t n_out = static_cast<size_t>(std::llround(
      outlier_fraction / (1.0 - outlier_fraction) * static_cast<double>(scan.points.size())));
  AddClutter(model.BoundingBox(), n_out, sigma_mm, rng, &scan.points);
  return scan;
}

RigidTransform RandomPerturbation(double angle_deg, double shift_mm, Rng* rng) {
  const Eigen::Vector3d axis = Eigen::Vector3d(rng->Normal(), rng->Normal(), rng->Normal()).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(rng->Normal(), rng->Normal(), rng->Normal()).normalized();
  return RigidTransform::FromRotationVector(axis * angle_deg * M_PI / 180.0, dir * shift_mm);
}

RigidTransform RandomPose(double shift_mm, Rng* rng) {
  const Eigen::Quaterniond q(rng->Normal(), rng->Normal(), rng->Normal(), rng->Normal());
  const Eigen::Vector3d dir = Eigen::Vector3d(rng->Normal(), rng->Normal(), rng->Normal()).normalized();
  return RigidTransform(q.normalized(), dir * shift_mm);
}

}  // namespace cadinspect::testing
