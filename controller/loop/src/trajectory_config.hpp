#pragma once
// The "trajectory" key: joint-space waypoints, and task-space (tip) goals
// converted to joint goals by the arm's closed-form inverse kinematics with
// the controller's own model. Start-up code only.
#include <nlohmann/json.hpp>

#include "loop/loop_config.hpp"

namespace rrr::config {

/// Reads `j` into c.trajectory (c.controller_robot must be set). Throws ConfigError.
void read_trajectory(const nlohmann::json& j, LoopConfig& c);

}  // namespace rrr::config
