#pragma once
/// \file plan_follower.hpp
/// What the loop follows when a planner drives it: the latest accepted Plan,
/// entered through a blend so that the desired q and qd stay continuous at
/// every hand-over.
///
/// A plan starts at the state measured when its solve began (t_s); it
/// arrives at t_h >= t_s, when the loop is following the previous plan (or
/// holding). At t_h the two differ by
///   dq = q_prev(t_h) - q_next(t_h),   dqd = qd_prev(t_h) - qd_next(t_h),
/// usually by the tracking error. The follower then gives, for
/// s = (t - t_h) / T in [0, 1] (T the blend time),
///   q_d(t)   = q_next(t) + dq h00(s) + dqd T h10(s)
///   qd_d(t)  = qd_next(t) + dq h00'(s) / T + dqd h10'(s)
///   qdd_d(t) = qdd_next(t) + dq h00''(s) / T^2 + dqd h10''(s) / T
/// with the cubic Hermite bases h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s:
/// at s = 0 the correction is (dq, dqd), so q_d and qd_d are continuous;
/// at s = 1 it and its rate are zero, so from t_h + T on the follower gives
/// the new plan exactly. qdd_d steps at t_h (by the two plans' difference
/// and 6 dq / T^2 - 4 dqd / T) and at t_h + T (by 6 dq / T^2 + 2 dqd / T):
/// the same smoothness as the plans themselves, whose qdd steps at every
/// node (a double integrator's). A quintic blend, continuous in qdd too,
/// was tried: its acceleration peaks saturated the PUMA demo's joints on 50
/// ticks (the cubic on none). Before any plan it holds the pose it was
/// started at.
///
/// Fixed size, no allocation, noexcept: used on the loop's thread.
/// Units: t s, q rad, qd rad/s, qdd rad/s^2.

#include "planner/plan.hpp"

namespace rrr::planner {

class PlanFollower {
 public:
  PlanFollower() = default;
  /// Holds q (at rest) until the first hand-over; `blend_s` is T (> 0).
  PlanFollower(const JointVector& q_hold, double blend_s) noexcept : blend_s_(blend_s > 0 ? blend_s : 1e-3) {
    plan_.dof = static_cast<int>(q_hold.size());
    plan_.horizon = 0;
    plan_.q.col(0).head(q_hold.size()) = q_hold;
  }

  /// Holds q (at rest) from now until the next hand-over, forgetting the
  /// plan: how the loop stops when the plan it follows would collide with
  /// spheres that came since. qd_d steps to 0 here.
  void hold(const JointVector& q_hold) noexcept {
    plan_.dof = static_cast<int>(q_hold.size());
    plan_.horizon = 0;
    plan_.q.col(0).head(q_hold.size()) = q_hold;
    plan_.qd.col(0).setZero();
    blending_ = false;
  }

  /// Switches to `next` at time t (s), blending from what was followed at t.
  void hand_over(const Plan& next, double t) noexcept { hand_over_from(sample(t), next, t); }

  /// Switches to `next` at time t (s), blending from `before` (q, qd at t):
  /// how the loop takes the arm back from a trajectory for a new planner
  /// goal, continuous in q_d and qd_d.
  void hand_over_from(const PlanPoint& before, const Plan& next, double t) noexcept {
    plan_.assign_used(next);
    const PlanPoint after = plan_.sample(t);
    dq_ = before.q - after.q;
    dqd_ = before.qd - after.qd;
    t_handover_ = t;
    blending_ = true;
    ++hand_overs_;
  }

  /// The desired motion at time t (s).
  PlanPoint sample(double t) const noexcept {
    PlanPoint p = plan_.sample(t);
    if (!blending_) return p;
    const double T = blend_s_;
    const double s = (t - t_handover_) / T;
    if (!(s < 1.0)) return p;  // the blend is over: the plan exactly
    const double u = s < 0.0 ? 0.0 : s;
    const double h00 = (2 * u - 3) * u * u + 1, h10 = ((u - 2) * u + 1) * u;
    const double h00d = 6 * u * u - 6 * u, h10d = (3 * u - 4) * u + 1;
    const double h00dd = 12 * u - 6, h10dd = 6 * u - 4;
    p.q += h00 * dq_ + (T * h10) * dqd_;
    p.qd += (h00d / T) * dq_ + h10d * dqd_;
    p.qdd += (h00dd / (T * T)) * dq_ + (h10dd / T) * dqd_;
    return p;
  }

  bool has_plan() const noexcept { return !plan_.empty(); }
  const Plan& plan() const noexcept { return plan_; }
  long hand_overs() const noexcept { return hand_overs_; }
  double blend_s() const noexcept { return blend_s_; }

 private:
  Plan plan_;
  JointVector dq_, dqd_;
  double t_handover_ = 0.0;
  double blend_s_ = 0.05;
  bool blending_ = false;
  long hand_overs_ = 0;
};

}  // namespace rrr::planner
