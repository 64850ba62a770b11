#pragma once
// Exact NURBS surface with our own evaluator (Cox–de Boor with derivatives, Piegl & Tiller
// A2.3/A3.6/A4.4): point, first and second partial derivatives, normal, K and H ("Visual system for
// fast and automated inspection of 3D parts" §5.2; docs/references.md).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cadinspect {

// Position and partial derivatives of s(u, v) at one parameter, mm (per unit parameter).
struct SurfaceDerivatives {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d su = Eigen::Vector3d::Zero();
  Eigen::Vector3d sv = Eigen::Vector3d::Zero();
  Eigen::Vector3d suu = Eigen::Vector3d::Zero();
  Eigen::Vector3d suv = Eigen::Vector3d::Zero();
  Eigen::Vector3d svv = Eigen::Vector3d::Zero();
};

// Unit normal n = su x sv / |su x sv| and curvatures with respect to that n:
// K = (LN - M^2) / (EG - F^2), H = (EN - 2FM + GL) / (2 (EG - F^2)), with L = suu.n, M = suv.n,
// N = svv.n. For a sphere of radius R whose n points away from the centre: K = 1/R^2, H = -1/R.
struct SurfaceDifferential {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double gaussian_curvature = 0.0;  // 1/mm^2
  double mean_curvature = 0.0;      // 1/mm
  bool regular = true;              // false where su x sv vanishes (pole, degenerate edge)
};
SurfaceDifferential ComputeDifferential(const SurfaceDerivatives& d);

class NurbsSurface {
 public:
  NurbsSurface() = default;
  // control_points / weights are num_u x num_v, index i * num_v + j (i along u).
  // Knot vectors are clamped or unclamped, non-periodic, with num + degree + 1 entries.
  NurbsSurface(int degree_u, int degree_v, std::vector<double> knots_u, std::vector<double> knots_v,
               int num_u, int num_v, std::vector<Eigen::Vector3d> control_points,
               std::vector<double> weights);

  // Structural validity (sizes, non-decreasing knots, positive weights); message names the field.
  bool Check(std::string* error) const;

  int degree_u() const { return degree_u_; }
  int degree_v() const { return degree_v_; }
  int num_u() const { return num_u_; }
  int num_v() const { return num_v_; }
  const std::vector<double>& knots_u() const { return knots_u_; }
  const std::vector<double>& knots_v() const { return knots_v_; }
  const std::vector<Eigen::Vector3d>& control_points() const { return control_points_; }
  const std::vector<double>& weights() const { return weights_; }
  bool rational() const { return rational_; }

  // Parametric domain [u_min, u_max] x [v_min, v_max].
  double u_min() const { return knots_u_[degree_u_]; }
  double u_max() const { return knots_u_[num_u_]; }
  double v_min() const { return knots_v_[degree_v_]; }
  double v_max() const { return knots_v_[num_v_]; }

  // Point only.
  Eigen::Vector3d Evaluate(double u, double v) const;
  // Point and derivatives up to `order` (0, 1 or 2); (u, v) is clamped to the domain. A
  // surface that failed Check() at construction evaluates to zeros. No heap allocation for
  // degrees <= 9.
  SurfaceDerivatives Derivatives(double u, double v, int order = 2) const;

 private:
  int degree_u_ = 0, degree_v_ = 0, num_u_ = 0, num_v_ = 0;
  std::vector<double> knots_u_, knots_v_;
  std::vector<Eigen::Vector3d> control_points_;
  std::vector<double> weights_;
  std::vector<Eigen::Vector4d> homogeneous_;  // (w x, w y, w z, w)
  bool rational_ = false;
  bool valid_ = false;                // Check() passed at construction
  int last_span_u_ = 0, last_span_v_ = 0;  // last non-empty knot span (for u = u_max)
};

}  // namespace cadinspect
