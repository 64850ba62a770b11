#pragma once
// Orthogonal-distance (maximum-likelihood) least-squares fits of plane, sphere, cylinder and cone
// to 3D points, optionally weighted: "Numerically Controlled Machining From Three Dimensional
// Machine Vision Data" ch. 2 (docs/references.md; §2.1 plane by the scatter matrix, §2.2 cylinder
// and §2.3 sphere by Levenberg–Marquardt from an algebraic start). The weights let M-estimators
// (inspect/form_fit.h) run IRLS on top of these fits.
//
// Every fit minimises sum_i w_i d_i^2 where d_i is the signed orthogonal distance of point i to
// the surface; residuals are reported with the sign convention of each struct below.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cad/cad_model.h"

namespace cadinspect {

struct PrimitiveFitOptions {
  // Levenberg–Marquardt iteration cap.
  int max_iterations = 100;
  // Stop when the step moves every parameter by less than this, relative to the part scale
  // (the RMS distance of the points to their centroid); dimensionless.
  double step_tolerance = 1e-12;
  // Stop when the relative decrease of the weighted sum of squares is below this; dimensionless.
  double cost_tolerance = 1e-15;
  // Initial LM damping, relative to the mean diagonal of J^T W J; dimensionless.
  double initial_damping = 1e-3;
  bool Check(std::string* error) const;
};

// Fields every fit reports.
struct FitQuality {
  // How a fit ended.
  enum class Termination {
    kNotRun,
    kConverged,       // step or gradient below tolerance
    kMaxIterations,   // iteration cap reached; parameters are the best found
    kTooFewPoints,    // fewer points with positive weight than the model has parameters
    kDegenerate,      // data cannot determine the model (collinear points, zero weights, NaN)
  };
  Termination termination = Termination::kNotRun;
  std::string message;
  std::vector<double> residuals_mm;  // #P signed orthogonal distances (sign: see each fit)
  double rms_mm = 0.0;               // sqrt(sum w d^2 / sum w) (unweighted when no weights)
  int iterations = 0;                // LM iterations (0 for the closed-form plane)
  bool converged() const { return termination == Termination::kConverged; }
  bool ok() const {
    return termination == Termination::kConverged || termination == Termination::kMaxIterations;
  }
};
const char* ToString(FitQuality::Termination termination);  // "not_run", "converged", ...
bool FromString(const std::string& text, FitQuality::Termination* termination);

// Plane through `point` with unit `normal`; residual = (p - point) . normal.
struct PlaneFit : FitQuality {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // weighted centroid, mm
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// Sphere; residual = |p - centre| - radius (positive outside).
struct SphereFit : FitQuality {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mm
  double radius_mm = 0.0;
};

// Infinite cylinder; residual = distance to axis - radius (positive outside).
struct CylinderFit : FitQuality {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // point on the axis nearest the centroid, mm
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit; sign arbitrary unless hinted
  double radius_mm = 0.0;
};

// Infinite cone: at signed height h = (p - point) . axis its radius is radius_mm + h tan(half
// angle). residual = (rho - radius_mm - h tan) cos = signed orthogonal distance (positive
// outside). axis points towards the opening (half_angle_rad in [0, pi/2)); the apex lies at
// point - radius_mm / tan(half_angle) * axis. This form stays regular as the angle tends to 0.
struct ConeFit : FitQuality {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // point on the axis nearest the centroid, mm
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, towards the wide end
  double radius_mm = 0.0;                           // radius at `point`
  double half_angle_rad = 0.0;
  Eigen::Vector3d Apex() const;                     // infinite for a zero angle
};

// Least-squares plane by the weighted scatter matrix (thesis eq. 2.8–2.10): exact ODR optimum.
// weights: #P non-negative, or nullptr for all ones. normal_hint (optional) orients the normal
// so that normal . hint >= 0; otherwise its sign is arbitrary (deterministic).
PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points,
                  const std::vector<double>* weights = nullptr,
                  const Eigen::Vector3d* normal_hint = nullptr);

// Sphere by LM from the algebraic (Kåsa) start |p|^2 = 2 c.p + k; start (optional) replaces it.
SphereFit FitSphere(const std::vector<Eigen::Vector3d>& points,
                    const std::vector<double>* weights = nullptr,
                    const PrimitiveFitOptions& options = {}, const SphereFit* start = nullptr);

// Cylinder by LM in a moving local frame (axis = z), from algebraic circle fits of the points
// projected along candidate axes: axis_hint when given, else the three principal directions
// of the points (the best converged result is returned). With start, only that start is used.
// The axis sign follows axis_hint when given.
CylinderFit FitCylinder(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<double>* weights = nullptr,
                        const Eigen::Vector3d* axis_hint = nullptr,
                        const PrimitiveFitOptions& options = {}, const CylinderFit* start = nullptr);

// Cone by LM: start from a cylinder fit along each candidate axis (as FitCylinder) and a line
// fit radius = r0 + h tan(angle); start (optional) replaces the search.
ConeFit FitCone(const std::vector<Eigen::Vector3d>& points,
                const std::vector<double>* weights = nullptr,
                const Eigen::Vector3d* axis_hint = nullptr,
                const PrimitiveFitOptions& options = {}, const ConeFit* start = nullptr);

// Axis of a cylinder or cone from surface normals (#N unit vectors): the eigenvector of the
// smallest eigenvalue of sum n n^T (normals of a cylinder are all perpendicular to its axis).
Eigen::Vector3d AxisFromNormals(const std::vector<Eigen::Vector3d>& normals);

// The fitted shapes as the CAD's nominal Primitive (cone in apex form, see cad_model.h).
Primitive ToPrimitive(const PlaneFit& fit);
Primitive ToPrimitive(const SphereFit& fit);
Primitive ToPrimitive(const CylinderFit& fit);
Primitive ToPrimitive(const ConeFit& fit);

}  // namespace cadinspect
