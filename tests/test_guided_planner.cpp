// GuidedPlanner (planner/guided_planner.hpp): the sample rrr_model plan and
// rrr_control's planner thread both run. Its spheres are given at t = 0 and
// moved to each solve's time; the guide is planned once, at the first solve.
// Checked with the test's own drawing of the RRR (rrr_drawing.hpp).
// CasADi's solvers: label planner, not under AddressSanitizer.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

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

namespace {
// The smallest clearance (m) by the test's drawing between a joint-space
// path (straight segments, 100 points each) and the circle (cx, cy, r).
double drawn_path_clearance(const std::vector<JointVector>& w, double cx, double cy, double r) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < w.size(); ++i)
    for (int k = 0; k <= 100; ++k) {
      const JointVector q = w[i] + (k / 100.0) * (w[i + 1] - w[i]);
      best = std::min(best, rrr_sampled_clearance(q[0], q[1], cx, cy, r));
    }
  return best;
}
}  // namespace

TEST_CASE("a sphere that moves onto the guide's path ahead has the guide planned again around it, at most once a "
          "second",
          "[planner]") {
  // The straight joint-space move from q0 to the goal is free at t = 0. At
  // its middle configuration (0.45, 1.05, 0.25) the forearm's midpoint is at
  // (0.447, 0.326) m by the drawing; a sphere of 0.05 m starts 1 m beyond it
  // in x, out of the arm's 0.75 m reach, and arrives there at 0.5 m/s at t = 2 s.
  const JointVector q0 = (JointVector(3) << -0.3, 0.2, 0.0).finished();
  const JointVector goal = (JointVector(3) << 1.2, 1.9, 0.5).finished();
  const double mx = 0.4 * std::cos(0.45) + 0.175 * std::cos(1.05), my = 0.4 * std::sin(0.45) + 0.175 * std::sin(1.05);
  const SphereObstacle sphere{Eigen::Vector3d(mx + 1.0, my, 0.0), 0.05, Eigen::Vector3d(-0.5, 0.0, 0.0)};
  auto x_at = [&](double t) { return mx + 1.0 - 0.5 * t; };
  GuidedPlanner planner(rrr_description(), PlannerSettings{}, /*use_guide=*/true);
  Plan plan;
  (void)planner.solve(0.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  REQUIRE(planner.guide().found);
  const std::vector<JointVector> first = planner.guide().waypoints;
  CHECK(drawn_path_clearance(first, x_at(0.0), my, 0.05) > 0.5);
  // Where the sphere is at t = 2 s, the first guide passes through it (the premise).
  REQUIRE(drawn_path_clearance(first, x_at(2.0), my, 0.05) < 0.0);
  // At 0.5 s: within a second of the last search, not checked. At 1 s the
  // sphere (at x = 0.947 m) is out of reach still: the path ahead is clear.
  (void)planner.solve(0.5, q0, JointVector::Zero(3), goal, {sphere}, plan);
  (void)planner.solve(1.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  CHECK(planner.guide_plans() == 1);
  CHECK(planner.guide_blocked_replans() == 0);
  // At 2 s it is on the path ahead: planned again, around where it is then.
  (void)planner.solve(2.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  CHECK(planner.guide_blocked_replans() == 1);
  CHECK(planner.guide_plans() == 2);
  REQUIRE(planner.guide().found);
  const double around = drawn_path_clearance(planner.guide().waypoints, x_at(2.0), my, 0.05);
  INFO("the new guide's clearance from the sphere at t = 2 s, by the drawing: " << around << " m");
  CHECK(around > 0.015);  // the guide keeps 0.05 m (or its 0.02 m fallback); the drawing samples to 1 mm
  CHECK(planner.guide().waypoints.front() == q0);
  // The sphere moves on across the new guide (by the drawing, from about
  // 2.2 s), but no search runs until 3 s, a second after the last.
  REQUIRE(drawn_path_clearance(planner.guide().waypoints, x_at(2.5), my, 0.05) < 0.0);
  (void)planner.solve(2.5, q0, JointVector::Zero(3), goal, {sphere}, plan);
  CHECK(planner.guide_plans() == 2);
  (void)planner.solve(3.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  CHECK(planner.guide_plans() == 3);
  CHECK(planner.guide_blocked_replans() == 2);
}

TEST_CASE("a search that finds nothing while a sphere passes over the goal keeps the guide, and is tried again a "
          "second later",
          "[planner]") {
  // A sphere of 0.05 m crosses the goal's forearm midpoint (by the drawing)
  // at t = 2 s, moving at 0.5 m/s along x from 1 m beyond it: out of reach at
  // t = 0, over the goal at 2 s (no path can end there), 0.5 m past it at 3 s.
  const JointVector q0 = (JointVector(3) << -0.3, 0.2, 0.0).finished();
  const JointVector goal = (JointVector(3) << 1.2, 1.9, 0.5).finished();
  const double gx = 0.4 * std::cos(1.2) + 0.175 * std::cos(1.9), gy = 0.4 * std::sin(1.2) + 0.175 * std::sin(1.9);
  const SphereObstacle sphere{Eigen::Vector3d(gx + 1.0, gy, 0.0), 0.05, Eigen::Vector3d(-0.5, 0.0, 0.0)};
  REQUIRE(rrr_sampled_clearance(goal[0], goal[1], gx, gy, 0.05) < 0.0);           // over the goal at 2 s
  REQUIRE(rrr_sampled_clearance(goal[0], goal[1], gx - 0.5, gy, 0.05) > 0.05);   // clear of it at 3 s
  GuidedPlanner planner(rrr_description(), PlannerSettings{}, /*use_guide=*/true);
  Plan plan;
  (void)planner.solve(0.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  REQUIRE(planner.guide().found);
  const JointVector first_target = planner.last_target();
  CHECK(first_target != goal);  // a sub-goal 0.8 rad along the guide
  (void)planner.solve(2.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  CHECK(planner.guide_plans() == 2);
  INFO(planner.guide().status);
  CHECK_FALSE(planner.guide().found);
  // The guide being followed is kept: the same sub-goal, not the bare goal.
  CHECK(planner.following_guide());
  CHECK(planner.last_target() == first_target);
  (void)planner.solve(2.5, q0, JointVector::Zero(3), goal, {sphere}, plan);
  CHECK(planner.guide_plans() == 2);
  (void)planner.solve(3.0, q0, JointVector::Zero(3), goal, {sphere}, plan);
  CHECK(planner.guide_plans() == 3);
  CHECK(planner.guide().found);
  CHECK(planner.following_guide());
}
