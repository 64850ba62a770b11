#include "segmentation/labelling.h"

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cad/closest_point.h"
#include "common/knn_index.h"
#include "common/logging.h"
#include "common/spatial_order.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "segmentation/face_candidates.h"
#include "segmentation/label_counts.h"

namespace cadinspect {
namespace {

// The first candidate search reaches this many times (ambiguity margin + 4 sensor sigmas):
// a face's own points (within 4 sigma of it, 99.99 %) are decided by it with room for their
// rivals; points farther off (defects, outliers near the surface, edges where no face
// agrees) search again out to the outlier distance. Speed only: the labels are the same.
constexpr double kFirstRadiusFactor = 2.0;
// Rounding allowance of the first-radius test (distances are ~1 mm, rounded to ~1e-16 mm).
constexpr double kRadiusSlackMm = 1e-9;
// Points of the strided subsample on which the median distance (pose check) is measured:
// the median of 20 000 points is within ~1 % (1 sigma) of the whole cloud's.
constexpr size_t kMedianSample = 20000;

struct Inputs {
  const std::vector<Eigen::Vector3d>& points;
  int rows = 0, cols = 0;                                // organised grid, or 0 x 0
  const std::vector<Eigen::Vector3d>* origins = nullptr; // sensor origins, CAD frame, or null
};

// Per-thread scratch space.
struct Scratch {
  std::vector<ClosestPointHit> hits;
  std::vector<FaceCandidate> candidates;
  std::vector<uint32_t> indices;
  std::vector<float> sq_distances;
  std::vector<Eigen::Vector3d> neighbours;
  // The previous k-NN query of this thread (points come in Morton order, so it is near):
  // its k-th distance plus the step to the next query bounds that one's k-th distance.
  Eigen::Vector3d previous_query = Eigen::Vector3d::Zero();
  double previous_kth_mm = std::numeric_limits<double>::infinity();
  size_t previous_k = 0;
};

class Labeller {
 public:
  Labeller(const SegmentationOptions& o, const CadProjector& projector, const Inputs& in,
           const KnnIndex* knn)
      : o_(o),
        projector_(projector),
        prepared_(projector.prepared_faces()),
        in_(in),
        knn_(knn),
        first_radius_mm_(std::min(o.outlier_distance_mm,
                                  kFirstRadiusFactor * (o.ambiguity_margin_mm + 4.0 * o.local_fit.sensor_sigma_mm))) {}

  void Label(size_t i, Scratch* s, PointLabel* out) const {
    const Eigen::Vector3d& p = in_.points[i];
    *out = PointLabel();
    if (!p.allFinite()) return;  // kOutlier, no data
    // The faces within first_radius_mm_ first (the rule's outcome on them is final unless the
    // fit is reliable and no face among them qualifies with room for a rival, see below),
    // then, if needed, all within the outlier distance.
    Candidates(p, first_radius_mm_, s);
    bool complete = first_radius_mm_ >= o_.outlier_distance_mm;
    auto& c = s->candidates;
    if (c.empty() && !complete) {
      Candidates(p, o_.outlier_distance_mm, s);
      complete = true;
    }
    if (c.empty()) return;  // kOutlier: no face within the outlier distance
    const LocalSurfaceEstimate fit = Fit(i, s);

    out->fit_status = fit.status;
    out->fit_rms_mm = fit.fit_rms_mm;
    out->point_residual_mm = fit.point_residual_mm;
    out->neighbours_used = fit.neighbours_used;
    const Eigen::Vector3d* origin =
        (o_.use_sensor_direction && in_.origins && in_.origins->size() == in_.points.size() &&
         (*in_.origins)[i].allFinite())
            ? &(*in_.origins)[i]
            : nullptr;

    int chosen = -1, rival = -1;
    Choose(p, fit, origin, c, &chosen, &rival);
    // The candidates within the first radius are the nearest of all (a prefix of them, in the
    // same order). Every path of the rule below reads only a prefix that ends within it when
    // the fit is unreliable (record: the nearest) or when a face qualifies there and a rival,
    // within ambiguity_margin_mm of it, would be too. Otherwise (nothing qualifies there: a
    // farther face may, or the distance-only rule applies) the rule runs on all of them.
    if (!complete && fit.reliable() &&
        !(chosen >= 0 && c[chosen].distance_mm + o_.ambiguity_margin_mm < first_radius_mm_ - kRadiusSlackMm)) {
      Candidates(p, o_.outlier_distance_mm, s);
      Choose(p, fit, origin, c, &chosen, &rival);
    }
    const bool spike = fit.reliable() && std::abs(fit.point_residual_mm) > o_.max_point_residual_mm;
    const int near_only = (chosen < 0 && !spike && fit.reliable()) ? DistanceOnly(p, origin, c) : -1;
    const FaceCandidate& record = c[chosen >= 0 ? chosen : (near_only >= 0 ? near_only : 0)];
    Fill(p, fit, origin, record, out);
    if (near_only >= 0) {
      out->reason = LabelReason::kLabelled;
      out->face_id = record.face_id;
      out->by_distance_only = true;
    } else if (!fit.reliable()) {
      out->reason = LabelReason::kDisagrees;
    } else if (spike) {
      out->reason = LabelReason::kOutlier;  // a spike off its own neighbourhood's surface
    } else if (chosen < 0) {
      out->reason = LabelReason::kDisagrees;
    } else if (rival >= 0) {
      out->reason = LabelReason::kAmbiguous;
    } else {
      out->reason = LabelReason::kLabelled;
      out->face_id = record.face_id;
    }
  }

 private:
  LocalSurfaceEstimate Fit(size_t i, Scratch* s) const {
    const Eigen::Vector3d& p = in_.points[i];
    LocalSurfaceEstimate fit;
    if (in_.rows > 0) {
      GridNeighbours(in_.points, in_.rows, in_.cols, static_cast<int>(i / in_.cols),
                     static_cast<int>(i % in_.cols), o_.grid_window, o_.grid_jump_factor,
                     &s->indices);
      Gather(s);
      return FitLocalSurface(p, s->neighbours, o_.local_fit);
    }
    size_t k = static_cast<size_t>(o_.neighbours);
    while (true) {
      if (o_.neighbourhood_radius_mm > 0.0) {
        knn_->WithinRadius(p, o_.neighbourhood_radius_mm, static_cast<size_t>(o_.max_neighbours),
                           &s->indices);
      } else {
        const double bound = s->previous_k == k ? s->previous_kth_mm + (p - s->previous_query).norm()
                                                : std::numeric_limits<double>::infinity();
        knn_->Nearest(p, k, &s->indices, &s->sq_distances, bound);
        s->previous_query = p;
        s->previous_k = s->indices.size() == k ? k : 0;
        if (s->previous_k) s->previous_kth_mm = std::sqrt(static_cast<double>(s->sq_distances.back()));
      }
      Gather(s);
      fit = FitLocalSurface(p, s->neighbours, o_.local_fit);
      const bool thin = fit.status == LocalFitStatus::kDegenerate ||
                        fit.status == LocalFitStatus::kPlaneOnly || fit.below_noise;
      if (!thin || !o_.grow_degenerate_neighbourhoods || o_.neighbourhood_radius_mm > 0.0 ||
          k >= static_cast<size_t>(o_.max_neighbours) || s->indices.size() < k) {
        return fit;
      }
      k = std::min(2 * k, static_cast<size_t>(o_.max_neighbours));
    }
  }

  // The candidate faces within radius_mm of p (exact distance), nearest first.
  void Candidates(const Eigen::Vector3d& p, double radius_mm, Scratch* s) const {
    FindFaceCandidates(projector_, prepared_, o_.projection, p, radius_mm, &s->hits, &s->candidates);
    auto& c = s->candidates;
    c.erase(std::remove_if(c.begin(), c.end(), [&](const FaceCandidate& f) { return !(f.distance_mm <= radius_mm); }),
            c.end());
  }

  // The paper's rule on candidates c (nearest first): the nearest face that qualifies
  // (chosen, -1: none) and a qualifying one within ambiguity_margin_mm of it (rival, -1: none).
  void Choose(const Eigen::Vector3d& p, const LocalSurfaceEstimate& fit, const Eigen::Vector3d* origin,
              const std::vector<FaceCandidate>& c, int* chosen, int* rival) const {
    *chosen = -1;
    *rival = -1;
    for (size_t k = 0; k < c.size() && fit.reliable(); ++k) {
      if (!Qualifies(p, fit, origin, c[k])) continue;
      if (*chosen < 0) {
        *chosen = static_cast<int>(k);
      } else if (c[k].distance_mm - c[*chosen].distance_mm < o_.ambiguity_margin_mm) {
        *rival = static_cast<int>(k);
        return;
      } else {
        return;  // sorted by distance: no later face can be a rival
      }
    }
  }

  void Gather(Scratch* s) const {
    s->neighbours.clear();
    for (uint32_t j : s->indices) s->neighbours.push_back(in_.points[j]);
  }

  // The estimated normal and H oriented for candidate c: towards the sensor when its origin
  // is known, otherwise to agree with the face's outward normal.
  static void Orient(const LocalSurfaceEstimate& fit, const Eigen::Vector3d& p,
                     const Eigen::Vector3d* origin, const FaceCandidate& c, Eigen::Vector3d* n,
                     double* h) {
    const double side = origin ? fit.normal.dot(*origin - p) : fit.normal.dot(c.normal);
    const double sign = side < 0.0 ? -1.0 : 1.0;
    *n = sign * fit.normal;
    *h = sign * fit.mean_curvature;
  }

  // The candidate a point whose reliable fit agrees with no face takes by distance alone (see
  // SegmentationOptions::distance_only_sigmas), or -1: the nearest face the point lies over
  // (and, origin known, that faces the sensor) within the noise band, with no other such face
  // within ambiguity_margin_mm of its distance.
  int DistanceOnly(const Eigen::Vector3d& p, const Eigen::Vector3d* origin,
                   const std::vector<FaceCandidate>& c) const {
    const double band = o_.distance_only_sigmas * o_.local_fit.sensor_sigma_mm;
    int found = -1;
    for (size_t k = 0; k < c.size(); ++k) {
      if (c[k].tangential_offset_mm > o_.max_tangential_offset_mm) continue;
      if (origin && c[k].normal.dot(*origin - p) <= 0.0) continue;  // faces away: unseen
      if (found < 0) {
        if (!(c[k].distance_mm <= band)) return -1;
        found = static_cast<int>(k);
      } else {
        // Sorted by distance: the first other face decides.
        return c[k].distance_mm - c[found].distance_mm < o_.ambiguity_margin_mm ? -1 : found;
      }
    }
    return found;
  }

  bool Qualifies(const Eigen::Vector3d& p, const LocalSurfaceEstimate& fit,
                 const Eigen::Vector3d* origin, const FaceCandidate& c) const {
    if (c.tangential_offset_mm > o_.max_tangential_offset_mm) return false;
    Eigen::Vector3d n;
    double h;
    Orient(fit, p, origin, c, &n, &h);
    const double angle = DegFromRad(std::acos(std::clamp(n.dot(c.normal), -1.0, 1.0)));
    if (!(angle <= o_.max_angle_deg)) return false;
    if (!c.curvature_known) return true;
    const double z = o_.curvature_tolerance_sigmas;
    const double k_tol = std::max(o_.gaussian_curvature_tolerance_per_mm2, z * fit.gaussian_curvature_sigma);
    const double h_tol = std::max(o_.mean_curvature_tolerance_per_mm, z * fit.mean_curvature_sigma);
    return std::abs(fit.gaussian_curvature - c.gaussian_curvature) <= k_tol &&
           std::abs(h - c.mean_curvature) <= h_tol;
  }

  static void Fill(const Eigen::Vector3d& p, const LocalSurfaceEstimate& fit,
                   const Eigen::Vector3d* origin, const FaceCandidate& c, PointLabel* out) {
    out->nearest_face_id = c.face_id;
    out->uv = c.uv;
    out->foot = c.foot;
    out->signed_distance_mm = c.signed_distance_mm;
    out->surface_normal = c.normal;
    out->surface_gaussian_curvature = c.curvature_known ? c.gaussian_curvature
                                                        : std::numeric_limits<double>::quiet_NaN();
    out->surface_mean_curvature = c.curvature_known ? c.mean_curvature
                                                    : std::numeric_limits<double>::quiet_NaN();
    if (fit.normal.squaredNorm() > 0.5) {
      Eigen::Vector3d n;
      double h;
      Orient(fit, p, origin, c, &n, &h);
      out->point_normal = n;
      out->angle_deg = DegFromRad(std::acos(std::clamp(n.dot(c.normal), -1.0, 1.0)));
      if (fit.status == LocalFitStatus::kOk || fit.status == LocalFitStatus::kTooFewNeighbours) {
        out->point_gaussian_curvature = fit.gaussian_curvature;
        out->point_mean_curvature = h;
      }
    }
  }

  const SegmentationOptions& o_;
  const CadProjector& projector_;
  const std::vector<PreparedFace>& prepared_;  // the projector's
  const Inputs& in_;
  const KnnIndex* knn_;
  const double first_radius_mm_;  // of the first candidate search
};

// Median unsigned tessellation distance over a strided subsample of the finite points
// (no face within outlier_distance_mm counts as infinite).
double MedianDistance(const MeshIndex& index, const Inputs& in, double radius_mm) {
  std::vector<size_t> finite;
  finite.reserve(in.points.size());
  for (size_t i = 0; i < in.points.size(); ++i) {
    if (in.points[i].allFinite()) finite.push_back(i);
  }
  if (finite.empty()) return std::numeric_limits<double>::infinity();
  const size_t stride = std::max<size_t>(1, finite.size() / kMedianSample);
  std::vector<double> d((finite.size() + stride - 1) / stride);
  tbb::parallel_for(size_t{0}, d.size(), [&](size_t j) {
    const ClosestPointHit hit = index.Closest(in.points[finite[j * stride]], radius_mm);
    d[j] = hit.found() ? hit.distance : std::numeric_limits<double>::infinity();
  });
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

SegmentationSummary Run(const SegmentationOptions& options, const CadProjector& projector,
                        const Inputs& in, Labelling* labelling, Progress* progress) {
  const SteadyTime start = SteadyNow();
  Progress& prog = progress ? *progress : NullProgress();
  SegmentationSummary summary;
  labelling->labels.clear();
  const CadModel& model = projector.model();
  summary.points = static_cast<int>(in.points.size());
  summary.organised = in.rows > 0;
  std::string error;
  if (!options.Check(&error)) {
    summary.termination = SegmentationSummary::Termination::kInvalidOptions;
    summary.message = error;
    return summary;
  }
  if (in.rows > 0 && static_cast<size_t>(in.rows) * in.cols != in.points.size()) {
    summary.termination = SegmentationSummary::Termination::kInvalidOptions;
    summary.message = "organised scan: rows * cols = " + std::to_string(in.rows * in.cols) +
                      " but the scan holds " + std::to_string(in.points.size()) + " points";
    return summary;
  }
  CI_LOG(kInfo) << "segmentation: " << in.points.size() << " points, " << model.faces.size()
                << " faces" << (in.rows > 0 ? " (organised)" : "");

  summary.median_distance_mm = MedianDistance(
      projector.index(), in, options.outlier_distance_mm + model.chord_tolerance_mm);
  if (!(summary.median_distance_mm <= options.max_median_distance_mm)) {
    summary.termination = SegmentationSummary::Termination::kPoseMismatch;
    std::ostringstream m;
    m << "the scan does not fit the CAD in this pose: median distance to the model ";
    if (std::isfinite(summary.median_distance_mm)) {
      m << summary.median_distance_mm << " mm";
    } else {
      m << "beyond the outlier distance (" << options.outlier_distance_mm << " mm)";
    }
    m << " exceeds SegmentationOptions::max_median_distance_mm = " << options.max_median_distance_mm
      << " mm; check the registration (cadinspect register, its pose.json and flags) and the "
         "scan's units before segmenting";
    summary.message = m.str();
    summary.total_seconds = SecondsSince(start);
    return summary;
  }

  const size_t n = in.points.size();
  // Points in Morton order: consecutive points share k-d tree leaves, BVH nodes and faces.
  const std::vector<uint32_t> order = SpatialOrder(in.points);
  const SteadyTime tree_start = SteadyNow();
  std::unique_ptr<KnnIndex> knn;
  if (in.rows == 0) knn = std::make_unique<KnnIndex>(in.points, order);
  summary.index_seconds = SecondsSince(tree_start);
  std::vector<PointLabel>& labels = labelling->labels;
  labels.resize(n);
  const Labeller labeller(options, projector, in, knn.get());
  tbb::combinable<Scratch> scratch;
  const size_t chunk = std::max<size_t>(8192, n / 50);
  const SteadyTime loop_start = SteadyNow();
  for (size_t begin = 0; begin < n; begin += chunk) {
    if (prog.IsCancelled()) {
      labels.clear();
      summary.termination = SegmentationSummary::Termination::kCancelled;
      summary.message = "segmentation cancelled";
      summary.total_seconds = SecondsSince(start);
      return summary;
    }
    const size_t end = std::min(n, begin + chunk);
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                        Scratch& s = scratch.local();
                        for (size_t j = r.begin(); j < r.end(); ++j) {
                          const uint32_t i = order[j];
                          labeller.Label(i, &s, &labels[i]);
                        }
                      });
    prog.Update("segmentation", static_cast<double>(end) / n);
  }
  summary.labelling_seconds = SecondsSince(loop_start);

  // Counts and coverage.
  const SteadyTime coverage_start = SteadyNow();
  CountLabels(model, in.points, labels, options.coverage_cell_mm, &summary);
  summary.coverage_seconds = SecondsSince(coverage_start);
  summary.total_seconds = SecondsSince(start);
  summary.termination = SegmentationSummary::Termination::kSuccess;
  std::ostringstream m;
  m << summary.labelled << " of " << summary.points << " points labelled";
  summary.message = m.str();
  CI_LOG(kInfo) << "segmentation: " << summary.BriefReport();
  return summary;
}

}  // namespace

SegmentationSummary RunSegmentation(const SegmentationOptions& options,
                                    const CadProjector& projector,
                                    const std::vector<Eigen::Vector3d>& points_in_cad,
                                    Labelling* labelling, Progress* progress) {
  const Inputs in{points_in_cad, 0, 0, nullptr};
  return Run(options, projector, in, labelling, progress);
}

SegmentationSummary RunSegmentation(const SegmentationOptions& options,
                                    const CadProjector& projector, const Scan& scan_in_cad,
                                    Labelling* labelling, Progress* progress) {
  const Inputs in{scan_in_cad.points, scan_in_cad.organised() ? scan_in_cad.rows : 0,
                  scan_in_cad.organised() ? scan_in_cad.cols : 0,
                  scan_in_cad.sensor_origins.empty() ? nullptr : &scan_in_cad.sensor_origins};
  return Run(options, projector, in, labelling, progress);
}

}  // namespace cadinspect
