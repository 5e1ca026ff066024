// Tip goals converted to joint goals: forward kinematics of the result lands
// on the goal for both elbows; unreachable goals are rejected with a reason.
#include <catch2/catch.hpp>
#include <random>

#include "controller/task_space_goal.hpp"

using namespace rrr;

TEST_CASE("inverse kinematics puts the tip on the goal for both elbows", "[ik]") {
  const RrrParameters p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> r(std::abs(p.L2 - p.L3) + 1e-3, p.L2 + p.L3 - 1e-3), a(-M_PI, M_PI);
  for (int trial = 0; trial < 200; ++trial) {
    const double rad = r(rng), ang = a(rng);
    for (Elbow e : {Elbow::kUp, Elbow::kDown}) {
      const TaskSpaceGoal goal{rad * std::cos(ang), rad * std::sin(ang), 0.7, e};
      const IkResult ik = tip_inverse_kinematics(p, goal);
      REQUIRE(ik.q.has_value());
      const Vector3 tip = tip_position(p, *ik.q);
      CHECK(std::hypot(tip.x() - goal.x, tip.y() - goal.y) < 1e-12);
      CHECK((*ik.q)[2] == 0.7);
      // elbow up: the elbow lies to the left of the shoulder-to-tip line
      const Vector3 elbow = elbow_position(p, *ik.q);
      const double side = goal.x * elbow.y() - goal.y * elbow.x();
      CHECK((e == Elbow::kUp ? side > 0 : side < 0));
    }
  }
}

TEST_CASE("goals outside the reachable annulus are rejected, not clamped", "[ik]") {
  const RrrParameters p;  // annulus [0.05, 0.75] m
  for (const TaskSpaceGoal g : {TaskSpaceGoal{0.8, 0.0}, TaskSpaceGoal{0.0, 0.01}, TaskSpaceGoal{-0.6, 0.6}}) {
    const IkResult ik = tip_inverse_kinematics(p, g);
    CHECK_FALSE(ik.q.has_value());
    CHECK(ik.error.find("outside the reachable annulus") != std::string::npos);
  }
  CHECK(tip_inverse_kinematics(p, TaskSpaceGoal{0.75, 0.0}).q.has_value());  // stretched: on the boundary
}
