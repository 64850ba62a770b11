#pragma once
// Rigid transform (rotation + translation) named target_from_source: p_in_target = T * p_in_source.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cadinspect {

class RigidTransform {
 public:
  RigidTransform() = default;
  RigidTransform(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);
  RigidTransform(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation);

  static RigidTransform Identity() { return {}; }
  // From a 4x4 homogeneous matrix; the rotation block is re-orthonormalised.
  static RigidTransform FromMatrix(const Eigen::Matrix4d& m);
  // From translation (mm) and XYZ Euler angles in degrees: R = Rz * Ry * Rx.
  static RigidTransform FromTranslationEulerDeg(const Eigen::Vector3d& t, const Eigen::Vector3d& rxyz_deg);
  // From a rotation vector (axis * angle, radians) and translation.
  static RigidTransform FromRotationVector(const Eigen::Vector3d& omega, const Eigen::Vector3d& t);

  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation() const { return translation_; }
  Eigen::Quaterniond quaternion() const { return Eigen::Quaterniond(rotation_).normalized(); }
  Eigen::Matrix4d Matrix() const;

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation_ * p + translation_; }
  // Rotates a direction (no translation).
  Eigen::Vector3d Rotate(const Eigen::Vector3d& d) const { return rotation_ * d; }
  // (a * b)(p) = a(b(p)): c_from_a = c_from_b * b_from_a.
  RigidTransform operator*(const RigidTransform& other) const;
  RigidTransform Inverse() const;

  // Rotation angle of this transform in degrees, in [0, 180].
  double RotationAngleDeg() const;

 private:
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
};

// Angle in degrees of the rotation a^-1 * b and the distance between a(c) and b(c) at a point c:
// how far two poses disagree, measured where it matters (the part's centre).
struct PoseError {
  double rotation_deg = 0.0;
  double translation_mm = 0.0;
};
PoseError ComparePoses(const RigidTransform& a, const RigidTransform& b, const Eigen::Vector3d& at);

}  // namespace cadinspect
