// PlanFollower (planner/plan_follower.hpp): what the loop follows when the
// planner drives it. Checked against the plans' own closed form and against
// finite differences of the follower's q, never its blend formula.
#include <catch2/catch.hpp>

#include <cmath>

#include "planner/plan_follower.hpp"

using namespace rrr;
using namespace rrr::planner;

namespace {

/// A plan of constant acceleration a (rad/s^2) from (q0, qd0) at t0, N
/// intervals of dt, each joint the same: its nodes follow the closed form
/// q = q0 + qd0 s + a s^2 / 2, qd = qd0 + a s.
Plan constant_acceleration_plan(int dof, double t0, double q0, double qd0, double a, int N = 20, double dt = 0.05) {
  Plan p;
  p.dof = dof;
  p.horizon = N;
  p.t0 = t0;
  p.dt = dt;
  for (int k = 0; k <= N; ++k) {
    const double s = k * dt;
    for (int j = 0; j < dof; ++j) {
      p.q(j, k) = q0 + qd0 * s + 0.5 * a * s * s;
      p.qd(j, k) = qd0 + a * s;
      p.qdd(j, k) = k < N ? a : 0.0;
    }
  }
  return p;
}

}  // namespace

TEST_CASE("before any plan the follower holds its start pose at rest", "[planner_model]") {
  JointVector q0(3);
  q0 << 0.1, -0.2, 0.3;
  const PlanFollower f(q0, 0.05);
  for (double t : {0.0, 0.5, 10.0}) {
    const PlanPoint p = f.sample(t);
    CHECK(p.q == q0);
    CHECK(p.qd.cwiseAbs().maxCoeff() == 0.0);
    CHECK(p.qdd.cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK_FALSE(f.has_plan());
}

TEST_CASE("a hand-over keeps the desired q and qd continuous, and after the blend gives the new plan exactly",
          "[planner_model]") {
  // Following plan A (from rest, accelerating at 2 rad/s^2); at t_h = 0.37 s
  // plan B arrives, started at t = 0.35 s from a state 0.01 rad and 0.1
  // rad/s away from A's (what tracking error does), accelerating at -1.
  const double T = 0.05, th = 0.37;
  PlanFollower f(JointVector::Zero(3), T);
  const Plan a = constant_acceleration_plan(3, 0.0, 0.0, 0.0, 2.0);
  f.hand_over(a, 0.0);  // from rest at 0 to a plan at rest at 0: nothing to blend
  const Plan b = constant_acceleration_plan(3, 0.35, 0.35 * 0.35 + 0.01, 2.0 * 0.35 + 0.1, -1.0);
  const PlanPoint before = f.sample(th);
  // A's closed form at t_h, not the follower's formula.
  CHECK(before.q[0] == Approx(th * th).margin(1e-14));
  CHECK(before.qd[0] == Approx(2.0 * th).margin(1e-14));
  f.hand_over(b, th);
  const PlanPoint after = f.sample(th);
  for (int j = 0; j < 3; ++j) {
    CHECK(after.q[j] == Approx(before.q[j]).margin(1e-14));    // continuous q
    CHECK(after.qd[j] == Approx(before.qd[j]).margin(1e-14));  // continuous qd
  }
  // The follower's qd and qdd are the derivatives of its q (central
  // differences, h = 1e-5 s: truncation ~1e-10, rounding ~1e-11), inside the blend.
  const double h = 1e-5;
  for (double t : {th + 0.005, th + 0.02, th + 0.045}) {
    const PlanPoint m = f.sample(t - h), p = f.sample(t), n = f.sample(t + h);
    CHECK(p.qd[0] == Approx((n.q[0] - m.q[0]) / (2 * h)).margin(1e-8));
    CHECK(p.qdd[0] == Approx((n.qd[0] - m.qd[0]) / (2 * h)).margin(1e-6));
  }
  // From t_h + T on: plan B exactly, its own closed form.
  for (double t : {th + T, th + 0.1, 0.9}) {
    const double s = t - 0.35;
    const PlanPoint p = f.sample(t);
    CHECK(p.q[1] == Approx(0.35 * 0.35 + 0.01 + (0.8) * s - 0.5 * s * s).margin(1e-12));
    CHECK(p.qd[1] == Approx(0.8 - s).margin(1e-12));
  }
  CHECK(f.hand_overs() == 2);
}

TEST_CASE("assign_used copies a plan's nodes in use: it samples as the plan it copies, over storage that held a longer one",
          "[planner_model]") {
  Plan longer = constant_acceleration_plan(6, 0.0, 0.3, -0.2, 1.5, 60, 0.02);  // 6 joints, 60 intervals
  const Plan next = constant_acceleration_plan(3, 1.0, -0.4, 0.5, -2.0, 20, 0.05);
  longer.assign_used(next);
  CHECK(longer.dof == 3);
  CHECK(longer.horizon == 20);
  for (double t = 0.9; t < 2.2; t += 0.013) {
    const PlanPoint a = longer.sample(t), b = next.sample(t);
    REQUIRE(a.q.size() == 3);
    for (int j = 0; j < 3; ++j) {
      REQUIRE(a.q[j] == b.q[j]);
      REQUIRE(a.qd[j] == b.qd[j]);
      REQUIRE(a.qdd[j] == b.qdd[j]);
    }
  }
}

TEST_CASE("after a plan's last node the follower holds its end at rest", "[planner_model]") {
  PlanFollower f(JointVector::Zero(2), 0.05);
  Plan p = constant_acceleration_plan(2, 0.0, 0.5, 0.0, 0.0, 4, 0.05);  // at rest at 0.5 rad
  f.hand_over(p, 0.0);
  const PlanPoint end = f.sample(5.0);
  CHECK(end.q[0] == Approx(0.5).margin(1e-15));
  CHECK(end.qd[0] == 0.0);
  CHECK(end.qdd[0] == 0.0);
}
