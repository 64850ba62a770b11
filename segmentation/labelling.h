#pragma once
// Segmentation ("Visual system for fast and automated inspection of 3D parts" §5, Fig. 2,
// docs/references.md; "the paper" below): label every registered scan point with the CAD face it
// belongs to, by distance to the exact NURBS faces and agreement of the normal, Gaussian and mean
// curvature of a local second-order fit with those of the surface at the foot point.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "acquisition/scan.h"
#include "cad/projection.h"
#include "common/progress.h"
#include "segmentation/local_surface.h"

namespace cadinspect {

// Why a point got (or did not get) a face label.
enum class LabelReason {
  kLabelled,   // the nearest agreeing face was unique
  kOutlier,    // no face within outlier_distance_mm, an invalid (NaN) grid cell, or a point
               // standing off the local surface of its own neighbourhood (spike)
  kAmbiguous,  // two faces qualify and their distances differ by less than ambiguity_margin_mm
  kDisagrees,  // faces are near but none agrees in normal angle / K / H (or the local fit
               // is unreliable)
};
const char* ToString(LabelReason reason);  // "LABELLED", "OUTLIER", "AMBIGUOUS", "DISAGREES"
bool FromString(const std::string& text, LabelReason* reason);

struct SegmentationOptions {
  // --- neighbourhood of the local fit (paper §5.2) ---
  // k nearest neighbours (the point itself included) on unorganised clouds. A quadric has 6
  // coefficients: with 20 irregular neighbours 1.3 % of its normals at sigma 0.025 mm are off
  // by > 5 deg and its H noise is ~0.1/mm; 30 neighbours give 0.04 % and ~0.06/mm. Both stay
  // far inside max_angle_deg (25 deg) and the curvature tolerances (widened to 4 standard
  // errors of the point's own estimate), and a smaller neighbourhood straddles fewer face
  // edges: 20 labels more of the demo scan's edge and narrow-wall points correctly (98.7 %
  // vs 98.0 % of surface points, mislabels 0.20 % vs 0.27 %) at two thirds of the cost.
  int neighbours = 20;
  // > 0: use all points within this radius, mm (at most max_neighbours, nearest first)
  // instead of k nearest; 0: k nearest.
  double neighbourhood_radius_mm = 0.0;
  // Cap on the radius neighbourhood size, points.
  int max_neighbours = 64;
  // N of the N x N window on organised (grid) scans, odd, cells.
  int grid_window = 5;
  // Organised scans: a window cell farther from the centre (per grid ring) than this many
  // times the window's median spacing lies across a depth jump and is left out.
  double grid_jump_factor = 3.0;
  // A neighbourhood that is degenerate (collinear: one scan line), too thin for a quadric, or
  // fitted far better than the sensor noise allows (the points of one laser profile lie
  // exactly in its sheet) is retried with twice as many neighbours, up to max_neighbours.
  bool grow_degenerate_neighbourhoods = true;
  // The fit itself: minimum neighbours, sensor noise, robust inlier band.
  LocalFitOptions local_fit;

  // --- labelling rule (paper §5.2) ---
  // Beyond this unsigned distance to every face the point is an OUTLIER, mm. Must exceed the
  // largest real deviation that inspection must see (0.3 mm defects) plus registration error
  // (~0.05 mm) and noise (4 sigma = 0.1 mm at the 0.025 mm sensor): 1 mm leaves a 2x margin.
  double outlier_distance_mm = 1.0;
  // alpha_tol: largest angle between the estimated and the surface normal, degrees. The noise
  // tilts a 20-point fit by < 2 deg at 0.5 mm spacing; a 0.3 mm raised-cosine bump
  // (acquisition/defect_spec.h) of radius R tilts the surface by atan(0.3 pi / 2R): 5.4 deg at
  // R = 5 mm, 15 deg at R = 1.8 mm; a neighbourhood straddling a 90 deg edge is off by ~45 deg.
  double max_angle_deg = 25.0;
  // K_tol: |K_point - K_surface|, 1/mm^2. Noise on K of a 20-point fit at 0.5 mm spacing is
  // ~0.002/mm^2; a 0.3 mm bump of radius R has K = (0.3 pi^2 / 2R^2)^2 at its top: 0.0035 at
  // R = 5 mm, 0.022 at R = 3.2 mm.
  double gaussian_curvature_tolerance_per_mm2 = 0.03;
  // H_tol: |H_point - H_surface| (both w.r.t. the outward normal), 1/mm. Noise on H of a
  // 20-point fit at 0.5 mm spacing is ~0.02/mm; a 0.3 mm bump of radius R has H = 0.3 pi^2 /
  // 2R^2 at its top: 0.059 at R = 5 mm, 0.145 at R = 3.2 mm. So 0.3 mm bumps down to R = 3.2 mm
  // keep their label; sharper defects end DISAGREES with nearest_face_id set.
  double mean_curvature_tolerance_per_mm = 0.15;
  // The curvature tolerances are widened to this many standard errors of the point's own
  // K/H estimate (from the fit's covariance) on sparse or noisy neighbourhoods; 0: off.
  double curvature_tolerance_sigmas = 4.0;
  // Two qualifying faces whose unsigned distances differ by less than this make the point
  // AMBIGUOUS (near an edge), mm. 3 sigma of the sensor noise.
  double ambiguity_margin_mm = 0.075;
  // A face whose foot point is clamped to its trimming boundary with p lying beyond it (the
  // tangential part of p - foot) by more than this does not qualify, mm: a point is labelled
  // only with a face it lies over. 4 sigma of the sensor noise (noise along an inclined ray
  // moves a point sideways by sigma tan(incidence)).
  double max_tangential_offset_mm = 0.1;
  // A point standing off the local surface fitted to its neighbourhood by more than this is a
  // spike (OUTLIER), mm. 6 sigma of the 0.025 mm sensor noise; a smooth 0.3 mm bump is part of
  // the local surface and does not trigger it.
  double max_point_residual_mm = 0.15;
  // Distance-only labelling: when a reliable local fit agrees with no candidate (a
  // neighbourhood straddling a face edge or a narrow cylinder wall, profiles 1.5 mm apart,
  // tilts the quadric's normal and bends its curvature), the point still takes its nearest
  // face if that face lies within this many sensor sigmas
  // (local_fit.sensor_sigma_mm) of it, the point lies over it (max_tangential_offset_mm), it
  // faces the sensor (when origins are known), and no other such face lies within
  // ambiguity_margin_mm of that distance. 4 sigma = 0.1 mm at the 0.025 mm sensor keeps
  // 99.99 % of a face's own noisy points, while a 0.3 mm defect (12 sigma) still has to pass
  // the normal/curvature rule. Unreliable fits (no surface at the sensor's noise: duplicates,
  // one scan line, scattered outliers) are never labelled this way. 0: off.
  double distance_only_sigmas = 4.0;
  // When sensor origins are known, a face whose outward normal points away from the sensor
  // cannot have been seen: the estimated normal is oriented towards the sensor and the angle
  // is signed. Without sensor origins it is oriented to agree with each candidate's normal.
  bool use_sensor_direction = true;

  // --- refusing a pose that does not fit ---
  // Median unsigned distance (points with no face within outlier_distance_mm count as
  // infinitely far) above which segmentation refuses and points at registration, mm.
  // Registered scans have medians of ~0.7 sigma (0.02 mm).
  double max_median_distance_mm = 0.5;

  // Newton projection onto the exact faces (the candidates of every point).
  ProjectionOptions projection;

  // --- summary ---
  // Coverage cell: a piece of face area counts as covered when a point labelled with that
  // face lies within this distance of it, mm.
  double coverage_cell_mm = 2.0;

  bool Check(std::string* error) const;
};

// One point's result: the paper's "Rap Geom Locale" record. Curvatures are w.r.t. the
// outward normal of the face (cad/nurbs_surface.h convention: a convex sphere has H = -1/R).
struct PointLabel {
  int face_id = 0;  // 1-based CAD face id; 0 unless reason == kLabelled
  LabelReason reason = LabelReason::kOutlier;
  // The face the fields below refer to: the label, or for an unlabelled point the nearest
  // face within outlier_distance_mm (0: none, the fields below are NaN).
  int nearest_face_id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d foot = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double signed_distance_mm = std::numeric_limits<double>::quiet_NaN();  // + outside material
  double angle_deg = std::numeric_limits<double>::quiet_NaN();  // estimated vs surface normal
  Eigen::Vector3d point_normal = Eigen::Vector3d::Zero();    // estimated unit normal (0: none)
  Eigen::Vector3d surface_normal = Eigen::Vector3d::Zero();  // outward unit normal at foot
  double point_gaussian_curvature = std::numeric_limits<double>::quiet_NaN();    // 1/mm^2
  double point_mean_curvature = std::numeric_limits<double>::quiet_NaN();        // 1/mm
  double surface_gaussian_curvature = std::numeric_limits<double>::quiet_NaN();  // 1/mm^2
  double surface_mean_curvature = std::numeric_limits<double>::quiet_NaN();      // 1/mm
  double fit_rms_mm = std::numeric_limits<double>::quiet_NaN();  // residual of the local fit
  double point_residual_mm = std::numeric_limits<double>::quiet_NaN();  // point off its fit
  int neighbours_used = 0;
  LocalFitStatus fit_status = LocalFitStatus::kDegenerate;  // kOk: a reliable local fit
  // Labelled by distance alone (SegmentationOptions::distance_only_sigmas): the (reliable)
  // local fit agreed with no face, so angle/K/H were not verified.
  bool by_distance_only = false;
  bool fit_reliable() const { return fit_status == LocalFitStatus::kOk; }
};

struct Labelling {
  std::vector<PointLabel> labels;  // #P, in input order (grid cells included)
};

struct FaceSegmentationStats {
  int face_id = 0;
  int points = 0;             // labelled with this face
  int nearest_unlabelled = 0; // unlabelled points whose nearest face is this one
  double area_mm2 = 0.0;      // tessellation area of the face
  double coverage = 0.0;      // fraction of area_mm2 within coverage_cell_mm of its points
};

struct SegmentationSummary {
  enum class Termination {
    kNotRun,
    kSuccess,
    kInvalidOptions,   // options or inputs failed their checks (message says which)
    kPoseMismatch,     // refused: median distance >> tolerance, the registration is wrong
    kCancelled,
  };
  Termination termination = Termination::kNotRun;
  std::string message;

  int points = 0;
  int invalid_points = 0;         // NaN grid cells (reason kOutlier)
  int labelled = 0;
  int labelled_by_distance_only = 0;  // of labelled: the fit did not verify (see PointLabel)
  int outliers = 0;
  int spikes = 0;                 // of outliers: standing off their neighbourhood's surface
  int ambiguous = 0;
  int disagrees = 0;
  int unreliable_fits = 0;        // neighbourhoods too small or degenerate
  double median_distance_mm = std::numeric_limits<double>::quiet_NaN();
  std::vector<FaceSegmentationStats> faces;  // one per CAD face, faces[i].face_id == i + 1
  bool organised = false;         // an N x N window was used

  double index_seconds = 0.0;      // k-d tree build (unorganised scans)
  double labelling_seconds = 0.0;  // the per-point loop: neighbourhood, local fit, candidate
                                   // faces, exact projection, rule
  double coverage_seconds = 0.0;
  double total_seconds = 0.0;

  bool ok() const { return termination == Termination::kSuccess; }
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // multi-line, with the per-face table
};
const char* ToString(SegmentationSummary::Termination termination);
bool FromString(const std::string& text, SegmentationSummary::Termination* termination);

// Labels an unorganised cloud already in the CAD frame (#P points, mm). On kSuccess
// labelling->labels has #P entries; otherwise it is emptied. The projector's model must
// hold exact faces where it can (faces without a surface are labelled from the tessellation).
SegmentationSummary RunSegmentation(const SegmentationOptions& options,
                                    const CadProjector& projector,
                                    const std::vector<Eigen::Vector3d>& points_in_cad,
                                    Labelling* labelling, Progress* progress = nullptr);

// Same for a Scan already transformed into the CAD frame: an organised scan uses the N x N
// window (NaN cells become kOutlier), and sensor_origins (in the CAD frame) orient normals.
SegmentationSummary RunSegmentation(const SegmentationOptions& options,
                                    const CadProjector& projector, const Scan& scan_in_cad,
                                    Labelling* labelling, Progress* progress = nullptr);

}  // namespace cadinspect
