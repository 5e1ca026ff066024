#pragma once
/// \file sliding_mode.hpp
/// Sliding-mode control with a boundary layer (Slotine and Li, Applied
/// Nonlinear Control, ch. 7), on the controller's own model of the arm:
///
///   e   = q - q_d                  tracking error, rad
///   s   = e' + Lambda e            sliding variable, rad/s
///   v_r = qd_d - Lambda e          reference velocity, rad/s
///   a_r = qdd_d - Lambda e'        reference acceleration, rad/s^2
///   tau = M^(q) a_r + C^(q, qd) v_r + g^(q) + F^(v_r) - K sat(s / phi)
///
/// per joint i, sat(x) = clamp(x, -1, 1); phi_i = 0 is the pure switching
/// law, K_i sign(s_i). C^ is the model's Christoffel factorisation
/// (ArmModel::coriolis_matrix), so with a perfect model and s = 0 the law
/// is the model's inverse dynamics along the reference (v_r = qd when
/// e = 0). With a perfect model the closed loop is M s' + C s = -K sat(s/phi):
/// s decays, and once |s_i| <= phi_i the error obeys e_i' + lambda_i e_i =
/// s_i, so |e_i(t)| <= |e_i(t0)| exp(-lambda_i (t - t0)) + phi_i / lambda_i
/// (asymptotic). With model error, K_i above the mismatch
/// (M - M^) a_r + (C - C^) v_r + (g - g^) + (F - F^)(v_r) in joint i is a
/// heuristic when M couples the joints (the Lyapunov argument bounds
/// s^T M s); the tests check it per joint, empirically.
///
/// Stateless (nothing carried between ticks): compute() allocates nothing
/// and throws nothing.

#include <memory>

#include "controller/controller.hpp"
#include "controller/sliding_surface.hpp"
#include "core/arm_model.hpp"

namespace rrr {

/// The sliding-mode law's gains, one entry per joint.
struct SlidingModeGains {
  JointVector lambda;  ///< Lambda, 1/s, > 0: the sliding surface's bandwidth
  JointVector k;       ///< K, N m, >= 0: the robust (switching) gain
  JointVector phi;     ///< phi, rad/s, >= 0: the boundary layer's width in s; 0 = pure switching

  /// The same gains on every one of n joints.
  static SlidingModeGains uniform(int n, double lambda, double k, double phi) noexcept {
    return {JointVector::Constant(n, lambda), JointVector::Constant(n, k), JointVector::Constant(n, phi)};
  }
};

/// sat(s / phi) for one joint: s / phi clamped to [-1, 1]; phi = 0 gives
/// sign(s) (0 at s = 0). s rad/s, phi rad/s; dimensionless.
inline double sliding_saturation(double s, double phi) noexcept {
  if (phi > 0.0) {
    const double x = s / phi;
    return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x);
  }
  return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
}

class SlidingModeController final : public Controller {
 public:
  /// `model`: the controller's estimate of the arm (copied). `gains`: one
  /// entry per joint of the model (validated by the caller).
  SlidingModeController(const ArmModel& model, const SlidingModeGains& gains)
      : model_(model.clone()), gains_(gains) {}

  /// Input: the desired point (rad, rad/s, rad/s^2) and the measured state
  /// (rad, rad/s). Output: tau, N m per joint, before saturation.
  JointVector compute(const DesiredState& d, const PlantState& x) noexcept override {
    const SlidingSurface r = SlidingSurface::at(gains_.lambda, d, x);
    JointVector tau = model_->mass_matrix(x.q) * r.a_r;
    tau.noalias() += model_->coriolis_matrix(x.q, x.qd) * r.v_r;
    tau += model_->gravity_terms(x.q) + model_->friction_terms(r.v_r);
    for (int i = 0; i < tau.size(); ++i) tau[i] -= gains_.k[i] * sliding_saturation(r.s[i], gains_.phi[i]);
    return tau;
  }
  const char* name() const noexcept override { return "sliding_mode"; }

  /// s = (qd - qd_d) + Lambda (q - q_d), rad/s: the sliding variable.
  JointVector sliding_variable(const DesiredState& d, const PlantState& x) const noexcept {
    return SlidingSurface::at(gains_.lambda, d, x).s;
  }

  const ArmModel& model() const noexcept { return *model_; }
  const SlidingModeGains& gains() const noexcept { return gains_; }

 private:
  std::unique_ptr<ArmModel> model_;
  SlidingModeGains gains_;
};

}  // namespace rrr
