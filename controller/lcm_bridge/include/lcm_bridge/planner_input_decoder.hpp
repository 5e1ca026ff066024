#pragma once
/// \file planner_input_decoder.hpp
/// Decodes and validates the planner's two LCM inputs, defensively like
/// command_decoder.hpp (the array counts are read from the header before
/// decoding, so a huge count costs nothing):
///   planner_goal_t -> a LoopCommand kPlannerGoal (waypoints[0].q, rad): a
///                     joint goal within the joint limits, or a task-space
///                     goal solved by the run's IK (loop/task_goal.hpp);
///   obstacles_t    -> spheres (centre m, radius m, velocity m/s).
/// Never throws; allocates (decoding, the IK, the reason text): the command
/// thread, not the loop's.

#include <cstdint>
#include <string>
#include <vector>

#include "core/arm_model.hpp"
#include "lcm_bridge/command_decoder.hpp"
#include "loop/loop_command.hpp"
#include "loop/loop_config.hpp"
#include "planner/planner_settings.hpp"

namespace rrr {

/// `arm`: the controller's model, for a pose goal's IK; `q_near`: the pose
/// IK's seed, the solution nearest it is taken (rad). On kAccepted `out`
/// is the goal command; else `reason` says why.
CommandVerdict decode_planner_goal(const void* data, int size, const LoopConfig& config, const ArmModel& arm,
                                   const JointVector& q_near, LoopCommand& out, std::int64_t& seq,
                                   std::string& reason) noexcept;

/// The seq of a planner_goal_t or obstacles_t (both at byte 16), without
/// decoding the rest: -1 when the bytes are too short for it.
std::int64_t planner_input_seq(const void* data, int size) noexcept;

inline constexpr double kMaxObstacleCentreM = 100.0;  ///< |centre_i| bound, m
inline constexpr double kMaxObstacleRadiusM = 10.0;   ///< radius bound, m
inline constexpr double kMaxObstacleSpeedMs = 10.0;   ///< |velocity| bound, m/s

/// On kAccepted `out` holds the spheres (checked for being finite, radius
/// in (0, 10] m, each centre coordinate within 100 m, speed at most 10 m/s,
/// and at most `max_obstacles` of them).
CommandVerdict decode_obstacles(const void* data, int size, int max_obstacles,
                                std::vector<planner::SphereObstacle>& out, std::int64_t& seq,
                                std::string& reason) noexcept;

}  // namespace rrr
