#pragma once
/// \file momentum_observer.hpp
/// The generalized-momentum observer of De Luca and Mattone (ICRA 2003;
/// De Luca, Albu-Schaeffer, Haddadin and Hirzinger, IROS 2006): an estimate
/// of the joint torque that the model does not explain (an external force,
/// friction the model lacks, its parameter error), without the acceleration.
///
/// With p = M(q) qd and the dynamics M qdd + C qd + g + F(qd) = tau + tau_ext,
/// the property Mdot = C + C^T gives p' = tau + C^T qd - g - F + tau_ext, and
///
///   r(t) = K_O ( p(t) - p(0) - integral_0^t (tau + C^T(q, qd) qd - g(q) - F(qd) + r) ds )
///
/// obeys r' = K_O (tau_ext - r): each joint's r is its tau_ext through a
/// first-order low-pass of bandwidth K_O,i (1/s). Discretised at the tick:
/// the integral takes one forward-Euler step per tick with the torque
/// applied over it and beta = C^T qd - g - F at its start, so a constant
/// tau_ext = d, on an exactly integrated plant whose beta is constant over
/// each tick, gives r_k = d (1 - (1 - K_O dt)^k) (otherwise plus the Euler
/// error of beta). Stable for K_O dt < 2, monotone for K_O dt <= 1; at
/// K_O dt = 1 it is a one-tick (deadbeat) estimate that differences the
/// momentum, so it passes the velocity's noise with a gain of about 1 / dt:
/// with noisy sensors, a K_O well below the rate.
///
/// The controller's friction model f^ (controller.friction_compensation),
/// when given, is part of the model: F becomes F + f^(qd), so that r is the
/// friction f^ does not explain, not all of it (with both fed forward, f^
/// would otherwise be cancelled twice).
///
/// Inputs: the measured state at t_k (rad, rad/s) and the torque applied
/// over [t_(k-1), t_k] (N m, after saturation and delay). Output: r, N m per
/// joint, with the sign of tau: a feed-forward that cancels tau_ext subtracts
/// it. C must be the Christoffel factorisation (ArmModel::coriolis_matrix).
/// Real-time safe after construction (which copies the model).

#include <memory>

#include "core/arm_model.hpp"
#include "core/joint_friction.hpp"
#include "core/plant.hpp"

namespace rrr {

class MomentumObserver {
 public:
  /// `model`: the controller's model (copied). `gain`: K_O, 1/s per joint, > 0.
  /// `dt`: the tick, s. `friction`: the controller's smooth friction model
  /// f^ (every vector filled for n joints), or null for none.
  MomentumObserver(const ArmModel& model, const JointVector& gain, double dt, const JointFriction* friction = nullptr)
      : model_(model.clone()), gain_(gain), dt_(dt), has_friction_(friction != nullptr) {
    if (friction) friction_ = *friction;
    const int n = model_->dof();
    p0_ = integral_ = r_ = beta_ = JointVector::Zero(n);
  }

  /// Starts at the measured state x: p(0) = M(q) qd, the integral and r zero.
  void reset(const PlantState& x) noexcept {
    p0_ = model_->mass_matrix(x.q) * x.qd;
    integral_.setZero();
    r_.setZero();
    beta_ = momentum_drift(x);
  }

  /// One tick: `x` measured at t_k, `tau_applied` over [t_(k-1), t_k]. Returns r(t_k), N m.
  const JointVector& update(const PlantState& x, const JointVector& tau_applied) noexcept {
    integral_ += dt_ * (tau_applied + beta_ + r_);  // forward Euler over the tick just ended
    beta_ = momentum_drift(x);                       // for the next tick
    r_ = gain_.cwiseProduct(model_->mass_matrix(x.q) * x.qd - p0_ - integral_);
    return r_;
  }

  /// r at the last update, N m (zero before the first).
  const JointVector& residual() const noexcept { return r_; }
  const JointVector& gain() const noexcept { return gain_; }

 private:
  // beta = C^T(q, qd) qd - g(q) - F(qd) [- f^(qd)]: p' = tau + beta + tau_ext.
  JointVector momentum_drift(const PlantState& x) const noexcept {
    JointVector beta = model_->coriolis_matrix(x.q, x.qd).transpose() * x.qd;
    beta -= model_->gravity_terms(x.q) + model_->friction_terms(x.qd);
    if (has_friction_) {
      for (int i = 0; i < beta.size(); ++i) beta[i] -= friction_.smooth_torque(i, x.qd[i]);
    }
    return beta;
  }

  std::unique_ptr<ArmModel> model_;
  JointVector gain_;
  double dt_;
  bool has_friction_;
  JointFriction friction_;
  JointVector p0_, integral_, r_, beta_;
};

}  // namespace rrr
