#include "common/rigid_transform.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "common/units.h"

namespace cadinspect {

RigidTransform::RigidTransform(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
    : rotation_(rotation), translation_(translation) {}

RigidTransform::RigidTransform(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
    : rotation_(rotation.normalized().toRotationMatrix()), translation_(translation) {}

RigidTransform RigidTransform::FromMatrix(const Eigen::Matrix4d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.topLeftCorner<3, 3>(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1.0;
    r = u * svd.matrixV().transpose();
  }
  return {r, m.topRightCorner<3, 1>()};
}

RigidTransform RigidTransform::FromTranslationEulerDeg(const Eigen::Vector3d& t,
                                                       const Eigen::Vector3d& rxyz_deg) {
  const Eigen::Vector3d r = rxyz_deg * (M_PI / 180.0);
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  return {rot, t};
}

RigidTransform RigidTransform::FromRotationVector(const Eigen::Vector3d& omega, const Eigen::Vector3d& t) {
  const double angle = omega.norm();
  if (angle < 1e-300) return {Eigen::Matrix3d::Identity(), t};
  return {Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix(), t};
}

Eigen::Matrix4d RigidTransform::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation_;
  m.topRightCorner<3, 1>() = translation_;
  return m;
}

RigidTransform RigidTransform::operator*(const RigidTransform& other) const {
  return {rotation_ * other.rotation_, rotation_ * other.translation_ + translation_};
}

RigidTransform RigidTransform::Inverse() const {
  const Eigen::Matrix3d rt = rotation_.transpose();
  return {rt, -(rt * translation_)};
}

double RigidTransform::RotationAngleDeg() const {
  // atan2 form is accurate for small angles, unlike acos((trace - 1) / 2).
  const Eigen::Matrix3d& r = rotation_;
  const Eigen::Vector3d axis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return DegFromRad(std::atan2(0.5 * axis.norm(), 0.5 * (r.trace() - 1.0)));
}

PoseError ComparePoses(const RigidTransform& a, const RigidTransform& b, const Eigen::Vector3d& at) {
  PoseError e;
  e.rotation_deg = (a.Inverse() * b).RotationAngleDeg();
  e.translation_mm = (a * at - b * at).norm();
  return e;
}

}  // namespace cadinspect
