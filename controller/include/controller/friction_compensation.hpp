#pragma once
/// \file friction_compensation.hpp
/// Friction feed-forward for any law: the controller's own model of the
/// joints' friction, added to the law's torque,
///
///   tau = tau_law(desired, measured) + f^(v),
///   f^_i(v) = b_i v + c_i(v) tanh(v / v_eps),  c_i(v) = c+_i (v >= 0), c-_i (v < 0)
///
/// (the smooth model of core/joint_friction.hpp, whose values may differ
/// from the plant's: that difference is what a study of it measures).
///
/// Inputs: v is, per `velocity`, the desired joint rate qd_d (the default:
/// a feed-forward, so the encoders' noise is not fed back through the
/// steep tanh near v = 0) or the measured qd. Output: N m per joint.
/// Units of the model: b N m s/rad, c N m, v_eps rad/s. Real-time safe.

#include <memory>

#include "controller/controller.hpp"
#include "core/joint_friction.hpp"

namespace rrr {

/// Which velocity the feed-forward is evaluated at.
enum class CompensationVelocity { kDesired, kMeasured };

/// "desired" or "measured".
inline const char* compensation_velocity_name(CompensationVelocity v) noexcept {
  return v == CompensationVelocity::kDesired ? "desired" : "measured";
}

class FrictionCompensatedController final : public Controller {
 public:
  /// `law`: the law compensated (owned). `model`: the controller's smooth
  /// friction model, every vector filled for the arm's n joints
  /// (JointFriction::resized); its `model` field is ignored (always smooth).
  FrictionCompensatedController(std::unique_ptr<Controller> law, const JointFriction& model,
                                CompensationVelocity velocity)
      : law_(std::move(law)), model_(model), velocity_(velocity) {}

  JointVector compute(const DesiredState& d, const PlantState& measured) noexcept override {
    JointVector tau = law_->compute(d, measured);
    const JointVector& v = velocity_ == CompensationVelocity::kDesired ? d.qd : measured.qd;
    for (int i = 0; i < tau.size(); ++i) tau[i] += model_.smooth_torque(i, v[i]);  // + f^_i(v_i)
    return tau;
  }
  /// The compensated law's name (the summary names the compensation apart).
  const char* name() const noexcept override { return law_->name(); }

 private:
  std::unique_ptr<Controller> law_;
  JointFriction model_;
  CompensationVelocity velocity_;
};

}  // namespace rrr
