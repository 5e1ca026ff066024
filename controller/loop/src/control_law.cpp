#include "loop/control_law.hpp"

#include "controller/computed_torque.hpp"
#include "controller/flexible_composite.hpp"
#include "controller/friction_compensation.hpp"
#include "controller/pd_gravity.hpp"
#include "controller/sliding_mode.hpp"

namespace rrr {

ParameterVector adaptive_gamma(const LoopConfig& c, const ArmModel& model) {
  const int p = model.parameter_count();
  ParameterVector gamma(p);
  const ParameterVector theta0 = model.dynamic_parameters();
  const std::vector<double>& given = c.adaptive.gamma;
  for (int k = 0; k < p; ++k) {
    gamma[k] = given.empty() ? c.adaptive.gamma_relative * theta0[k] * theta0[k]  // Gamma_k = c theta_k(0)^2
               : given.size() == 1 ? given[0] : given[static_cast<std::size_t>(k)];
  }
  return gamma;
}

ControlLaw make_control_law(const LoopConfig& c, const ArmModel& model) {
  ControlLaw out;
  if (c.controller == ControllerType::kComputedTorque) {
    out.law = std::make_unique<ComputedTorqueController>(model, c.gains);
  } else if (c.controller == ControllerType::kSlidingMode) {
    out.law = std::make_unique<SlidingModeController>(model, c.sliding_mode);
  } else if (c.controller == ControllerType::kAdaptive) {
    const AdaptiveGains g{c.adaptive.lambda, c.adaptive.damping, adaptive_gamma(c, model)};
    auto law = std::make_unique<AdaptiveController>(model, g, c.period_s());
    out.adaptive = law.get();
    out.law = std::move(law);
  } else {
    out.law = std::make_unique<PdGravityController>(model, c.gains);
  }
  if (c.motor_velocity_gain.size() != 0) {
    out.law = std::make_unique<FlexibleCompositeController>(std::move(out.law), c.motor_velocity_gain);
  }
  if (const std::optional<JointFriction> friction = c.compensation_friction_model()) {
    out.law = std::make_unique<FrictionCompensatedController>(std::move(out.law), *friction,
                                                              c.friction_compensation->velocity);
  }
  return out;
}

}  // namespace rrr
