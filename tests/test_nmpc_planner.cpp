// The NMPC planner's solves (controller/planner): solved plans checked with
// core's own inverse dynamics and forward kinematics, never with the
// planner's expressions. CasADi loads its solvers with dlopen(RTLD_DEEPBIND),
// which AddressSanitizer cannot run: this binary's label (planner) is left
// out of the sanitizer build (tests/run_sanitized.sh).
#include <catch2/catch.hpp>

#include <random>

#include "core/arm_model.hpp"
#include "core/robot_description.hpp"
#include "planner/nmpc_planner.hpp"

using namespace rrr;
using namespace rrr::planner;

namespace {

/// The smallest distance between sphere (c, r) and the arm's capsules
/// (radius r_link around each segment between consecutive frame origins of
/// core's model) and the tool sphere, by sampling each segment at 200
/// points: independent of the planner's closed-form segment distance.
double sampled_clearance(const ArmModel& model, const JointVector& q, const Eigen::Vector3d& c, double r,
                         const std::vector<std::pair<int, int>>& segments, const std::vector<double>& r_link,
                         double r_tool) {
  const FrameOrigins f = model.frame_origins(q);
  double best = (f.p[f.count - 1] - c).norm() - r_tool - r;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Eigen::Vector3d a = f.p[segments[s].first], b = f.p[segments[s].second];
    for (int i = 0; i <= 200; ++i) {
      const Eigen::Vector3d p = a + (b - a) * (i / 200.0);
      best = std::min(best, (p - c).norm() - r_link[s] - r);
    }
  }
  return best;
}

struct RrrScenario {
  RobotDescription arm = rrr_description();
  JointVector q0 = (JointVector(3) << -0.3, 0.2, 0.0).finished();
  JointVector goal = (JointVector(3) << 1.2, 1.9, 0.5).finished();
  // On the way of the straight joint-space motion: the forearm sweeps it.
  SphereObstacle sphere{Eigen::Vector3d(0.45, 0.45, 0.0), 0.08, Eigen::Vector3d::Zero()};
};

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
  CHECK(rep.full_convergence);
  // The first node is the measured state, exactly.
  CHECK((plan.q.col(0).head(3) - sc.q0).norm() < 1e-8);
  CHECK(plan.qd.col(0).head(3).norm() < 1e-8);
  CHECK(plan.qd.col(plan.horizon).head(3).norm() == Approx(0.0).margin(1e-8));  // the terminal set
  const auto model = make_arm_model(sc.arm);
  double worst_clearance = INFINITY;
  for (int k = 0; k < plan.horizon; ++k) {
    const PlanPoint node = plan.sample(k * plan.dt);
    const JointVector tau = model->inverse_dynamics(node.q, node.qd, node.qdd);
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
  const auto model = make_arm_model(sc.arm);
  double worst = INFINITY;
  for (int i = 0; i <= 10 * plan.horizon; ++i)
    worst = std::min(worst, sampled_clearance(*model, plan.sample(i * plan.dt / 10).q, sc.sphere.center,
                                              sc.sphere.radius, planner.segments(), planner.segment_radii(),
                                              s.tool_radius));
  CHECK(worst < 0.0);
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
    CHECK_FALSE(rep.full_convergence);
    CHECK(rep.iterations == 1);
    CHECK(plan.t0 == t);
    CHECK((plan.q.col(0).head(3) - q).norm() < 1e-8);  // x_0 is a bound: the QP keeps it to its tolerance
    CHECK(plan.qd.col(plan.horizon).head(3).norm() == Approx(0.0).margin(1e-8));
    CHECK(rep.dynamics_violation < 1e-6);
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
  const auto model = make_arm_model(sc.arm);
  double worst = INFINITY;
  for (int i = 0; i <= 10 * plan.horizon; ++i)
    worst = std::min(worst, sampled_clearance(*model, plan.sample(i * plan.dt / 10).q, sc.sphere.center,
                                              sc.sphere.radius, penalty.segments(), penalty.segment_radii(),
                                              s.tool_radius));
  INFO("worst sampled clearance " << worst << " m, reported " << rep.min_clearance_m << " m");
  CHECK(worst < 0.0);
  CHECK(rep.min_clearance_m < 0.0);  // and the report says so (at its checked points only: -0.03 m against -0.12 m)
}
