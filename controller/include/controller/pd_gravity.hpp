#pragma once
/// \file pd_gravity.hpp
/// PD control with gravity compensation, for comparison with computed torque:
///
///   tau = Kp' (q_d - q) + Kd' (qd_d - qd) + g^(q) + F^(qd)
///
/// Kp' (N m/rad) and Kd' (N m s/rad) are joint-space gains. Built from the
/// same JointGains as computed torque, they are scaled by the diagonal of the
/// model's mass matrix at q = 0, Kp'_i = M^_ii(0) Kp_i, so both controllers
/// aim at the same bandwidth; PD + gravity ignores the coupling, the
/// feed-forward acceleration and the velocity terms, and so tracks worse.

#include "controller/controller.hpp"
#include "core/rrr_arm_model.hpp"

namespace rrr {

class PdGravityController final : public Controller {
 public:
  PdGravityController(const ArmModel& model, const JointGains& gains) : model_(model.clone()) {
    const JointVector m_diag = model_->mass_matrix(JointVector::Zero(model_->dof())).diagonal();
    kp_ = m_diag.cwiseProduct(gains.kp);
    kd_ = m_diag.cwiseProduct(gains.kd);
  }

  /// The RRR arm with parameters `p` (validated by the caller).
  PdGravityController(const RrrParameters& p, const JointGains& gains) : PdGravityController(RrrArmModel(p), gains) {}

  JointVector compute(const DesiredState& d, const PlantState& x) noexcept override {
    return kp_.cwiseProduct(d.q - x.q) + kd_.cwiseProduct(d.qd - x.qd) + model_->gravity_terms(x.q) +
           model_->friction_terms(x.qd);
  }
  const char* name() const noexcept override { return "pd_gravity"; }

  const JointVector& kp() const noexcept { return kp_; }  ///< N m/rad
  const JointVector& kd() const noexcept { return kd_; }  ///< N m s/rad

 private:
  std::unique_ptr<ArmModel> model_;
  JointVector kp_, kd_;
};

}  // namespace rrr
