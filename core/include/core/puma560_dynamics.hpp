#pragma once
/// \file puma560_dynamics.hpp
/// The PUMA 560 as a rigid-body model: the seed's modified-DH table
/// (puma560.hpp) with the dynamic parameters of Armstrong, Khatib and Burdick,
/// "The Explicit Dynamic Model and Inertial Parameters of the PUMA 560 Arm",
/// IEEE ICRA 1986, as tabulated for this same modified-DH table in Corke's
/// Robotics Toolbox (mdl_puma560akb / puma560akb.m), SI units:
///
///   link |  m (kg) | r (m)                  | Ixx, Iyy, Izz about the COM (kg m^2) | Jm (kg m^2) |    G
///     1  |  0      | (0, 0, 0)              | 0, 0, 0.35                           | 291e-6      | -62.6111
///     2  | 17.4    | (0.068, 0.006, -0.016) | 0.13, 0.524, 0.539                   | 409e-6      | 107.815
///     3  |  4.8    | (0, -0.070, 0.014)     | 0.066, 0.0125, 0.066                 | 299e-6      | -53.7063
///     4  |  0.82   | (0, 0, -0.019)         | 1.8e-3, 1.8e-3, 1.3e-3               |  35e-6      |  76.0364
///     5  |  0.34   | (0, 0, 0)              | 0.3e-3, 0.3e-3, 0.4e-3               |  35e-6      |  71.923
///     6  |  0.09   | (0, 0, 0.032)          | 0.15e-3, 0.15e-3, 0.04e-3            |  35e-6      |  76.686
///
/// Products of inertia are zero in that table. Gravity is -9.81 m/s^2 along z0.
/// No friction here (B = 0); the plant-realism options add it.
///
/// Joint limits, rad: the Robotics Toolbox's mdl_puma560 qlim, in degrees
/// [-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-266, 266].
/// Torque limits, N m at the joint: Armstrong, Khatib and Burdick (1986),
/// Table 7 "Maximum Torque": 97.6, 186.4, 89.4, 24.2, 20.1, 21.3.

#include <array>

#include "core/rigid_body/chain_model.hpp"

namespace rrr {

using Puma560Model = ChainModel<6>;

/// The PUMA 560 rigid-body model; `motor_inertia` adds G^2 Jm to M's diagonal.
Puma560Model puma560_model(bool motor_inertia = true) noexcept;

/// Joint limits of the PUMA 560, rad: {q_min, q_max}.
std::array<Puma560Model::JointVector, 2> puma560_joint_limits() noexcept;

/// Maximum joint torques of the PUMA 560, N m.
Puma560Model::JointVector puma560_torque_limits() noexcept;

}  // namespace rrr
