#pragma once
/// \file transform.hpp
/// Homogeneous transforms (seed, "Homogeneous Transform"):
///
///   [^A P; 1] = ^A_B T [^B P; 1],   ^A_B T = [ ^A_B R  ^A P_BORG ; 0 0 0 1 ]
///
/// A transform is a 4x4 matrix; composition is the matrix product
/// ^A_C T = ^A_B T ^B_C T. Translations in metres, angles in radians.

#include <Eigen/Core>

#include "core/rotation.hpp"

namespace rrr {

using Transform = Eigen::Matrix4d;

/// Builds [R p; 0 1] from a rotation R and a translation p (m).
inline Transform homogeneous(const Matrix3& R, const Vector3& p) noexcept {
  Transform T = Transform::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

/// The cheap inverse of a rigid transform: [R p]^-1 = [R^T, -R^T p].
inline Transform inverse_transform(const Transform& T) noexcept {
  const Matrix3 Rt = T.topLeftCorner<3, 3>().transpose();
  return homogeneous(Rt, -Rt * T.topRightCorner<3, 1>());
}

/// Rotation part of a transform.
inline Matrix3 rotation_of(const Transform& T) noexcept { return T.topLeftCorner<3, 3>(); }
/// Translation part of a transform (m).
inline Vector3 translation_of(const Transform& T) noexcept { return T.topRightCorner<3, 1>(); }

// The four elementary factors of a DH link, as homogeneous transforms
// (the seed's R_X, D_X, R_Z, D_Z).

/// R_X(alpha): rotation about x by alpha (rad).
inline Transform screw_rx(double alpha) noexcept { return homogeneous(Rx(alpha), Vector3::Zero()); }
/// R_Z(theta): rotation about z by theta (rad).
inline Transform screw_rz(double theta) noexcept { return homogeneous(Rz(theta), Vector3::Zero()); }
/// D_X(a): translation along x by a (m).
inline Transform screw_dx(double a) noexcept { return homogeneous(Matrix3::Identity(), Vector3(a, 0, 0)); }
/// D_Z(d): translation along z by d (m).
inline Transform screw_dz(double d) noexcept { return homogeneous(Matrix3::Identity(), Vector3(0, 0, d)); }

}  // namespace rrr
