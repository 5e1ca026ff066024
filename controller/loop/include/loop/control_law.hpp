#pragma once
/// \file control_law.hpp
/// The control law a configuration names, built once, before the loop runs.
///
/// controller.type picks the law (computed_torque, pd_gravity, sliding_mode,
/// adaptive), on the controller's own model of the arm; the flexible-joint
/// composite law (controller.motor_velocity_gain) and the friction
/// feed-forward (controller.friction_compensation) wrap it when asked. The
/// loop owns the result; a benchmark may time its compute() alone.
///
/// Inputs and outputs of the law: Controller::compute (rad, rad/s, rad/s^2
/// in; N m out, before saturation).

#include <memory>

#include "controller/adaptive.hpp"
#include "loop/loop_config.hpp"

namespace rrr {

struct ControlLaw {
  std::unique_ptr<Controller> law;     ///< the whole stack, outermost wrapper first
  AdaptiveController* adaptive = nullptr;  ///< the adaptive law inside `law`, or null
};

/// Gamma's diagonal for controller.type "adaptive", one per parameter of
/// `model` ([theta_k]^2 / (N m rad)): controller.gamma as given (one number
/// for all, or one per parameter), or Gamma_k = c theta_k(0)^2 under
/// gamma_relative c, from the nominal before the start-up projection (an
/// entry the nominal has as 0 stays unadapted).
ParameterVector adaptive_gamma(const LoopConfig& c, const ArmModel& model);

/// The law of a validated configuration, on `model` (the controller's,
/// c.controller_arm_model()). Throws what the laws' constructors throw.
ControlLaw make_control_law(const LoopConfig& c, const ArmModel& model);

}  // namespace rrr
