#pragma once
/// \file rrr_dynamics.hpp
/// Closed-form Lagrange-Euler dynamics of the seed's RRR arm:
///
///   tau = M(q) qdd + V(q, qd) + K(q) + F(qd)
///   qdd = M(q)^-1 (tau - V(q, qd) - K(q) - F(qd))
///
/// Geometry (consistent with the seed's Lagrangian). The arm moves in the
/// vertical x-y plane of frame {0}; y points up, gravity is -g along y. The
/// origin of {0} is the shoulder axis, on top of a fixed pedestal (link 1,
/// height L1, mass m1) that stands on the floor at (0, -L1). q1 and q2 are
/// ABSOLUTE angles from the horizontal +x axis, counter-clockwise about +z:
///
///            y
///            ^         tip = elbow + L3 (cos q2, sin q2)
///            |        o
///            |       / link 3 (L3, m3, I2), angle q2 from horizontal
///            |      /
///            |  elbow = L2 (cos q1, sin q1)
///            |   o
///            |  / link 2 (L2, m2, I1), angle q1 from horizontal
///            | /
///   shoulder o-------------> x        (origin of {0}, joint axes along z)
///            |
///            | link 1: pedestal, fixed
///          ==+== floor, y = -L1
///
/// q3 rolls the tool about the forearm axis (inertia I3); it moves no mass in
/// the plane, so it is decoupled: I3 q3dd = tau3 - b3 q3d.
///
/// Point centres of mass at link mid-lengths; I1, I2 are the central inertias
/// of links 2 and 3 (indexed, as in the seed, by the joint that turns them).
/// Potential energy is measured from the shoulder height (y = 0); the
/// pedestal's constant m1 g (-L1/2) is left out.
///
/// Units: q rad, qd rad/s, qdd rad/s^2, tau N m, energy J, positions m.

#include <Eigen/Core>
#include <array>

#include "core/rrr_parameters.hpp"

namespace rrr {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

/// M(q), kg m^2: with c = 0.5 L2 L3 m3 cos(q1 - q2),
///   [ I1 + 0.25 L2^2 m2 + L2^2 m3   c                     0  ]
///   [ c                             I2 + 0.25 L3^2 m3     0  ]
///   [ 0                             0                     I3 ]
Matrix3 mass_matrix(const RrrParameters& p, const Vector3& q) noexcept;

/// V(q, qd), N m: with s = 0.5 L2 L3 m3 sin(q1 - q2),
///   [ s qd2^2 ; -s qd1^2 ; 0 ]
Vector3 velocity_terms(const RrrParameters& p, const Vector3& q, const Vector3& qd) noexcept;

/// C(q, qd), kg m^2/s, from the Christoffel symbols of M, so that
/// V = C qd and Mdot - 2C is skew-symmetric:
///   [ 0        s qd2   0 ]
///   [ -s qd1   0       0 ]
///   [ 0        0       0 ]
Matrix3 coriolis_matrix(const RrrParameters& p, const Vector3& q, const Vector3& qd) noexcept;

/// K(q), N m: gradient of the potential energy,
///   [ (0.5 m2 + m3) g L2 cos q1 ; 0.5 L3 g m3 cos q2 ; 0 ].
/// Erratum: the seed's matrix form of K omits g in the second row
/// ("0.5 L3 m3 cos q2"); its scalar Equation 2 and the Lagrangian have
/// 0.5 L3 g m3 cos q2, which is what is implemented here.
Vector3 gravity_terms(const RrrParameters& p, const Vector3& q) noexcept;

/// F(qd) = [b1 qd1; b2 qd2; b3 qd3], N m (viscous joint friction).
Vector3 friction_terms(const RrrParameters& p, const Vector3& qd) noexcept;

/// Forward dynamics qdd = M^-1 (tau - V - K - F), rad/s^2. Solves the 2x2
/// block of (q1, q2) by Cramer's rule and q3 on its own (M is block-diagonal).
Vector3 forward_dynamics(const RrrParameters& p, const Vector3& q, const Vector3& qd,
                         const Vector3& tau) noexcept;

/// Partial derivatives of the forward dynamics, for implicit integrators:
/// dqdd/dq (rad/s^2 per rad) and dqdd/dqd (1/s), from
///   d(M^-1 r)/dx = M^-1 (dr/dx - (dM/dx) qdd),  r = tau - V - K - F.
void forward_dynamics_derivatives(const RrrParameters& p, const Vector3& q, const Vector3& qd, const Vector3& tau,
                                  Matrix3& dqdd_dq, Matrix3& dqdd_dqd) noexcept;

/// Inverse dynamics tau = M qdd + V + K + F, N m.
Vector3 inverse_dynamics(const RrrParameters& p, const Vector3& q, const Vector3& qd,
                         const Vector3& qdd) noexcept;

/// Kinetic energy T = 0.5 qd^T M(q) qd, J.
double kinetic_energy(const RrrParameters& p, const Vector3& q, const Vector3& qd) noexcept;

/// Potential energy U = g [ m2 (L2/2) sin q1 + m3 (L2 sin q1 + (L3/2) sin q2) ], J,
/// so that K = dU/dq.
double potential_energy(const RrrParameters& p, const Vector3& q) noexcept;

/// Centres of mass in frame {0}, m: [0] pedestal (0, -L1/2, 0), [1] link 2,
/// [2] link 3.
std::array<Vector3, 3> com_positions(const RrrParameters& p, const Vector3& q) noexcept;

/// Elbow position L2 (cos q1, sin q1, 0), m.
Vector3 elbow_position(const RrrParameters& p, const Vector3& q) noexcept;

/// Arm tip position in frame {0}, m: L2 (cos q1, sin q1, 0) + L3 (cos q2, sin q2, 0).
Vector3 tip_position(const RrrParameters& p, const Vector3& q) noexcept;

/// Planar tip Jacobian d(tip_x, tip_y)/dq, m/rad (q3 column is zero).
Eigen::Matrix<double, 2, 3> tip_jacobian(const RrrParameters& p, const Vector3& q) noexcept;

}  // namespace rrr
