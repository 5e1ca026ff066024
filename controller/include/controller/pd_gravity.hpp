#pragma once
/// \file pd_gravity.hpp
/// PD control with gravity compensation, for comparison with computed torque:
///
///   tau = Kp' (q_d - q) + Kd' (qd_d - qd) + K^(q) + F^(qd)
///
/// Kp' (N m/rad) and Kd' (N m s/rad) are joint-space gains. Built from the
/// same JointGains as computed torque, they are scaled by the diagonal of the
/// model's mass matrix at q = 0, Kp'_i = M^_ii(0) Kp_i, so both controllers
/// aim at the same bandwidth; PD + gravity ignores the coupling, the
/// feed-forward acceleration and the velocity terms, and so tracks worse.

#include "controller/controller.hpp"

namespace rrr {

class PdGravityController final : public Controller {
 public:
  PdGravityController(const RrrParameters& model, const JointGains& gains) noexcept : model_(model) {
    const Vector3 m_diag = mass_matrix(model, Vector3::Zero()).diagonal();
    kp_ = m_diag.cwiseProduct(gains.kp);
    kd_ = m_diag.cwiseProduct(gains.kd);
  }

  Vector3 compute(const DesiredState& d, const PlantState& x) const noexcept override {
    return kp_.cwiseProduct(d.q - x.q) + kd_.cwiseProduct(d.qd - x.qd) + gravity_terms(model_, x.q) +
           friction_terms(model_, x.qd);
  }
  const char* name() const noexcept override { return "pd_gravity"; }

  const Vector3& kp() const noexcept { return kp_; }  ///< N m/rad
  const Vector3& kd() const noexcept { return kd_; }  ///< N m s/rad

 private:
  RrrParameters model_;
  Vector3 kp_, kd_;
};

}  // namespace rrr
