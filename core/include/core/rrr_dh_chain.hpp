#pragma once
/// \file rrr_dh_chain.hpp
/// The seed's RRR arm written as a modified-DH chain, for the generic
/// rigid-body algorithms (core/rigid_body/). The closed form (rrr_dynamics.hpp)
/// stays the fast path; this chain gives the same dynamics in other coordinates.
///
///   frame {0}: z0 the shoulder axis (out of the arm's vertical plane), x0
///     horizontal, y0 up; gravity -g along y0.
///   joint 1: theta1 = q1 about z0; link 2 (m2, COM L2/2 along x1, I1 about z).
///   joint 2: a_1 = L2, theta2 = q2 - q1 - pi/2 (offset -pi/2): the forearm lies
///     along y2, and x2 is the common normal of z2 and the forearm axis;
///     link 3 (m3, COM L3/2 along y2, I2 about z).
///   joint 3: alpha_2 = -90 deg turns z3 onto y2, the forearm axis; theta3 = q3;
///     the tool (no mass, I3 about z3).
///
/// Change of coordinates: the chain's joint angles theta are relative, the
/// seed's q2 is absolute: q = A theta with A = [1 0 0; 1 1 0; 0 0 1]. Then
///   M_chain = A^T M A,  c_chain = A^T V,  g_chain = A^T K,  tau_chain = A^T tau,
/// i.e. the chain's shoulder torque is the seed's tau1 + tau2 and its elbow
/// torque is tau2. Viscous friction b maps the same way only when b1 = 0;
/// the chain carries b as joint friction on theta (documented, not used here).

#include "core/rigid_body/chain_model.hpp"
#include "core/rrr_parameters.hpp"

namespace rrr {

/// The chain of the seed's arm with parameters p (friction left out).
ChainModel<3> rrr_dh_chain(const RrrParameters& p) noexcept;

/// A, with q_seed = A theta_chain.
Matrix3 rrr_absolute_from_relative() noexcept;

}  // namespace rrr
