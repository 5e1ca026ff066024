// The NMPC planner's solves (controller/planner): solved plans checked with
// core's own inverse dynamics and forward kinematics, never with the
// planner's expressions. CasADi loads its solvers with dlopen(RTLD_DEEPBIND),
// which AddressSanitizer cannot run: this binary's label (planner) is left
// out of the sanitizer build (tests/run_sanitized.sh).
#include <catch2/catch.hpp>

#include <random>

#include "core/arm_model.hpp"
#include "core/robot_description.hpp"
#include "planner/capsule_clearance.hpp"
#include "planner/nmpc_planner.hpp"
#include "sampled_clearance.hpp"

using namespace rrr;
using namespace rrr::planner;
using rrr::test::sampled_clearance;

namespace {

struct RrrScenario {
  RobotDescription arm = rrr_description();
  JointVector q0 = (JointVector(3) << -0.3, 0.2, 0.0).finished();
  JointVector goal = (JointVector(3) << 1.2, 1.9, 0.5).finished();
  // On the way of the straight joint-space motion: the forearm sweeps it.
  SphereObstacle sphere{Eigen::Vector3d(0.45, 0.45, 0.0), 0.08, Eigen::Vector3d::Zero()};
};

/// The worst sampled clearance (m) between `sphere` and the arm along the
/// whole plan, ten points per interval.
double worst_clearance_along(const Plan& plan, const ArmModel& model, const NmpcPlanner& planner,
                             const SphereObstacle& sphere) {
  double worst = INFINITY;
  for (int i = 0; i <= 10 * plan.horizon; ++i)
    worst = std::min(worst, sampled_clearance(model, plan.sample(plan.t0 + i * plan.dt / 10).q, sphere.center,
                                              sphere.radius, planner.segments(), planner.segment_radii(),
                                              planner.settings().tool_radius));
  return worst;
}

}  // namespace

TEST_CASE("a converged RRR plan keeps its torque, joint and rate limits and clears the sphere, by core's models",
          "[planner]") {
  const RrrScenario sc;
  PlannerSettings s;
  s.solve_mode = SolveMode::kFullConvergence;
  NmpcPlanner planner(sc.arm, s);
  Plan plan;
  const SolveReport rep = planner.solve(0.0, sc.q0, JointVector::Zero(3), sc.goal, {sc.sphere}, plan);
  INFO(rep.status);
  REQUIRE(rep.accepted);
  // The first node is the measured state (a bound: to the QP's tolerance).
  CHECK((plan.q.col(0).head(3) - sc.q0).norm() < 1e-8);
  CHECK(plan.qd.col(0).head(3).norm() < 1e-8);
  CHECK(plan.qd.col(plan.horizon).head(3).norm() == Approx(0.0).margin(1e-8));  // the terminal set
  const auto model = make_arm_model(sc.arm);
  double worst_clearance = INFINITY;
  for (int k = 0; k < plan.horizon; ++k) {
    // Node k and the acceleration of interval k, as stored.
    const JointVector tau = model->inverse_dynamics(plan.q.col(k).head(3), plan.qd.col(k).head(3),
                                                    plan.qdd.col(k).head(3));
    for (int j = 0; j < 3; ++j) CHECK(std::abs(tau[j]) <= sc.arm.joints[j].tau_max * (1 + 1e-6));
    // Ten points per interval, between the planner's own checked points too.
    for (int i = 0; i < 10; ++i) {
      const PlanPoint p = plan.sample((k + i / 10.0) * plan.dt);
      for (int j = 0; j < 3; ++j) {
        CHECK(p.q[j] >= sc.arm.joints[j].q_min);
        CHECK(p.q[j] <= sc.arm.joints[j].q_max);
        CHECK(std::abs(p.qd[j]) <= sc.arm.joints[j].qd_max * (1 + 1e-9));
      }
      worst_clearance = std::min(worst_clearance,
                                 sampled_clearance(*model, p.q, sc.sphere.center, sc.sphere.radius, planner.segments(),
                                                   planner.segment_radii(), s.tool_radius));
    }
  }
  INFO("worst sampled clearance " << worst_clearance << " m; planner's min over its points " << rep.min_clearance_m);
  CHECK(worst_clearance > 0.0);
  // The checked points keep the margin (to the solver's tolerance).
  CHECK(rep.min_clearance_m >= s.clearance_margin - 1e-6);
}

TEST_CASE("without the sphere in the problem the same plan would pass through it: the constraint is what keeps clear",
          "[planner]") {
  const RrrScenario sc;
  PlannerSettings s;
  s.solve_mode = SolveMode::kFullConvergence;
  NmpcPlanner planner(sc.arm, s);
  Plan plan;
  const SolveReport rep = planner.solve(0.0, sc.q0, JointVector::Zero(3), sc.goal, {}, plan);
  REQUIRE(rep.accepted);
  CHECK(worst_clearance_along(plan, *make_arm_model(sc.arm), planner, sc.sphere) < 0.0);
}

TEST_CASE("real-time iterations start at the measured state, take one SQP step each and keep the terminal set",
          "[planner]") {
  const RrrScenario sc;
  NmpcPlanner planner(sc.arm, PlannerSettings{});
  Plan plan;
  SolveReport rep = planner.solve(0.0, sc.q0, JointVector::Zero(3), sc.goal, {sc.sphere}, plan);
  REQUIRE(rep.accepted);
  CHECK(rep.full_convergence);  // the first solve
  double t = 0.0;
  for (int k = 0; k < 10; ++k) {
    const PlanPoint next = plan.sample(t + 0.05);
    t += 0.05;
    // A measured state a little off the plan, as tracking leaves it.
    const JointVector q = next.q + JointVector::Constant(3, 1e-4), qd = next.qd;
    rep = planner.solve(t, q, qd, sc.goal, {sc.sphere}, plan);
    INFO("sample " << k << ": " << rep.status);
    REQUIRE(rep.accepted);
    CHECK(rep.iterations == 1);
    CHECK((plan.q.col(0).head(3) - q).norm() < 1e-8);  // x_0 is a bound: the QP keeps it to its tolerance
    CHECK(plan.qd.col(plan.horizon).head(3).norm() == Approx(0.0).margin(1e-8));
  }
}

TEST_CASE("the planner refuses bad input with a reason and keeps the last plan", "[planner]") {
  const RrrScenario sc;
  NmpcPlanner planner(sc.arm, PlannerSettings{});
  Plan plan;
  REQUIRE(planner.solve(0.0, sc.q0, JointVector::Zero(3), sc.goal, {sc.sphere}, plan).accepted);
  const Plan kept = plan;
  JointVector nan_goal = sc.goal;
  nan_goal[1] = NAN;
  SolveReport rep = planner.solve(0.05, sc.q0, JointVector::Zero(3), nan_goal, {sc.sphere}, plan);
  CHECK_FALSE(rep.accepted);
  CHECK_THAT(rep.status, Catch::Contains("finite"));
  SphereObstacle bad = sc.sphere;
  bad.radius = -0.1;
  rep = planner.solve(0.05, sc.q0, JointVector::Zero(3), sc.goal, {bad}, plan);
  CHECK_FALSE(rep.accepted);
  CHECK_THAT(rep.status, Catch::Contains("obstacle 0") && Catch::Contains("radius"));
  rep = planner.solve(0.05, sc.q0, JointVector::Zero(3), sc.goal, std::vector<SphereObstacle>(4, sc.sphere), plan);
  CHECK_FALSE(rep.accepted);
  CHECK_THAT(rep.status, Catch::Contains("max_obstacles"));
  JointVector nan_rate = JointVector::Zero(3);
  nan_rate[0] = NAN;
  rep = planner.solve(0.05, sc.q0, nan_rate, sc.goal, {sc.sphere}, plan);
  CHECK_FALSE(rep.accepted);
  CHECK_THAT(rep.status, Catch::Contains("finite"));
  rep = planner.solve(0.05, JointVector::Zero(2), JointVector::Zero(2), sc.goal, {sc.sphere}, plan);
  CHECK_FALSE(rep.accepted);
  CHECK_THAT(rep.status, Catch::Contains("3 finite values"));
  JointVector far_goal = sc.goal;
  far_goal[1] = 4.0;  // the elbow's limit is 3.2 rad
  rep = planner.solve(0.05, sc.q0, JointVector::Zero(3), far_goal, {sc.sphere}, plan);
  CHECK_FALSE(rep.accepted);
  CHECK_THAT(rep.status, Catch::Contains("goal of joint 2 is outside its limits"));
  CHECK(plan.t0 == kept.t0);
  CHECK(plan.q == kept.q);

  PlannerSettings s;
  s.horizon = 0;
  CHECK_THROWS_WITH(NmpcPlanner(sc.arm, s), Catch::Contains("planner.horizon"));
  s = PlannerSettings{};
  s.link_radius = {0.05, 0.05, 0.05};
  CHECK_THROWS_WITH(NmpcPlanner(sc.arm, s), Catch::Contains("2 link segments"));
  s = PlannerSettings{};
  s.qp_solver = "gurobi";
  CHECK_THROWS_WITH(NmpcPlanner(sc.arm, s), Catch::Contains("planner.qp_solver"));
}

TEST_CASE("penalty mode has no clearance rows, and on the same move passes through the sphere that the constraint clears",
          "[planner]") {
  // The seed author's finding ("the end effector passed through the
  // obstacle in some trials"): from the same cold start, the penalty's
  // gradient is zero until a checked point is already inside, and deep
  // inside it no longer points back out.
  const RrrScenario sc;
  NmpcPlanner constrained(sc.arm, PlannerSettings{});
  PlannerSettings s;
  s.obstacle_mode = ObstacleMode::kPenalty;
  s.solve_mode = SolveMode::kFullConvergence;
  s.w_penalty = 1e6;
  NmpcPlanner penalty(sc.arm, s);
  // Per interval: 6 continuity rows and 3 torque rows, plus in constraint
  // mode 18 clearance rows (2 points x 3 bodies x 3 slots).
  CHECK(penalty.constraints() == 20 * 9);
  CHECK(constrained.constraints() == 20 * (9 + 18));
  Plan plan;
  const SolveReport rep = penalty.solve(0.0, sc.q0, JointVector::Zero(3), sc.goal, {sc.sphere}, plan);
  REQUIRE(rep.accepted);  // a penalty is not a constraint: the overlap does not refuse the plan
  const double worst = worst_clearance_along(plan, *make_arm_model(sc.arm), penalty, sc.sphere);
  INFO("worst sampled clearance " << worst << " m, reported " << rep.min_clearance_m << " m");
  CHECK(worst < 0.0);
  CHECK(rep.min_clearance_m < 0.0);  // and the report says so (at its checked points only: -0.03 m against -0.12 m)
}

TEST_CASE("a torque limit the move needs binds: core's inverse dynamics of the plan reaches it and stays within",
          "[planner]") {
  // The shoulder limited to 5 N m (holding the arm out takes 3.5 N m): a
  // fast move of the shoulder needs more, so the limit is active.
  RobotDescription arm = rrr_description();
  arm.joints[0].tau_max = 5.0;
  PlannerSettings s;
  s.solve_mode = SolveMode::kFullConvergence;
  NmpcPlanner planner(arm, s);
  Plan plan;
  const JointVector q0 = (JointVector(3) << 0.0, 0.0, 0.0).finished();
  const JointVector goal = (JointVector(3) << 1.5, 0.0, 0.0).finished();
  const SolveReport rep = planner.solve(0.0, q0, JointVector::Zero(3), goal, {}, plan);
  INFO(rep.status);
  REQUIRE(rep.accepted);
  const auto model = make_arm_model(arm);
  double peak = 0.0;
  for (int k = 0; k < plan.horizon; ++k) {
    const JointVector tau = model->inverse_dynamics(plan.q.col(k).head(3), plan.qd.col(k).head(3),
                                                    plan.qdd.col(k).head(3));
    peak = std::max(peak, std::abs(tau[0]));
  }
  INFO("peak shoulder torque " << peak << " N m");
  CHECK(peak <= 5.0 * (1 + 1e-6));
  CHECK(peak >= 0.99 * 5.0);
}

TEST_CASE("the shifted warm start: one real-time iteration lands near the converged plan from the same state",
          "[planner]") {
  const RrrScenario sc;
  NmpcPlanner rti(sc.arm, PlannerSettings{});
  PlannerSettings full_settings;
  full_settings.solve_mode = SolveMode::kFullConvergence;
  NmpcPlanner full(sc.arm, full_settings);
  Plan plan, reference;
  REQUIRE(rti.solve(0.0, sc.q0, JointVector::Zero(3), sc.goal, {sc.sphere}, plan).accepted);
  double worst = 0.0;
  for (int k = 1; k <= 5; ++k) {
    const PlanPoint next = plan.sample(k * 0.05);
    REQUIRE(rti.solve(k * 0.05, next.q, next.qd, sc.goal, {sc.sphere}, plan).accepted);
    full.reset();
    REQUIRE(full.solve(k * 0.05, next.q, next.qd, sc.goal, {sc.sphere}, reference).accepted);
    worst = std::max(worst, (plan.q - reference.q).cwiseAbs().maxCoeff());
  }
  INFO("largest node difference from the converged plan: " << worst << " rad");
  CHECK(worst < 1e-4);  // measured 5.3e-6 rad
}

TEST_CASE("a linear least-squares problem (no sphere, torque limits slack): one real-time iteration reaches sqpmethod's optimum",
          "[planner]") {
  // The cost is |R(w)|^2 with R linear in w, the double integrator's
  // continuity and the bounds are linear: a Gauss-Newton step from any start
  // solves the problem exactly, so a real-time iteration after a change of
  // goal must land on what CasADi's sqpmethod converges to.
  const RobotDescription arm = rrr_description();
  const JointVector q0 = (JointVector(3) << 0.4, 0.9, 0.2).finished();
  const JointVector goal = (JointVector(3) << 0.5, 0.8, 0.3).finished();
  NmpcPlanner rti(arm, PlannerSettings{});
  PlannerSettings full_settings;
  full_settings.solve_mode = SolveMode::kFullConvergence;
  NmpcPlanner full(arm, full_settings);
  Plan plan, reference;
  REQUIRE(rti.solve(0.0, q0, JointVector::Zero(3), q0, {}, plan).accepted);  // cold, at rest on its goal
  // The next state jumps off the warm start (x_0 is the measured state, the
  // shifted guess still rests at q0): the continuity rows start with a gap,
  // which the step must close, and the goal is new.
  const JointVector q1 = q0 + (JointVector(3) << 0.02, -0.01, 0.015).finished();
  const JointVector qd1 = (JointVector(3) << 0.05, -0.04, 0.0).finished();
  const SolveReport rep = rti.solve(0.0, q1, qd1, goal, {}, plan);
  INFO(rep.status);
  REQUIRE(rep.accepted);
  REQUIRE_FALSE(rep.full_convergence);
  CHECK(rep.status == "real-time iteration (QP: SOLVER_RET_SUCCESS, return status 0)");
  const SolveReport ref = full.solve(0.0, q1, qd1, goal, {}, reference);
  INFO("sqpmethod: " << ref.status << ", " << ref.iterations << " iterations");
  REQUIRE(ref.accepted);  // it may stop on a vanishing step (Search_Direction_Becomes_Too_Small)
  const double dq = (plan.q - reference.q).cwiseAbs().maxCoeff();
  const double dqd = (plan.qd - reference.qd).cwiseAbs().maxCoeff();
  INFO("largest difference from the converged plan: " << dq << " rad, " << dqd << " rad/s");
  CHECK(dq < 1e-6);  // measured 4.0e-9 rad and 8.2e-8 rad/s
  CHECK(dqd < 1e-6);
  CHECK((plan.q.col(plan.horizon) - reference.q.col(reference.horizon)).norm() < 1e-6);
}

TEST_CASE("a goal is blocked within the clearance margin of a sphere that does not move, not beyond it, and never by a "
          "moving one",
          "[planner]") {
  // The RRR at q = (45 deg, 45 deg, 0): both links lie along the diagonal,
  // the forearm from 0.4 m to 0.75 m. A sphere of 0.08 m centred d off the
  // diagonal beside the forearm's middle (0.575 m along it) clears the
  // 0.05 m forearm capsule by d - 0.13 m; the upper arm and the tool are
  // farther (their nearest points are 0.175 m along the diagonal away).
  const RobotDescription arm = rrr_description();
  NmpcPlanner planner(arm, PlannerSettings{});
  const auto model = make_arm_model(arm);
  const double a = std::atan2(1.0, 1.0);
  const JointVector goal = (JointVector(3) << a, a, 0.0).finished();
  const Eigen::Vector3d along(std::cos(a), std::sin(a), 0.0), across(-std::sin(a), std::cos(a), 0.0);
  auto blocked = [&](double d, Eigen::Vector3d velocity) {
    const SphereObstacle s{0.575 * along + d * across, 0.08, velocity};
    return goal_blocked_by(model->frame_origins(goal), planner.segments(), planner.segment_radii(),
                           planner.settings().tool_radius, {s}, 0.0, planner.settings().clearance_margin);
  };
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  REQUIRE(planner.settings().clearance_margin == 0.02);
  const auto inside = blocked(0.0, still), within = blocked(0.14, still), beyond = blocked(0.16, still);
  REQUIRE(inside);
  CHECK_THAT(*inside, Catch::StartsWith("the goal puts the arm -0.130 m from obstacle 1"));
  REQUIRE(within);  // clearance 0.010 m: outside the sphere, inside the margin
  CHECK_THAT(*within, Catch::StartsWith("the goal puts the arm 0.010 m from obstacle 1"));
  CHECK_FALSE(beyond);  // 0.030 m
  CHECK_FALSE(blocked(0.0, Eigen::Vector3d(0.0, 0.0, 0.01)));  // moving: it passes on
}
