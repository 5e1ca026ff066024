// The planner's global guide (controller/planner/guide_path.hpp): its paths
// checked densely with the test's own geometry, its refusals, its
// determinism, and how the follower's sub-goal moves along a hand-made path.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/arm_model.hpp"
#include "core/robot_description.hpp"
#include "planner/guide_path.hpp"
#include "rrr_drawing.hpp"
#include "sampled_clearance.hpp"

using namespace rrr;
using namespace rrr::planner;

namespace {

/// The RRR drawn by the test itself (rrr_drawing.hpp), at q.
double rrr_clearance(const JointVector& q, const Eigen::Vector3d& c, double r) {
  return rrr::test::rrr_sampled_clearance(q[0], q[1], c.x(), c.y(), r);
}

/// The smallest rrr_clearance along the polyline, every 1e-3 rad.
double dense_rrr_clearance(const std::vector<JointVector>& path, const Eigen::Vector3d& c, double r) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int steps = static_cast<int>(std::ceil((path[i + 1] - path[i]).norm() / 1e-3));
    for (int k = 0; k <= steps; ++k)
      best = std::min(best, rrr_clearance(path[i] + (path[i + 1] - path[i]) * (double(k) / steps), c, r));
  }
  return best;
}

JointVector vec(std::initializer_list<double> v) {
  JointVector out(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// The RRR's capsules as the planner has them: shoulder-elbow, elbow-tip
// (frame origins 1-2 and 2-3 of core's RRR model), 0.05 m; tool 0.05 m.
CollisionBodies rrr_bodies(const ArmModel& model) {
  const FrameOrigins f = model.frame_origins(JointVector::Zero(3));
  CollisionBodies b;
  for (int i = 0; i + 1 < f.count; ++i)
    if ((f.p[i + 1] - f.p[i]).norm() > 1e-6) b.segments.emplace_back(i, i + 1);
  b.segment_radii.assign(b.segments.size(), 0.05);
  b.tool_radius = 0.05;
  return b;
}

}  // namespace

TEST_CASE("the guide passes a sphere that blocks the straight move, clear by its clearance (checked every 1e-3 rad)",
          "[planner_model]") {
  const RobotDescription arm = rrr_description();
  const auto model = make_arm_model(arm);
  const CollisionBodies bodies = rrr_bodies(*model);
  REQUIRE(bodies.segments.size() == 2);
  const JointVector start = vec({-0.3, 0.2, 0.0}), goal = vec({1.2, 1.9, 0.5});
  SphereObstacle o;
  o.center = Eigen::Vector3d(0.45, 0.45, 0.0);
  o.radius = 0.08;
  // The straight move collides (the test's own drawing of the arm).
  CHECK(dense_rrr_clearance({start, goal}, o.center, o.radius) < -0.05);

  GuideSettings g;
  const GuidePath path = plan_guide_path(arm, *model, bodies, {o}, start, goal, g);
  INFO(path.status);
  REQUIRE(path.found);
  CHECK(path.clearance == g.clearance);  // start and goal are further than 0.05 m from the sphere
  REQUIRE(path.waypoints.size() >= 3);
  CHECK(path.waypoints.front() == start);
  CHECK(path.waypoints.back() == goal);
  // Between checked configurations 0.02 rad apart, every configuration is
  // within 0.01 rad of one; a point of the arm then moves at most
  // 0.75 m/rad x 0.01 rad x sqrt(2) (two joints move the links, each point
  // within 0.75 m of the shoulder): 0.011 m (a conservative bound).
  const double dense = dense_rrr_clearance(path.waypoints, o.center, o.radius);
  INFO("dense clearance " << dense << " m, reported " << path.min_clearance << " m");
  CHECK(dense >= g.clearance - 0.011);
  CHECK(std::abs(path.min_clearance - dense) < 0.011);
  // It detours: longer than the straight move it replaces.
  CHECK(path.length > (goal - start).norm());
}

TEST_CASE("the guide around the PUMA's sphere clears it by sampling every link at 200 points", "[planner_model]") {
  const RobotDescription arm = puma560_description();
  const auto model = make_arm_model(arm);
  CollisionBodies bodies;
  const FrameOrigins f0 = model->frame_origins(JointVector::Zero(6));
  for (int i = 0; i + 1 < f0.count; ++i)
    if ((f0.p[i + 1] - f0.p[i]).norm() > 1e-6) bodies.segments.emplace_back(i, i + 1);
  bodies.segment_radii.assign(bodies.segments.size(), 0.08);
  const JointVector start = vec({0.0, -0.5, 0.5, 0.0, 0.3, 0.0}), goal = vec({1.2, -0.6, 0.2, 0.4, 0.6, 0.3});
  SphereObstacle o;
  o.center = Eigen::Vector3d(0.45, 0.35, 0.2);
  o.radius = 0.1;
  const GuidePath path = plan_guide_path(arm, *model, bodies, {o}, start, goal, GuideSettings{});
  INFO(path.status);
  REQUIRE(path.found);
  // The start is nearer than 0.05 m: the clearance is 90 % of the start's.
  const double c_start = rrr::test::sampled_clearance(*model, start, o.center, o.radius, bodies.segments,
                                                      bodies.segment_radii, 0.05);
  CHECK(c_start < 0.05);
  CHECK(path.clearance == Approx(0.9 * c_start).margin(1e-3));
  double dense = INFINITY;
  for (std::size_t i = 0; i + 1 < path.waypoints.size(); ++i) {
    const auto& a = path.waypoints[i];
    const auto& b = path.waypoints[i + 1];
    const int steps = static_cast<int>(std::ceil((b - a).norm() / 2e-3));
    for (int k = 0; k <= steps; ++k)
      dense = std::min(dense, rrr::test::sampled_clearance(*model, a + (b - a) * (double(k) / steps), o.center,
                                                           o.radius, bodies.segments, bodies.segment_radii, 0.05));
  }
  // Every configuration is within 0.01 rad of a checked one; each arm point
  // is within about 0.9 m of every joint axis, so moves at most
  // sqrt(6) x 0.9 m/rad x 0.01 rad = 0.022 m. Measured: 0.0291 m against 0.0290 m.
  INFO("dense clearance " << dense << " m, the path's " << path.clearance << " m");
  CHECK(dense > 0.0);
  CHECK(dense >= path.clearance - 0.022);
}

TEST_CASE("the guide refuses a goal that touches a sphere, and says so: a blocked search says how far it looked",
          "[planner_model]") {
  const RobotDescription arm = rrr_description();
  const auto model = make_arm_model(arm);
  const CollisionBodies bodies = rrr_bodies(*model);
  const JointVector start = vec({-0.3, 0.2, 0.0}), goal = vec({1.2, 1.9, 0.5});
  // A sphere on the goal's tip.
  SphereObstacle on_tip;
  on_tip.center = Eigen::Vector3d(0.4 * std::cos(1.2) + 0.35 * std::cos(1.9), 0.4 * std::sin(1.2) + 0.35 * std::sin(1.9), 0);
  on_tip.radius = 0.05;
  const GuidePath a = plan_guide_path(arm, *model, bodies, {on_tip}, start, goal, GuideSettings{});
  CHECK_FALSE(a.found);
  CHECK(a.status.find("the goal touches an obstacle") != std::string::npos);
  CHECK(a.waypoints.empty());

  SphereObstacle between;
  between.center = Eigen::Vector3d(0.45, 0.45, 0.0);
  between.radius = 0.08;
  GuideSettings one;
  one.max_samples = 1;
  const GuidePath b = plan_guide_path(arm, *model, bodies, {between}, start, goal, one);
  CHECK_FALSE(b.found);
  // One sample at the clearance, then one at the fallback.
  CHECK(b.status == "no collision-free path found in 1 samples with 0.02 m clearance, nor with 0.05 m");
  CHECK(b.samples == 2);

  GuideSettings bad;
  bad.lookahead = 0.0;
  CHECK(validate(bad).value_or("").find("guide.lookahead") == 0);
  bad = GuideSettings{};
  bad.clearance = NAN;
  CHECK(validate(bad).value_or("").find("guide.clearance") == 0);
  CHECK_THROWS_WITH(plan_guide_path(arm, *model, bodies, {between}, start, goal, bad),
                    Catch::Contains("guide.clearance"));
}

TEST_CASE("the guide is deterministic for a seed, and another seed draws another tree", "[planner_model]") {
  const RobotDescription arm = rrr_description();
  const auto model = make_arm_model(arm);
  const CollisionBodies bodies = rrr_bodies(*model);
  const JointVector start = vec({-0.3, 0.2, 0.0}), goal = vec({1.2, 1.9, 0.5});
  SphereObstacle o;
  o.center = Eigen::Vector3d(0.45, 0.45, 0.0);
  o.radius = 0.08;
  GuideSettings g;
  const GuidePath a = plan_guide_path(arm, *model, bodies, {o}, start, goal, g);
  const GuidePath b = plan_guide_path(arm, *model, bodies, {o}, start, goal, g);
  g.seed = 2;
  const GuidePath c = plan_guide_path(arm, *model, bodies, {o}, start, goal, g);
  REQUIRE(a.found);
  REQUIRE(c.found);
  CHECK(a.samples == b.samples);
  REQUIRE(a.waypoints.size() == b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) CHECK(a.waypoints[i] == b.waypoints[i]);
  CHECK((a.samples != c.samples || a.waypoints.size() != c.waypoints.size() || a.waypoints[1] != c.waypoints[1]));
}

TEST_CASE("the follower's sub-goal moves along the path, never across a bend and never back", "[planner_model]") {
  // An L in joint space: (0,0,0) -> (1,0,0) -> (1,1,0), 2 rad long.
  GuidePath path;
  path.found = true;
  path.waypoints = {vec({0, 0, 0}), vec({1, 0, 0}), vec({1, 1, 0})};
  GuideFollower f(path, 0.3);
  // At the start: 0.3 rad along the first leg.
  CHECK((f.sub_goal(vec({0, 0, 0})) - vec({0.3, 0, 0})).norm() < 1e-12);
  // Near the second leg in joint space ((1, 0.9) is 0.5 rad away), but the
  // progress is at 0: the nearest point within one lookahead is s = 0.3,
  // so the sub-goal is at s = 0.6, still on the first leg.
  CHECK((f.sub_goal(vec({0.5, 0.9, 0})) - vec({0.6, 0, 0})).norm() < 1e-12);
  CHECK(f.progress() == Approx(0.3));
  // Back at the start: the progress stays.
  CHECK((f.sub_goal(vec({0, 0, 0})) - vec({0.6, 0, 0})).norm() < 1e-12);
  CHECK(f.progress() == Approx(0.3));
  // The progress moves at most one lookahead per call: 0.6, then 0.9.
  f.sub_goal(vec({0.9, 0, 0}));
  CHECK(f.progress() == Approx(0.6));
  f.sub_goal(vec({0.9, 0, 0}));
  CHECK(f.progress() == Approx(0.9));
  // Past the bend: s = 1.2 is the nearest, the sub-goal at 1.5 on the second leg.
  CHECK((f.sub_goal(vec({1.0, 0.2, 0})) - vec({1, 0.5, 0})).norm() < 1e-12);
  // Within a lookahead of the end: the goal itself.
  f.sub_goal(vec({1.0, 0.5, 0}));
  CHECK((f.sub_goal(vec({1.0, 0.8, 0})) - vec({1, 1, 0})).norm() < 1e-12);
  CHECK_THROWS_WITH(GuideFollower(GuidePath{}, 0.3), Catch::Contains("no path"));
}

TEST_CASE("where no path keeping the clearance is found, one is taken at the fallback clearance, which it keeps",
          "[planner_model]") {
  // A scenario of bench_planner_scenarios (RRR, seed 1, the first): two
  // overlapping spheres; with seed 1, no path keeping 0.05 m is found in
  // 20000 samples (which does not prove that none exists).
  const RobotDescription arm = rrr_description();
  const auto model = make_arm_model(arm);
  const CollisionBodies bodies = rrr_bodies(*model);
  const JointVector start = vec({1.5412182270020263, -0.9529007480219991, 0.08194022043996352});
  const JointVector goal = vec({-1.9219147905607317, 0.02675264483612194, 1.9956812260034726});
  std::vector<SphereObstacle> spheres(2);
  spheres[0].center = Eigen::Vector3d(0.6174753707180296, -0.3847190769183889, 0.0);
  spheres[0].radius = 0.06134478080872051;
  spheres[1].center = Eigen::Vector3d(0.5114114339210984, -0.29144447824675646, 0.0);
  spheres[1].radius = 0.1010186860628207;
  GuideSettings no_fallback;
  no_fallback.fallback_clearance = no_fallback.clearance;
  const GuidePath wide = plan_guide_path(arm, *model, bodies, spheres, start, goal, no_fallback);
  CHECK_FALSE(wide.found);
  const GuidePath path = plan_guide_path(arm, *model, bodies, spheres, start, goal, GuideSettings{});
  INFO(path.status);
  REQUIRE(path.found);
  CHECK(path.clearance == 0.02);
  double dense = INFINITY;
  for (const auto& o : spheres) dense = std::min(dense, dense_rrr_clearance(path.waypoints, o.center, o.radius));
  INFO("dense clearance " << dense << " m");
  CHECK(dense >= 0.02 - 0.011);
}
