#pragma once
/// \file robot_description.hpp
/// An arm as data: a serial chain of 1..kMaxJoints revolute joints, each a
/// fixed placement followed by a rotation about its own z axis
/// (chain_model.hpp: ^{i-1}_i T = X_i Rz(q_i)), the inertial parameters of the
/// body each joint moves, its limits, and the tool frame. The shipped arms
/// are descriptions like any other (rrr_description(), puma560_description());
/// a user's arm comes from a DH table or a URDF file (read outside core, in
/// controller/description/). make_arm_model() turns a description into the
/// ArmModel the plant and the controllers use.
///
/// Units: lengths m, angles rad, masses kg, inertias kg m^2, rates rad/s,
/// torques N m, gravity m/s^2. Start-up only (strings and vectors).

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/arm_model.hpp"
#include "core/rigid_body/chain_model.hpp"
#include "core/rrr_parameters.hpp"
#include "core/transform.hpp"

namespace rrr {

/// One revolute joint of the chain, and the limits a controller must respect.
struct JointDescription {
  std::string name;           ///< the URDF joint's name, or "joint<i>" (i from 1)
  JointPlacement placement;   ///< X_i: frame {i} in frame {i-1} at q_i = 0
  double q_min = -std::numeric_limits<double>::infinity();  ///< rad (-inf: no lower limit given)
  double q_max = std::numeric_limits<double>::infinity();   ///< rad (+inf: no upper limit given)
  double qd_max = std::numeric_limits<double>::infinity();  ///< rad/s (inf: none given)
  double tau_max = std::numeric_limits<double>::infinity(); ///< N m (inf: none given)
};

struct RobotDescription {
  std::string name;                    ///< "rrr", "puma560", "ur5", or the URDF's robot name
  std::string source = "built-in";     ///< where it came from (a file path), for the summary
  std::vector<JointDescription> joints;  ///< 1..kMaxJoints, base to tip
  /// bodies[i]: what joint i + 1 moves, in frame {i + 1} (mass, COM, inertia
  /// about the COM, motor inertia Jm and gear ratio G, viscous friction B).
  std::vector<DhLinkInertia> bodies;
  Vector3 gravity = Vector3(0, 0, -9.81);  ///< in the base frame {0}, m/s^2
  bool motor_inertia = true;               ///< add G^2 Jm to M's diagonal
  Transform tool = Transform::Identity();  ///< ^N T_tool: the tool frame in frame {N}
  /// The seed's RRR arm: its closed-form dynamics (the fast path) in the
  /// seed's coordinates, q2 absolute. When set, make_arm_model() returns the
  /// closed form; `joints` still names the joints and holds their limits,
  /// and their placements are unused.
  std::optional<RrrParameters> rrr_closed_form;

  int dof() const noexcept { return static_cast<int>(joints.size()); }
};

/// The first thing wrong with `d`, naming the joint or link, or nothing:
/// 1..kMaxJoints joints and as many bodies; finite placements with a proper
/// rotation; masses >= 0; inertia about the COM symmetric positive
/// semi-definite and, for a body with mass, physical (each principal moment
/// <= the sum of the other two); Jm >= 0, G finite and non-zero, B >= 0; q_min < q_max,
/// qd_max > 0 and tau_max > 0 (infinities allowed, NaN never); finite gravity.
std::optional<std::string> validate(const RobotDescription& d);

/// The arm's model: the RRR's closed form when d.rrr_closed_form is set, else
/// a ChainArmModel<N> with N = d.dof(). Throws std::invalid_argument with
/// validate()'s message, or when M(q) is not positive definite at q = 0
/// (a joint that moves no inertia). Start-up only.
std::unique_ptr<ArmModel> make_arm_model(const RobotDescription& d);

/// A description from a modified-DH table (one row per joint) and the bodies.
/// Joints are named "joint1".."jointN"; no limits; tool = frame {N}.
RobotDescription dh_description(const std::string& name, const std::vector<DhLink>& links,
                                const std::vector<DhLinkInertia>& bodies);

/// The seed's RRR arm with parameters p (closed form), with the limits of
/// the shipped default.json.
RobotDescription rrr_description(const RrrParameters& p = RrrParameters{});

/// The PUMA 560 (puma560_dynamics.hpp) with its joint and torque limits and
/// a 10 rad/s safety envelope on the rates.
RobotDescription puma560_description(bool motor_inertia = true);

}  // namespace rrr
