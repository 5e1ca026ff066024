#pragma once
/// \file computed_torque.hpp
/// Computed-torque (inverse-dynamics, feedback-linearising) control:
///
///   tau = M^(q) (qdd_d + Kd (qd_d - qd) + Kp (q_d - q)) + c^(q, qd) + g^(q) + F^(qd)
///
/// evaluated as one inverse-dynamics call of the controller's own model at
/// the reference acceleration (the closed form for the RRR arm, recursive
/// Newton-Euler for a DH chain such as the PUMA 560). The hatted terms may
/// differ from the plant's (model mismatch, e.g. a payload the controller
/// does not know). With a perfect model the closed loop is
/// e'' + Kd e' + Kp e = 0 per joint, e = q_d - q.

#include "controller/controller.hpp"
#include "core/rrr_arm_model.hpp"

namespace rrr {

class ComputedTorqueController final : public Controller {
 public:
  /// `model`: the controller's estimate of the arm (copied: the controller
  /// owns its workspace). `gains`: Kp in 1/s^2, Kd in 1/s, one per joint.
  ComputedTorqueController(const ArmModel& model, const JointGains& gains)
      : model_(model.clone()), gains_(gains) {}

  /// The RRR arm with parameters `p` (validated by the caller).
  ComputedTorqueController(const RrrParameters& p, const JointGains& gains) : ComputedTorqueController(RrrArmModel(p), gains) {}

  JointVector compute(const DesiredState& d, const PlantState& x) noexcept override {
    const JointVector a = d.qdd + gains_.kd.cwiseProduct(d.qd - x.qd) + gains_.kp.cwiseProduct(d.q - x.q);
    return model_->inverse_dynamics(x.q, x.qd, a);
  }
  const char* name() const noexcept override { return "computed_torque"; }

  const ArmModel& model() const noexcept { return *model_; }
  const JointGains& gains() const noexcept { return gains_; }

 private:
  std::unique_ptr<ArmModel> model_;
  JointGains gains_;
};

}  // namespace rrr
