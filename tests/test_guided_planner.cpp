// GuidedPlanner (planner/guided_planner.hpp): the sample rrr_model plan and
// rrr_control's planner thread both run. Its spheres are given at t = 0 and
// moved to each solve's time; the guide is planned once, at the first solve.
// Checked with the test's own drawing of the RRR (rrr_drawing.hpp).
// CasADi's solvers: label planner, not under AddressSanitizer.
#include <catch2/catch.hpp>

#include <cmath>

#include "planner/guided_planner.hpp"
#include "rrr_drawing.hpp"

using namespace rrr;
using namespace rrr::planner;
using rrr::test::rrr_sampled_clearance;

TEST_CASE("a sphere moving towards the arm is kept clear of where it will be, not where it was", "[planner]") {
  // The RRR at rest at q = (0.5, 0.5, 0): its forearm crosses x = 0.5 m at
  // y = 0.273 m. A sphere of 0.05 m rises at 0.3 m/s along x = 0.5 m; at
  // t = 0 it is at y = -0.627 m, at the solve (t = 2 s) at y = -0.027 m,
  // 0.3 m below the forearm, and within the 1 s horizon it reaches it.
  const JointVector q = (JointVector(3) << 0.5, 0.5, 0.0).finished();
  SphereObstacle sphere{Eigen::Vector3d(0.5, -0.627, 0.0), 0.05, Eigen::Vector3d(0.0, 0.3, 0.0)};
  auto centre_y = [&](double t) { return sphere.center.y() + sphere.velocity.y() * t; };
  // Staying put collides before the horizon's end (by the test's drawing).
  CHECK(rrr_sampled_clearance(q[0], q[1], 0.5, centre_y(3.0), 0.05) < -0.05);
  CHECK(rrr_sampled_clearance(q[0], q[1], 0.5, centre_y(2.0), 0.05) > 0.15);
  PlannerSettings s;
  s.solve_mode = SolveMode::kFullConvergence;
  GuidedPlanner planner(rrr_description(), s, /*use_guide=*/false);
  Plan plan;
  const SolveReport r = planner.solve(2.0, q, JointVector::Zero(3), q, {sphere}, plan);
  INFO(r.status);
  REQUIRE(r.accepted);
  CHECK(plan.t0 == 2.0);
  // Along the plan, ten points per interval, against the sphere where it is then.
  double worst = INFINITY;
  for (int i = 0; i <= 10 * plan.horizon; ++i) {
    const double t = plan.t0 + i * plan.dt / 10;
    const PlanPoint p = plan.sample(t);
    worst = std::min(worst, rrr_sampled_clearance(p.q[0], p.q[1], 0.5, centre_y(t), 0.05));
  }
  WARN("worst clearance along the plan, against the moving sphere: " << worst << " m");
  // The constraint keeps 0.02 m at its checked points (2 per interval); between
  // them the arm and the sphere move. Measured 0.0200 m; bound: half the margin.
  CHECK(worst > 0.01);
}

TEST_CASE("the guide is planned once, from the first solve's state, around the spheres where they are then",
          "[planner]") {
  const JointVector q0 = (JointVector(3) << -0.3, 0.2, 0.0).finished();
  const JointVector goal = (JointVector(3) << 1.2, 1.9, 0.5).finished();
  const SphereObstacle sphere{Eigen::Vector3d(0.45, 0.45, 0.0), 0.08, Eigen::Vector3d::Zero()};
  GuidedPlanner planner(rrr_description(), PlannerSettings{}, /*use_guide=*/true);
  CHECK_FALSE(planner.guide_planned());
  Plan plan;
  (void)planner.solve(0.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  REQUIRE(planner.guide_planned());
  REQUIRE(planner.guide().found);
  const GuidePath first = planner.guide();
  CHECK(first.waypoints.front() == q0);
  CHECK(first.waypoints.back() == goal);
  (void)planner.solve(0.05, plan.sample(0.05).q, plan.sample(0.05).qd, goal, {sphere}, plan);
  CHECK(planner.guide().waypoints == first.waypoints);  // not planned again
  // A bad guide setting is named at construction.
  GuideSettings bad;
  bad.lookahead = -1.0;
  CHECK_THROWS_WITH(GuidedPlanner(rrr_description(), PlannerSettings{}, true, bad), Catch::Contains("lookahead"));
}
