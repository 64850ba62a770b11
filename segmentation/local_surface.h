#pragma once
// Local surface estimate at a scan point ("Visual system for fast and automated inspection of 3D
// parts" §5.2, after Boulanger; docs/references.md): the parametric second-order polynomial
// eta(u, v) = sum a_ij u^i v^j (i + j <= 2) fitted by least squares to the point's neighbourhood
// in a local frame, and the normal, Gaussian and mean curvature derived from its derivatives.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace cadinspect {

struct LocalFitOptions {
  // Fewer neighbours (after robust rejection) than this: the estimate is unreliable, points.
  int min_neighbours = 8;
  // 1-sigma noise of the sensor along the surface normal, mm (0.025 mm: the laser range finder of
  // "Visual system for fast and automated inspection of 3D parts", "about 25 micrometers at best",
  // the simulator's default). Sets the inlier band of the robust fit together with the
  // neighbourhood's own residual scale.
  double sensor_sigma_mm = 0.025;
  // Neighbours farther from the fit than this many sigma (sigma = max(sensor_sigma_mm,
  // 1.4826 MAD of the residuals)) are rejected and the fit repeated (spikes, a neighbour face
  // across an edge). 3.5 sigma keeps 99.95 % of Gaussian noise.
  double inlier_sigmas = 3.5;
  // A fit keeping fewer than this fraction of the neighbourhood is unreliable: among
  // scattered outliers some small subset always fits a quadric (6 coefficients) closely. A
  // point near an edge keeps the majority side (> 50 %) of a neighbourhood centred on it.
  double min_inlier_fraction = 0.5;
  // A fit whose inlier RMS exceeds this many sensor sigmas does not describe a surface at the
  // sensor's noise (a neighbourhood of scattered outliers, a crumpled multipath patch): it is
  // unreliable. 3 sigma leaves room for a real noise 2-3x the configured one.
  double max_rms_sigmas = 3.0;
  bool Check(std::string* error) const;
};

// Why an estimate is (un)reliable.
enum class LocalFitStatus {
  kOk,
  kTooFewNeighbours,  // fewer than min_neighbours inliers, or below min_inlier_fraction
  kDegenerate,        // coincident or collinear points: no plane, normal is zero
  kPlaneOnly,         // the quadric was ill-conditioned (e.g. two scan lines): normal only
  kRough,             // inlier RMS above max_rms_sigmas: not a surface at the sensor's noise
};
const char* ToString(LocalFitStatus status);  // "ok", "too_few_neighbours", ...
bool FromString(const std::string& text, LocalFitStatus* status);

struct LocalSurfaceEstimate {
  LocalFitStatus status = LocalFitStatus::kDegenerate;
  // Unit normal of the fit at the point (eta_u x eta_v normalised); its sign is arbitrary
  // (callers orient it). Zero, never NaN, when status == kDegenerate.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  // K (1/mm^2) and H (1/mm) of the fit at the point, w.r.t. normal (cad/nurbs_surface.h
  // convention: a sphere whose normal points away from its centre has H = -1/R).
  double gaussian_curvature = 0.0;
  double mean_curvature = 0.0;
  // Standard errors of K and H from the least-squares covariance (inf when not estimated).
  double gaussian_curvature_sigma = std::numeric_limits<double>::infinity();
  double mean_curvature_sigma = std::numeric_limits<double>::infinity();
  // RMS residual of the inlier neighbours from the fit, mm.
  double fit_rms_mm = std::numeric_limits<double>::quiet_NaN();
  // Signed offset of the point itself from the fitted surface along normal, mm: large for a
  // spike standing off an otherwise consistent neighbourhood.
  double point_residual_mm = std::numeric_limits<double>::quiet_NaN();
  int neighbours_used = 0;  // inliers of the final fit
  // The inliers fit far better than the sensor's noise allows (chi-square lower tail): noise-
  // free data, or the points of one laser profile, which lie exactly in the laser sheet - a
  // plane that is not the surface. Callers widen such a neighbourhood when they can.
  bool below_noise = false;
  bool reliable() const { return status == LocalFitStatus::kOk; }
};

// Fits eta to neighbours (#N points, mm; may include p itself) around the scan point p and
// evaluates it at p's parameters with the paper's formulas: n = eta_u x eta_v / D,
// K = ([eta_uu eta_u eta_v][eta_vv eta_u eta_v] - [eta_uv eta_u eta_v]^2) / D^4 and H from the
// fundamental forms, D = |eta_u x eta_v| (through cad/nurbs_surface.h ComputeDifferential, the
// evaluator of the CAD faces, so point and surface compare like for like; the paper prints the
// dot products of H as (r_u . r_v) where G, E belong). Robust: when some neighbours lie outside
// the inlier band, planes through p spanned by pairs of near neighbours are scored by their
// support and the quadric is refitted on the best one's inliers, so that a point near an edge
// gets the normal of its own side. Never returns NaN.
LocalSurfaceEstimate FitLocalSurface(const Eigen::Vector3d& p,
                                     const std::vector<Eigen::Vector3d>& neighbours,
                                     const LocalFitOptions& options);

}  // namespace cadinspect
