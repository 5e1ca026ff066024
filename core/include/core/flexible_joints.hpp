#pragma once
/// \file flexible_joints.hpp
/// Elastic joints after Spong, "Modeling and Control of Elastic Joint
/// Robots", ASME J. Dyn. Sys. Meas. Control 109, 1987: each joint is a motor
/// (angle theta, reflected to the joint side of the gear) driving its link
/// (angle q) through a torsional spring and damper,
///
///   link:  M(q) qdd + c(q, qd) + g(q) = Kj (theta - q) + Dj (thetad - qd)
///   motor: B thetadd + Kj (theta - q) + Dj (thetad - qd) = tau
///
/// with M the link inertia only (the motor's own inertia is B, not in M).
/// The state is (q, qd, theta, thetad), 4n entries. Plant friction, if any,
/// acts on the motor (thetad), which is where the drive's bearings and gears
/// are. As Kj grows the pair tends to the rigid arm (M + B) qdd + c + g = tau.
///
/// Units: Kj N m/rad, Dj N m s/rad, B kg m^2, all per joint.

#include <optional>
#include <string>

#include "core/joint_vector.hpp"

namespace rrr {

struct FlexibleJoints {
  JointVector stiffness;      ///< Kj, N m/rad (> 0)
  JointVector damping;        ///< Dj, N m s/rad (>= 0)
  JointVector motor_inertia;  ///< B, kg m^2 (> 0), motor inertia reflected to the joint
};

/// Checks n entries each, finite, Kj > 0, Dj >= 0, B > 0. The message names
/// the field ("stiffness[1]: must be > 0 (got 0)").
std::optional<std::string> validate(const FlexibleJoints& f, int n);

/// The PUMA 560's motor inertia reflected to the joint, G^2 Jm, kg m^2
/// (puma560_dynamics.hpp's table): the B of its flexible-joint model.
JointVector puma560_reflected_motor_inertia();

}  // namespace rrr
