#pragma once
/// \file chain_model.hpp
/// The constant description of a serial chain of N revolute joints for rigid-
/// body dynamics (Pinocchio's Model/Data split: this is the Model; the
/// workspaces the algorithms fill are in ChainData).
///
/// Kinematics: each joint is a fixed placement followed by a rotation about
/// its own z axis,
///   ^{i-1}_i T = X_i Rz(q_i),   X_i = (E_i, p_i) constant,
/// which is how a URDF joint reads once its axis is turned onto z
/// (an origin, then a rotation about an axis). Craig's modified DH is the
/// special case (placement_from_modified_dh):
///   Rx(alpha_{i-1}) Dx(a_{i-1}) Rz(theta_i) Dz(d_i) = [Rx(alpha_{i-1}) Dx(a_{i-1}) Dz(d_i) Rz(offset_i)] Rz(q_i),
/// since Dz and Rz commute. Link i is the body carried by frame {i}; its
/// parameters are given in frame {i}:
///   m          mass, kg
///   r          centre of mass, m
///   I          inertia tensor about the centre of mass, kg m^2
///   Jm, G      motor inertia (kg m^2) and gear ratio (motor turns per joint
///              turn, sign as tabulated): G^2 Jm is added to M_ii, as Corke's
///              Robotics Toolbox does
///   B          viscous friction at the joint, N m s/rad
/// The convention of the algorithms is
///   tau = M(q) qdd + c(q, qd) + g(q) + B qd,
/// with gravity `gravity` (m/s^2, in frame {0}): g(q) is the torque that
/// holds the arm still.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "core/dh_chain.hpp"

namespace rrr {

/// X_i: where joint i's frame sits in frame {i-1} at q_i = 0.
struct JointPlacement {
  Matrix3 E = Matrix3::Identity();  ///< ^{i-1}_i R at q_i = 0 (orthonormal)
  Vector3 p = Vector3::Zero();      ///< ^{i-1}p_i, origin of frame {i} in frame {i-1}, m
};

/// A modified-DH row (alpha_{i-1}, a_{i-1}, d_i, offset_i; revolute) as a placement:
///   E = Rx(alpha) Rz(offset),  p = Rx(alpha) (a, 0, d) = (a, -sin(alpha) d, cos(alpha) d).
inline JointPlacement placement_from_modified_dh(const DhLink& link) noexcept {
  const double ca = std::cos(link.alpha), sa = std::sin(link.alpha);
  const double co = std::cos(link.offset), so = std::sin(link.offset);
  JointPlacement x;
  // Rx(alpha) Rz(offset) = [co, -so, 0; ca so, ca co, -sa; sa so, sa co, ca]
  x.E << co, -so, 0.0, ca * so, ca * co, -sa, sa * so, sa * co, ca;
  x.p << link.a, -sa * link.d, ca * link.d;
  return x;
}

struct DhLinkInertia {
  double m = 0.0;                              ///< mass, kg
  Vector3 r = Vector3::Zero();                 ///< centre of mass in frame {i}, m
  Matrix3 I = Matrix3::Zero();                 ///< inertia about the centre of mass, frame {i} axes, kg m^2
  double Jm = 0.0;                             ///< motor inertia, kg m^2
  double G = 1.0;                              ///< gear ratio
  double B = 0.0;                              ///< viscous friction, N m s/rad
};

template <int N>
struct ChainModel {
  using JointVector = Eigen::Matrix<double, N, 1>;
  using JointMatrix = Eigen::Matrix<double, N, N>;
  static constexpr int kJoints = N;

  std::array<JointPlacement, N> joints;  ///< X_i, i = 1..N (joints[i - 1])
  std::array<DhLinkInertia, N> bodies;   ///< link i's inertial parameters, in frame {i}
  Vector3 gravity = Vector3(0, 0, -9.81);  ///< gravitational acceleration in frame {0}, m/s^2
  bool motor_inertia = true;            ///< add G^2 Jm to the diagonal of M

  /// Sets every placement from a modified-DH table (all joints revolute).
  void set_modified_dh(const std::array<DhLink, N>& links) noexcept {
    for (int i = 0; i < N; ++i) joints[i] = placement_from_modified_dh(links[i]);
  }
  /// The reflected motor inertia G_i^2 Jm_i of every joint (0 without motor inertia), kg m^2.
  JointVector reflected_motor_inertia() const noexcept {
    JointVector j;
    for (int i = 0; i < N; ++i) j[i] = motor_inertia ? bodies[i].G * bodies[i].G * bodies[i].Jm : 0.0;
    return j;
  }
  /// The viscous friction coefficients B_i, N m s/rad.
  JointVector viscous_friction() const noexcept {
    JointVector b;
    for (int i = 0; i < N; ++i) b[i] = bodies[i].B;
    return b;
  }
};

}  // namespace rrr
