#pragma once
// Robust form fits of plane, cylinder, sphere and cone faces ("Numerically Controlled Machining
// From Three Dimensional Machine Vision Data" §2.4, docs/references.md): orthogonal-distance least
// squares (cad/primitive_fit.h, Levenberg–Marquardt), then IRLS with Huber's M-estimator and a
// redescending Tukey biweight; form error = peak-to-valley of the robust fit's residuals over its
// inliers; minimum-zone (Chebyshev) flatness for planes; fitted parameters compared with the CAD's
// nominal Primitive.
//
// Breakdown points: least squares 1/n (one gross point moves it arbitrarily, thesis eq. 2.27);
// M-estimators of location with a fixed scale bound the influence of each point (Huber:
// psi bounded by k sigma; Tukey: psi = 0 beyond c sigma, outliers get zero weight) but their
// breakdown point in regression is still 1/(p + 1) in the worst case of leverage points (p
// parameters). Started from a fit that is already inside the bulk (the CAD nominal after a
// registration whose LMedS stage has 50 % breakdown, or a least-squares start whose outliers
// are a minority of moderate distance) and with the scale from the MAD (breakdown 50 %), the
// redescending Tukey fit rejects any fraction of gross outliers below 50 % that lie beyond c
// sigma. Tests check 30 % gross outliers move the fit by less than 3 sigma / sqrt(n).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "cad/primitive_fit.h"

namespace cadinspect {

enum class RobustLoss {
  kLeastSquares,  // weight 1
  kHuber,         // weight min(1, k / |r / s|)
  kTukey,         // weight (1 - (r / (c s))^2)^2 for |r| < c s, else 0
};
const char* ToString(RobustLoss loss);  // "least_squares", "huber", "tukey"
bool FromString(const std::string& text, RobustLoss* loss);
// IRLS weight of residual r at scale s.
double RobustWeight(RobustLoss loss, double r, double s, double tuning);

struct FormFitOptions {
  // Huber tuning constant k, in units of the robust scale: 1.345 gives 95 % efficiency at the
  // normal distribution.
  double huber_k = 1.345;
  // Tukey biweight tuning constant c, in units of the robust scale: 4.685 gives 95 % efficiency.
  double tukey_c = 4.685;
  // IRLS rounds per loss.
  int max_irls_iterations = 20;
  // IRLS stops when the weighted RMS changes by less than this fraction: 1e-6 of the noise
  // level leaves the parameters settled far below their own standard errors.
  double irls_tolerance = 1e-6;
  // Inliers of the robust fit: |residual| <= inlier_sigmas * robust scale (and weight > 0).
  double inlier_sigmas = 4.685;
  // Lower bound of the robust scale, mm: keeps noise-free data from dividing by zero.
  double min_scale_mm = 1e-9;
  // Compute minimum-zone (Chebyshev) flatness for planes.
  bool minimum_zone = true;
  PrimitiveFitOptions lm;
  bool Check(std::string* error) const;
};

struct FormFitResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  bool fitted = false;                  // false: type not fitted or fit failed (message)
  std::string message;
  SurfaceType type = SurfaceType::kOther;  // plane, cylinder, sphere or cone
  RobustLoss loss = RobustLoss::kTukey;    // the fit whose parameters are reported
  int points = 0;                        // points given
  int inliers = 0;                       // of the robust fit
  double robust_scale_mm = kNaN;         // 1.4826 MAD of the least-squares residuals
  double least_squares_rms_mm = kNaN;
  double rms_mm = kNaN;                  // of the robust fit's inliers
  // Peak-to-valley of the robust fit's residuals over its inliers, mm: the form error
  // (flatness / cylindricity / sphericity / cone form).
  double form_error_mm = kNaN;
  double min_residual_mm = kNaN, max_residual_mm = kNaN;
  // Minimum-zone width (planes: two parallel planes of minimum separation holding every
  // inlier), mm; NaN when not computed. Never more than form_error_mm.
  double minimum_zone_mm = kNaN;
  // Fitted parameters, mm / unit vectors: plane point + normal (outward, as the CAD face);
  // cylinder/cone point on axis + axis; sphere centre; radius (cone: at `point`).
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius_mm = kNaN;
  double half_angle_rad = kNaN;
  // Against the nominal Primitive (NaN when the face has none).
  bool has_nominal = false;
  double axis_angle_deg = kNaN;        // angle between fitted and nominal normal/axis
  double position_mm = kNaN;           // plane: offset of the fitted plane along the nominal
                                       // normal at the centroid (+ outward); axis: distance
                                       // of the fitted axis from the nominal axis at the
                                       // centroid; sphere: centre distance
  double nominal_radius_mm = kNaN;     // cylinder/sphere radius; cone: radius at `point`
  double radius_deviation_mm = kNaN;   // fitted - nominal
  double half_angle_deviation_deg = kNaN;
  // Radius deviation in material terms: + = excess material (shaft too big, hole too small).
  double size_excess_mm = kNaN;
  // +1 when the face's outward normal points away from the axis / centre (a shaft, a ball)
  // or along the primitive's axis (a plane); -1 for a hole or a reversed plane.
  double outward_sign = 1.0;
  std::vector<double> residuals_mm;    // #points, of the robust fit
  std::vector<uint8_t> inlier;         // #points
};

// True for the surface types FitForm handles.
bool IsFormFittable(SurfaceType type);

// Fits face's primitive type to points_in_cad (#P, mm). nominal: the face's Primitive or
// nullptr; outward_sign: +1 when the face's outward normal is the primitive's natural one
// (plane: primitive axis; cylinder/sphere/cone: away from the axis/centre), -1 otherwise.
FormFitResult FitForm(SurfaceType type, const std::vector<Eigen::Vector3d>& points_in_cad,
                      const Primitive* nominal, double outward_sign, const FormFitOptions& options);

// Minimum-zone flatness of points (#P): the smallest distance between two parallel planes
// holding them all, by iterative Chebyshev refinement of the normal starting at start_normal.
double MinimumZoneFlatness(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& start_normal);

}  // namespace cadinspect
