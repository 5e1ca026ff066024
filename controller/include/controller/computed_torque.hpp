#pragma once
/// \file computed_torque.hpp
/// Computed-torque (inverse-dynamics, feedback-linearising) control:
///
///   tau = M^(q) (qdd_d + Kd (qd_d - qd) + Kp (q_d - q)) + V^(q, qd) + K^(q) + F^(qd)
///
/// The hatted terms come from the controller's own model parameters, which
/// may differ from the plant's (model mismatch). With a perfect model the
/// closed loop is e'' + Kd e' + Kp e = 0 per joint, e = q_d - q.

#include "controller/controller.hpp"

namespace rrr {

class ComputedTorqueController final : public Controller {
 public:
  /// `model`: the controller's estimate of the arm (validated by the caller).
  /// `gains`: Kp in 1/s^2, Kd in 1/s.
  ComputedTorqueController(const RrrParameters& model, const JointGains& gains) noexcept
      : model_(model), gains_(gains) {}

  Vector3 compute(const DesiredState& d, const PlantState& x) const noexcept override {
    const Vector3 a = d.qdd + gains_.kd.cwiseProduct(d.qd - x.qd) + gains_.kp.cwiseProduct(d.q - x.q);
    return inverse_dynamics(model_, x.q, x.qd, a);
  }
  const char* name() const noexcept override { return "computed_torque"; }

  const RrrParameters& model() const noexcept { return model_; }
  const JointGains& gains() const noexcept { return gains_; }

 private:
  RrrParameters model_;
  JointGains gains_;
};

}  // namespace rrr
