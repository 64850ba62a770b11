#include "acquisition/simulator.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "acquisition/scan_plan.h"
#include "cad/closest_point.h"
#include "common/logging.h"
#include "common/rng.h"

namespace cadinspect {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// The written point lies on the defective surface to this residual along the normal, mm
// (1e-7 mm: far below any sensor noise, reached in 2-3 Newton steps).
constexpr double kSurfaceResidualMm = 1e-7;
// A converged foot point with more tangential offset than this lies on a trim boundary: the
// ray crosses the exact surface outside the face the tessellation named, mm.
constexpr double kTangentialResidualMm = 1e-5;
constexpr int kMaxRefineIterations = 16;
constexpr int64_t kJobsPerChunk = 64;

uint64_t SplitMix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
// Independent stream per (seed, phase, profile): thread count cannot change any draw.
uint64_t StreamSeed(uint64_t seed, uint64_t phase, uint64_t job) {
  return SplitMix(SplitMix(SplitMix(seed) ^ phase) ^ job);
}

enum class Outcome { kReturn, kMissed, kOutOfDepth, kGrazing, kOccluded, kDropout, kRefineFailed };

// A genuine return of phase 1 (before outliers and noise).
struct Return {
  int sample = 0;
  PointKind kind = PointKind::kSurface;  // kSurface or kClutter
  int face_id = 0;
  double t_mm = 0.0;  // range along the ray to the real (defective) surface
  double cos_incidence = 1.0;
  double deviation_mm = kNan;
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();    // CAD frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); // CAD frame, outward
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();      // of the foot on an exact face
  bool exact = false;                                // foot on an exact face (not a mesh face)
};

struct Counters {
  int64_t rays = 0, missed = 0, out_of_depth = 0, grazing = 0, occluded = 0, dropouts = 0, refine_failed = 0;
  void Add(Outcome o) {
    ++rays;
    switch (o) {
      case Outcome::kReturn: break;
      case Outcome::kMissed: ++missed; break;
      case Outcome::kOutOfDepth: ++out_of_depth; break;
      case Outcome::kGrazing: ++grazing; break;
      case Outcome::kOccluded: ++occluded; break;
      case Outcome::kDropout: ++dropouts; break;
      case Outcome::kRefineFailed: ++refine_failed; break;
    }
  }
};

struct Context {
  const SimulationOptions& options;
  const SensorOptions& sensor;
  const CadModel& model;
  const MeshIndex& index;
  const DefectField& defects;
  const std::vector<PreparedFace>& prepared;  // [face id - 1]
  const ScanPlan& plan;
  RigidTransform scan_from_cad;
  double t_near_mm = 0.0, t_far_mm = 0.0;  // depth of field
  double cast_far_mm = 0.0;                // rays are cast this far
  double lift_mm = 0.0;                    // start of the detector ray above the surface
  double cos_max_incidence = 0.0;
};

// Moves a tessellation hit onto the real surface foot + d(foot) n of its exact face: root of
// f(t) = (r(t) - foot(t)) . n(t) - d(foot(t)) along the ray r(t) = o + t dir, Newton steps
// t -= f / (dir . n) kept inside the bracket [f > 0, f < 0] (f decreases along the ray).
bool RefineOnSurface(const Context& c, const RayHit& hit, const Eigen::Vector3d& o, const Eigen::Vector3d& dir,
                     Return* out) {
  const Face& face = c.model.face(hit.face_id);
  const Mesh& mesh = c.model.mesh;
  const Eigen::Vector3i& tri = mesh.triangles[static_cast<size_t>(hit.triangle)];
  if (!face.has_exact_surface() || mesh.vertex_uv.size() != mesh.vertices.size()) {
    // A mesh face: the triangle is the surface (tangent-plane displacement).
    const Eigen::Vector3d n = mesh.TriangleNormal(static_cast<size_t>(hit.triangle));
    const double slope = dir.dot(n);
    if (slope >= 0.0) return false;
    out->foot = o + hit.t * dir;
    out->normal = n;
    out->deviation_mm = c.defects.Displacement(hit.face_id, out->foot);
    out->t_mm = hit.t + out->deviation_mm / slope;
    return true;
  }
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) uv += hit.barycentric[k] * mesh.vertex_uv[static_cast<size_t>(tri[k])];
  double t = hit.t;
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (int it = 0; it < kMaxRefineIterations; ++it) {
    const Eigen::Vector3d p = o + t * dir;
    const SurfaceProjection proj =
        ProjectOntoFace(c.prepared[static_cast<size_t>(hit.face_id - 1)], p, uv, c.options.projection);
    if (!proj.found() || !proj.converged) return false;
    uv = proj.uv;
    const Eigen::Vector3d r = p - proj.foot;
    const double sd = r.dot(proj.normal);
    const double d = c.defects.Displacement(hit.face_id, proj.foot);
    const double f = sd - d;
    if (std::abs(f) < kSurfaceResidualMm) {
      if ((r - sd * proj.normal).norm() > kTangentialResidualMm) return false;
      out->t_mm = t;
      out->uv = proj.uv;
      out->exact = true;
      out->foot = proj.foot;
      out->normal = proj.normal;
      out->deviation_mm = d;
      return true;
    }
    (f > 0 ? lo : hi) = t;
    const double slope = dir.dot(proj.normal);
    double next = slope < -1e-6 ? t - f / slope : std::numeric_limits<double>::quiet_NaN();
    if (!(next > lo && next < hi)) {
      if (!std::isfinite(lo) || !std::isfinite(hi)) return false;
      next = 0.5 * (lo + hi);
    }
    t = next;
  }
  return false;
}

// True when the detector sees the spot at q (CAD frame, already lifted off the surface along
// normal n): facing it, and neither the part nor the fixture in between.
bool DetectorSees(const Context& c, const Eigen::Vector3d& q, const Eigen::Vector3d& n,
                  const Eigen::Vector3d& detector_in_cad) {
  if (c.plan.baseline_mm <= 0.0) return true;  // the laser ray itself reached the spot
  const Eigen::Vector3d v = detector_in_cad - q;
  const double dist = v.norm();
  const Eigen::Vector3d u = v / dist;
  if (u.dot(n) <= 0.0) return false;
  if (c.index.Intersect(q, u, 0.0, dist).found()) return false;
  double t = 0.0;
  Eigen::Vector3d fn;
  return !c.plan.fixture.Intersect(c.scan_from_cad * q, c.scan_from_cad.Rotate(u), 0.0, dist, &t, &fn);
}

// Phase 1: one laser ray, first hit wins; everything but outliers and noise.
Outcome CastRay(const Context& c, const Eigen::Vector3d& o_c, const Eigen::Vector3d& d_c,
                const Eigen::Vector3d& detector_c, Rng& rng, Return* out) {
  const RayHit hit = c.index.Intersect(o_c, d_c, 0.0, c.cast_far_mm);
  double t_fix = 0.0;
  Eigen::Vector3d n_fix;
  const RigidTransform& s_from_c = c.scan_from_cad;
  const bool fixture_hit = c.plan.fixture.Intersect(s_from_c * o_c, s_from_c.Rotate(d_c), 0.0,
                                                    hit.found() ? hit.t : c.cast_far_mm, &t_fix, &n_fix);
  if (fixture_hit) {
    out->kind = PointKind::kClutter;
    out->t_mm = t_fix;
    out->normal = s_from_c.Inverse().Rotate(n_fix);
  } else if (hit.found() && hit.face_id >= 1 && hit.face_id <= static_cast<int>(c.model.faces.size())) {
    out->kind = PointKind::kSurface;
    out->face_id = hit.face_id;
    if (-d_c.dot(c.model.mesh.TriangleNormal(static_cast<size_t>(hit.triangle))) <= 0.0) return Outcome::kGrazing;
    if (!RefineOnSurface(c, hit, o_c, d_c, out)) return Outcome::kRefineFailed;
  } else {
    return Outcome::kMissed;
  }
  if (out->t_mm < c.t_near_mm || out->t_mm > c.t_far_mm) return Outcome::kOutOfDepth;
  out->cos_incidence = -d_c.dot(out->normal);
  if (out->cos_incidence <= c.cos_max_incidence) return Outcome::kGrazing;
  // The detector ray starts from the nominal surface (or the bump top) lifted clear of the
  // tessellation: self-shadowing of a dent by its own rim is not modelled.
  const Eigen::Vector3d on_surface = out->kind == PointKind::kSurface
                                         ? Eigen::Vector3d(out->foot + std::max(out->deviation_mm, 0.0) * out->normal)
                                         : Eigen::Vector3d(o_c + out->t_mm * d_c);
  if (!DetectorSees(c, on_surface + c.lift_mm * out->normal, out->normal, detector_c)) return Outcome::kOccluded;
  if (c.sensor.dropout_probability > 0.0 && rng.Uniform() < c.sensor.dropout_probability) return Outcome::kDropout;
  return Outcome::kReturn;
}

// Multipath: the spot's specular reflection lights a concave neighbour at h; the detector
// sees h and triangulates it onto the laser ray (closest point of the ray to the line
// detector-h). False when no neighbour is lit or the result falls outside the depth of field.
bool MultipathRange(const Context& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Return& r,
                    const Eigen::Vector3d& detector, double* t_out) {
  const Eigen::Vector3d p = o + r.t_mm * d;
  const Eigen::Vector3d reflected = d - 2.0 * d.dot(r.normal) * r.normal;
  const Eigen::Vector3d q = p + c.lift_mm * r.normal;
  const RayHit second = c.index.Intersect(q, reflected, 0.0, c.sensor.multipath_max_distance_mm);
  if (!second.found()) return false;
  const Eigen::Vector3d h = q + second.t * reflected;
  const Eigen::Vector3d e = h - detector;
  const Eigen::Vector3d w0 = o - detector;
  const double b = d.dot(e), cc = e.dot(e), dd = d.dot(w0), ee = e.dot(w0);
  const double denom = cc - b * b;  // |d| = 1
  if (denom < 1e-12 * cc) return false;
  const double t = (b * ee - cc * dd) / denom;
  if (t < c.t_near_mm || t > c.t_far_mm || std::abs(t - r.t_mm) < c.sensor.speckle_min_mm) return false;
  *t_out = t;
  return true;
}

struct Output {
  std::vector<Eigen::Vector3d> points, origins;
  std::vector<PointTruth> truth;
  int64_t thinned = 0;
  double min_sigma_mm = std::numeric_limits<double>::infinity(), max_sigma_mm = 0.0;
};

// A time-of-flight pixel straddling a depth jump to a neighbouring sample of its row mixes
// the two ranges: the range of the neighbour beyond the larger jump, NaN when there is none.
// A jump is a range step larger than one surface can make between neighbouring rays (range x
// ray angle x tan of the largest incidence) plus five noise sigmas.
double MixedPixelPartner(const Context& c, const std::vector<Return>& returns, size_t j) {
  const Return& r = returns[j];
  const double ray_angle = c.plan.camera ? 1.0 / c.plan.camera_plan.focal_px
                                         : 2.0 * c.plan.half_fov_rad / std::max(1, c.plan.points_per_profile - 1);
  const double jump = 5.0 * RangeSigmaMm(c.sensor, r.t_mm, r.cos_incidence) +
                      r.t_mm * ray_angle * std::tan(std::min(c.sensor.max_incidence_deg, 85.0) * kDegToRad);
  double partner = kNan, best = jump;
  for (size_t k : {j - 1, j + 1}) {
    if (k >= returns.size() || std::abs(returns[k].sample - r.sample) != 1) continue;
    const double d = std::abs(returns[k].t_mm - r.t_mm);
    if (d > best) {
      best = d;
      partner = returns[k].t_mm;
    }
  }
  return partner;
}

// Phase 2: thinning of fixture clutter, spurious replacement, noise along the ray.
void EmitProfile(const Context& c, const ProfileJob& job, const std::vector<Return>& returns, double keep_clutter,
                 double spurious, Rng& rng, Output* out) {
  const ViewPlan& view = c.plan.views[static_cast<size_t>(job.view)];
  const Eigen::Vector3d origin_m = c.plan.LaserOrigin(job);
  const Eigen::Vector3d o_c = view.cad_from_machine * origin_m;
  const Eigen::Vector3d detector_c = view.cad_from_machine * c.plan.Detector(job, origin_m);
  for (size_t j = 0; j < returns.size(); ++j) {
    const Return& r = returns[j];
    const Eigen::Vector3d d_c = view.cad_from_machine.Rotate(c.plan.RayDirection(job, r.sample));
    PointTruth truth;
    truth.view = job.view;
    truth.kind = r.kind;
    double t = r.t_mm;
    if (r.kind == PointKind::kClutter) {
      if (rng.Uniform() >= keep_clutter) {
        ++out->thinned;
        continue;
      }
    }
    if (c.sensor.mixed_pixel_probability > 0.0 && rng.Uniform() < c.sensor.mixed_pixel_probability) {
      const double partner = MixedPixelPartner(c, returns, j);
      if (std::isfinite(partner)) {
        truth.kind = PointKind::kSpeckle;
        t += rng.Uniform(0.2, 0.8) * (partner - t);
      }
    }
    // Part returns (not already mixed) may become speckle or multipath; no draw otherwise, so
    // a seed gives the same scan with and without these options.
    if (truth.kind == PointKind::kSurface && rng.Uniform() < spurious) {
      double t_multipath = 0.0;
      if (rng.Uniform() < c.sensor.multipath_share && MultipathRange(c, o_c, d_c, r, detector_c, &t_multipath)) {
        truth.kind = PointKind::kMultipath;
        t = t_multipath;
      } else {
        truth.kind = PointKind::kSpeckle;
        const double magnitude = rng.Uniform(c.sensor.speckle_min_mm, c.sensor.speckle_max_mm);
        t += rng.Uniform() < 0.5 ? -magnitude : magnitude;
      }
    }
    const double sigma = RangeSigmaMm(c.sensor, r.t_mm, r.cos_incidence);
    t += rng.Normal(0.0, sigma);
    const Eigen::Vector3d m_c = o_c + t * d_c;
    if (!m_c.allFinite()) continue;  // no point rather than a non-finite one (extreme noise settings)
    if (truth.kind == PointKind::kSurface) {
      out->min_sigma_mm = std::min(out->min_sigma_mm, sigma);
      out->max_sigma_mm = std::max(out->max_sigma_mm, sigma);
      truth.face_id = r.face_id;
      truth.true_deviation_mm = r.deviation_mm;
      // Exact distance from the face the point was measured on; tangent plane on mesh faces.
      truth.measured_deviation_mm = (m_c - r.foot).dot(r.normal);
      if (r.exact) {
        const SurfaceProjection proj =
            ProjectOntoFace(c.prepared[static_cast<size_t>(r.face_id - 1)], m_c, r.uv, c.options.projection);
        if (proj.found() && proj.converged) truth.measured_deviation_mm = proj.signed_distance_mm;
      }
      truth.foot_in_cad = r.foot;
    }
    out->points.push_back(c.scan_from_cad * m_c);
    if (c.options.keep_sensor_origins) out->origins.push_back(c.scan_from_cad * o_c);
    out->truth.push_back(truth);
  }
}

// Where the rays went when none returned from the part, with the sensor keys that decide it.
std::string NoPointsMessage(const SimulationSummary& s) {
  std::ostringstream m;
  m << "no ray returned a point from the part: of " << s.rays << " rays, " << s.missed
    << " missed it (the pose, field_of_view_deg, scan_margin_mm), " << s.out_of_depth
    << " met it outside the depth of field (standoff_mm, depth_of_field_mm), " << s.grazing
    << " at grazing incidence (max_incidence_deg), " << s.occluded << " out of the detector's view (baseline_mm), "
    << s.random_dropouts << " were dropped (dropout_probability), " << s.refine_failed
    << " could not be placed on the exact surface";
  return m.str();
}

}  // namespace

RigidTransform SimulationPose(const SimulationOptions& options, const CadModel& model) {
  if (options.pose_mode == PoseMode::kGiven) return options.scan_from_cad;
  Rng rng(StreamSeed(options.seed, 0x706f7365 /* "pose" */, 0));
  const double yaw = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  const double tilt_axis = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  const double tilt = rng.Uniform(0.0, options.random_max_tilt_deg * kDegToRad);
  const double sx = rng.Uniform(-options.random_max_shift_mm, options.random_max_shift_mm);
  const double sy = rng.Uniform(-options.random_max_shift_mm, options.random_max_shift_mm);
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(tilt_axis), std::sin(tilt_axis), 0.0)) *
       Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  const Eigen::Vector3d centre = model.mesh.vertices.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(model.BoundingBox().center());
  return RigidTransform(r, Eigen::Vector3d(sx, sy, 0.0) - r * centre);
}

SimulationSummary RunSimulation(const SimulationOptions& options, const CadModel& model, Scan* scan,
                                ScanTruth* truth, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  Progress& prog = progress ? *progress : NullProgress();
  SimulationSummary summary;
  *scan = Scan();
  *truth = ScanTruth();
  auto finish = [&](SimulationSummary::Termination term, const std::string& message) {
    summary.termination = term;
    summary.message = message;
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (term != SimulationSummary::Termination::kSuccess) {
      *scan = Scan();
      *truth = ScanTruth();
    }
    CI_LOG(kInfo) << "simulate: " << summary.BriefReport();
    return summary;
  };
  std::string error;
  if (!options.Check(&error)) return finish(SimulationSummary::Termination::kInvalidInput, error);
  const Mesh& mesh = model.mesh;
  if (model.faces.empty() || mesh.num_triangles() == 0 || mesh.triangle_face_id.size() != mesh.num_triangles()) {
    return finish(SimulationSummary::Termination::kInvalidInput,
                  "the CAD model needs faces and a tessellation with a face id per triangle");
  }
  DefectField defects;
  Status st = DefectField::Build(options.defects, model, &defects);
  if (!st.ok()) return finish(SimulationSummary::Termination::kInvalidInput, st.message());
  std::unique_ptr<MeshIndex> index = MeshIndex::Build(mesh, &st);
  if (!index || !st.ok()) return finish(SimulationSummary::Termination::kInvalidInput, "ray index: " + st.message());

  const SensorOptions& sensor = options.sensor;
  const RigidTransform scan_from_cad = SimulationPose(options, model);
  summary.cad_from_scan = scan_from_cad.Inverse();
  if (Status sized = CheckScanPlanSize(sensor, mesh, scan_from_cad, options.plan_limits); !sized.ok()) {
    return finish(SimulationSummary::Termination::kOverLimit, sized.message());
  }
  const ScanPlan plan = BuildScanPlan(sensor, mesh, scan_from_cad, options.object_meshes, &st);
  if (!st.ok()) return finish(SimulationSummary::Termination::kInvalidInput, st.message());
  summary.views = static_cast<int>(plan.views.size());
  summary.passes = plan.num_passes();
  summary.profiles = static_cast<int64_t>(plan.jobs.size());
  CI_LOG(kInfo) << "simulate: " << summary.views << " view(s), " << summary.passes << " pass(es), " << summary.profiles
                << " profiles of " << sensor.points_per_profile << " rays";

  std::vector<PreparedFace> prepared;
  prepared.reserve(model.faces.size());
  for (const Face& face : model.faces) prepared.emplace_back(face);
  Context c{options, sensor, model, *index, defects, prepared, plan, scan_from_cad};
  c.t_near_mm = sensor.standoff_mm - 0.5 * sensor.depth_of_field_mm;
  c.t_far_mm = sensor.standoff_mm + 0.5 * sensor.depth_of_field_mm;
  c.cast_far_mm = c.t_far_mm + defects.MaxAbsDisplacementMm() + 1.0;
  // Clear of the tessellation (the exact surface is within the chord tolerance of it) and of
  // rounding: 2 chords + 1 um.
  c.lift_mm = 2.0 * model.chord_tolerance_mm + 1e-3;
  c.cos_max_incidence = std::cos(sensor.max_incidence_deg * kDegToRad);

  // Phase 1: genuine returns, profile by profile in parallel, chunked for progress/cancel.
  const int64_t num_jobs = static_cast<int64_t>(plan.jobs.size());
  std::vector<std::vector<Return>> returns(static_cast<size_t>(num_jobs));
  std::vector<Counters> counters(static_cast<size_t>(num_jobs));
  for (int64_t begin = 0; begin < num_jobs; begin += kJobsPerChunk) {
    if (prog.IsCancelled()) return finish(SimulationSummary::Termination::kCancelled, "cancelled while scanning");
    const int64_t end = std::min(num_jobs, begin + kJobsPerChunk);
    tbb::parallel_for(begin, end, [&](int64_t j) {
      const ProfileJob& job = plan.jobs[static_cast<size_t>(j)];
      const ViewPlan& view = plan.views[static_cast<size_t>(job.view)];
      Rng rng(StreamSeed(options.seed, 1, static_cast<uint64_t>(j)));
      const Eigen::Vector3d origin_m = plan.LaserOrigin(job);
      const Eigen::Vector3d o_c = view.cad_from_machine * origin_m;
      const Eigen::Vector3d detector_c = view.cad_from_machine * plan.Detector(job, origin_m);
      for (int k = 0; k < plan.points_per_profile; ++k) {
        Return r;
        r.sample = k;
        const Eigen::Vector3d d_c = view.cad_from_machine.Rotate(plan.RayDirection(job, k));
        const Outcome outcome = CastRay(c, o_c, d_c, detector_c, rng, &r);
        counters[static_cast<size_t>(j)].Add(outcome);
        if (outcome == Outcome::kReturn) returns[static_cast<size_t>(j)].push_back(r);
      }
    });
    prog.Update("simulate", 0.95 * static_cast<double>(end) / static_cast<double>(num_jobs));
  }
  int64_t genuine_surface = 0, genuine_clutter = 0;
  for (int64_t j = 0; j < num_jobs; ++j) {
    const Counters& k = counters[static_cast<size_t>(j)];
    summary.rays += k.rays;
    summary.missed += k.missed;
    summary.out_of_depth += k.out_of_depth;
    summary.grazing += k.grazing;
    summary.occluded += k.occluded;
    summary.random_dropouts += k.dropouts;
    summary.refine_failed += k.refine_failed;
    for (const Return& r : returns[static_cast<size_t>(j)]) (r.kind == PointKind::kSurface ? genuine_surface : genuine_clutter)++;
  }
  if (genuine_surface == 0) return finish(SimulationSummary::Termination::kNoPoints, NoPointsMessage(summary));

  // Outlier budget over P surface and C fixture returns: N points of which f N outliers, at
  // most s f N of them fixture returns (thinned with probability 1 - keep_clutter), the rest
  // surface returns replaced by spurious points with probability `spurious`.
  const double f = sensor.outlier_fraction, s = sensor.clutter_share;
  const double p_count = static_cast<double>(genuine_surface), c_count = static_cast<double>(genuine_clutter);
  double kept_clutter = c_count;
  if (!sensor.keep_all_clutter && c_count * (1.0 - s * f) > s * f * p_count) kept_clutter = s * f * p_count / (1.0 - s * f);
  const double keep_clutter = c_count > 0.0 ? kept_clutter / c_count : 1.0;
  const double spurious = sensor.keep_all_clutter ? f : std::max(0.0, (f * (p_count + kept_clutter) - kept_clutter) / p_count);

  // Phase 2: emit points in scan order.
  std::vector<Output> outputs(static_cast<size_t>(num_jobs));
  tbb::parallel_for(int64_t{0}, num_jobs, [&](int64_t j) {
    Rng rng(StreamSeed(options.seed, 2, static_cast<uint64_t>(j)));
    EmitProfile(c, plan.jobs[static_cast<size_t>(j)], returns[static_cast<size_t>(j)], keep_clutter, spurious, rng,
                &outputs[static_cast<size_t>(j)]);
  });
  returns.clear();
  summary.points_per_face.assign(model.faces.size(), 0);
  summary.min_sigma_mm = std::numeric_limits<double>::infinity();
  for (Output& out : outputs) {
    scan->points.insert(scan->points.end(), out.points.begin(), out.points.end());
    scan->sensor_origins.insert(scan->sensor_origins.end(), out.origins.begin(), out.origins.end());
    truth->points.insert(truth->points.end(), out.truth.begin(), out.truth.end());
    summary.clutter_thinned += out.thinned;
    summary.min_sigma_mm = std::min(summary.min_sigma_mm, out.min_sigma_mm);
    summary.max_sigma_mm = std::max(summary.max_sigma_mm, out.max_sigma_mm);
    out = Output();
  }
  for (const PointTruth& p : truth->points) {
    switch (p.kind) {
      case PointKind::kSurface:
        ++summary.surface_points;
        ++summary.points_per_face[static_cast<size_t>(p.face_id - 1)];
        break;
      case PointKind::kSpeckle: ++summary.speckle_points; break;
      case PointKind::kMultipath: ++summary.multipath_points; break;
      case PointKind::kClutter: ++summary.clutter_points; break;
    }
  }
  summary.points = static_cast<int64_t>(truth->points.size());
  summary.outlier_fraction = truth->OutlierFraction();
  for (int64_t n : summary.points_per_face) summary.faces_hit += n > 0 ? 1 : 0;
  if (summary.surface_points == 0) summary.min_sigma_mm = 0.0;

  if (plan.camera && sensor.camera_frame) {
    // camera_from_machine: the machine (scan) frame's points into the camera's.
    const RigidTransform machine_from_camera(plan.camera_plan.machine_from_camera, plan.camera_plan.centre);
    const RigidTransform camera_from_machine = machine_from_camera.Inverse();
    tbb::parallel_for(size_t{0}, scan->points.size(), [&](size_t i) { scan->points[i] = camera_from_machine * scan->points[i]; });
    for (Eigen::Vector3d& o : scan->sensor_origins) o = camera_from_machine * o;
    summary.cad_from_scan = summary.cad_from_scan * machine_from_camera;
  }
  truth->cad_from_scan = summary.cad_from_scan;
  truth->seed = options.seed;
  truth->cad_path = model.path;
  truth->defects_yaml = options.defects.defects.empty() ? "" : DefectSpecToYaml(options.defects);
  truth->sensor_yaml = SensorOptionsToYaml(sensor);
  prog.Update("simulate", 1.0);
  return finish(SimulationSummary::Termination::kSuccess, "simulated " + std::to_string(summary.points) + " points");
}

}  // namespace cadinspect
