#pragma once
/// \file loop_command.hpp
/// A validated command, handed from the command thread to the loop through a
/// lock-free ring (fixed size: the waypoints are stored inline).

#include <cstdint>

#include "controller/trajectory.hpp"

namespace rrr {

struct LoopCommand {
  /// kPlannerGoal (planner_goal_t): waypoints[0].q is the planner's new
  /// goal (rad); applied, it gives the arm to the planner.
  enum Kind : std::int8_t { kTrajectory = 1, kHold = 2, kStop = 3, kPlannerGoal = 4 };
  Kind kind = kHold;
  std::int64_t seq = -1;  ///< the sender's sequence number
  std::int32_t num_waypoints = 0;
  Waypoint waypoints[QuinticTrajectory::kMaxWaypoints];
};

}  // namespace rrr
