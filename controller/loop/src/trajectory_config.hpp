#pragma once
// The "trajectory" key: joint-space waypoints, and task-space (tip) goals
// converted to joint goals by the arm's closed-form inverse kinematics with
// the controller's own model (the RRR's tip, the PUMA's pose), or by damped
// least squares on that model for any other arm. Start-up code only.
#include <nlohmann/json.hpp>

#include <string>

#include "core/arm_model.hpp"
#include "core/transform.hpp"
#include "loop/loop_config.hpp"

namespace rrr::config {

/// A pose goal `target` (^0 T_tool, m) of an arm with no closed-form IK: the
/// joints (rad) by damped least squares (controller/dls_ik.hpp) on `arm`,
/// seeded at `q_before` (the previous waypoint), within [q_min, q_max] (rad).
/// Throws ConfigError "<where>.pose: ..." with the solver's failure.
JointVector dls_pose_goal(const Transform& target, const std::string& where, const ArmModel& arm,
                          const JointVector& q_min, const JointVector& q_max, const JointVector& q_before);

/// Reads `j` into c.trajectory (c.controller_robot must be set). Throws ConfigError.
void read_trajectory(const nlohmann::json& j, LoopConfig& c);

}  // namespace rrr::config
