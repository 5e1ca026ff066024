#pragma once
/// \file rotation.hpp
/// Elementary rotations about the frame axes (seed, "Rotation Matrices").
///
/// Each returns the 3x3 rotation matrix R such that, for a vector expressed in
/// the rotated frame B, its components in the original frame A are
/// ^A v = R ^B v. Angles in radians.

#include <Eigen/Core>
#include <cmath>

namespace rrr {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

/// R_x(theta) = [1 0 0; 0 c -s; 0 s c]. theta in rad.
inline Matrix3 Rx(double theta) noexcept {
  const double c = std::cos(theta), s = std::sin(theta);
  Matrix3 R;
  R << 1, 0, 0,
       0, c, -s,
       0, s, c;
  return R;
}

/// R_y(theta) = [c 0 s; 0 1 0; -s 0 c]. theta in rad.
inline Matrix3 Ry(double theta) noexcept {
  const double c = std::cos(theta), s = std::sin(theta);
  Matrix3 R;
  R << c, 0, s,
       0, 1, 0,
       -s, 0, c;
  return R;
}

/// R_z(theta) = [c -s 0; s c 0; 0 0 1]. theta in rad.
inline Matrix3 Rz(double theta) noexcept {
  const double c = std::cos(theta), s = std::sin(theta);
  Matrix3 R;
  R << c, -s, 0,
       s, c, 0,
       0, 0, 1;
  return R;
}

}  // namespace rrr
