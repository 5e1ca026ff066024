#pragma once
/// \file adaptive.hpp
/// The Slotine-Li adaptive law ("On the adaptive control of robot
/// manipulators", IJRR 6(3), 1987; Applied Nonlinear Control, 9.2), with
/// parameter projection:
///
///   e   = q - q_d,  s = e' + Lambda e           rad, rad/s
///   v_r = qd_d - Lambda e,  a_r = qdd_d - Lambda e'
///   tau = Y(q, qd, v_r, a_r) theta^ - K_D s      N m
///   theta^' = -Gamma Y^T s,  then theta^ <- Proj(theta^)
///
/// Y theta = M a_r + C v_r + g + B v_r is the controller model's regressor
/// (ArmModel::regressor, C the Christoffel factorisation), theta^ starts at
/// the model's own parameters. With the plant's true theta the closed loop
/// is M s' + C s + K_D s = Y theta~ (theta~ = theta^ - theta), and
///   V = 1/2 s^T M s + 1/2 theta~^T Gamma^-1 theta~
/// has V' = -s^T K_D s <= 0 (Mdot - 2C skew): s -> 0, hence e -> 0, whether
/// or not theta^ converges (it does to theta under persistent excitation).
///
/// Discretisation: theta^ is advanced once per call (a tick), by explicit
/// Euler, theta^_{k+1} = theta^_k - dt Gamma Y_k^T s_k, after tau_k is formed
/// from theta^_k.
///
/// Projection (ArmModel::project_parameters): after each step theta^ is
/// moved back onto the model's physical set (every mass >= 0, M^(q)
/// positive definite at every q). It is never silent: projection_count()
/// counts the ticks on which a constraint was enforced, and
/// start_projections() the constraints the nominal itself violated. Such a
/// nominal is projected once, at construction, to a point 10 % inside the
/// set (kStartMargin), so that the estimate does not start on the boundary:
/// e.g. the PUMA's link 1, which Armstrong gives as Izz alone, gets Ixx =
/// Iyy = 0.1925 kg m^2 and a 0.0175 kg mass at its origin on the joint
/// axis, which no joint can feel, so the model's torques do not change.
///
/// The Lyapunov argument above holds while the projection is idle. The
/// clamps of single entries (a mass, a B, an RRR inertia at its floor) are
/// projections in Gamma^-1's metric for a diagonal Gamma and do not raise
/// V; the pseudo-inertia projection of a chain link and the RRR's theta2
/// bound are not (nearest in another metric), and while they act V may
/// rise. The summary counts the ticks on which that can have happened.
///
/// compute() allocates nothing and throws nothing (fixed-capacity Y and
/// theta^); it must be called once per tick, in order, with the tick period
/// given at construction.

#include <memory>

#include "controller/controller.hpp"
#include "controller/sliding_surface.hpp"
#include "core/arm_model.hpp"

namespace rrr {

/// The adaptive law's gains.
struct AdaptiveGains {
  JointVector lambda;     ///< Lambda, 1/s, > 0, one per joint: the sliding surface
  JointVector damping;    ///< K_D, N m s/rad, > 0, one per joint
  ParameterVector gamma;  ///< diagonal of Gamma, one per parameter, >= 0: [theta_k]^2 / (N m rad)
};

class AdaptiveController final : public Controller {
 public:
  /// `model`: the controller's model (copied), whose regressor and
  /// dynamic_parameters() give Y and theta^(0); it must have a regressor.
  /// `gains`: validated by the caller (sizes dof and parameter_count).
  /// `dt`: the tick period, s (> 0).
  /// How far inside the set an unphysical nominal is moved at start-up
  /// (ArmModel::project_parameters' margin).
  static constexpr double kStartMargin = 0.1;

  AdaptiveController(const ArmModel& model, const AdaptiveGains& gains, double dt)
      : model_(model.clone()), gains_(gains), dt_(dt), theta_(model.dynamic_parameters()) {
    start_projections_ = model_->project_parameters(theta_, kStartMargin);
    theta_start_ = theta_;
    s_.setZero(model.dof());
    Y_.setZero(model.dof(), model.parameter_count());
  }

  /// Input: the desired point (rad, rad/s, rad/s^2), the measured state
  /// (rad, rad/s). Output: tau, N m per joint, before saturation. Advances
  /// theta^ by one tick.
  JointVector compute(const DesiredState& d, const PlantState& x) noexcept override {
    const SlidingSurface r = SlidingSurface::at(gains_.lambda, d, x);
    s_ = r.s;
    model_->regressor(x.q, x.qd, r.v_r, r.a_r, Y_);
    JointVector tau = Y_ * theta_;
    tau -= gains_.damping.cwiseProduct(s_);
    // theta^' = -Gamma Y^T s, one Euler step of dt.
    for (int k = 0; k < theta_.size(); ++k) theta_[k] -= dt_ * gains_.gamma[k] * Y_.col(k).dot(s_);
    const int active = model_->project_parameters(theta_);
    if (active > 0) {
      ++projection_ticks_;
      projected_constraints_ += active;
    }
    return tau;
  }
  const char* name() const noexcept override { return "adaptive"; }

  /// theta^ after the last tick (parameter_count() entries, the model's
  /// dynamic_parameters() order and units, ArmModel::parameter_name).
  const ParameterVector& parameter_estimate() const noexcept { return theta_; }
  /// theta^(0): the model's parameters, after the start-up projection.
  const ParameterVector& initial_estimate() const noexcept { return theta_start_; }
  /// s of the last tick, rad/s.
  const JointVector& sliding_variable() const noexcept { return s_; }
  /// Ticks on which the projection enforced at least one constraint.
  long projection_count() const noexcept { return projection_ticks_; }
  /// Constraints enforced, summed over those ticks.
  long projected_constraints() const noexcept { return projected_constraints_; }
  /// Constraints the nominal violated, enforced once at construction.
  int start_projections() const noexcept { return start_projections_; }

  const ArmModel& model() const noexcept { return *model_; }
  const AdaptiveGains& gains() const noexcept { return gains_; }

 private:
  std::unique_ptr<ArmModel> model_;
  AdaptiveGains gains_;
  double dt_;
  ParameterVector theta_;
  ParameterVector theta_start_;
  JointVector s_;
  Regressor Y_;
  long projection_ticks_ = 0;
  long projected_constraints_ = 0;
  int start_projections_ = 0;
};

}  // namespace rrr
