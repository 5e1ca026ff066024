#include "planner/planner_settings.hpp"

#include <cmath>

#include "planner/plan.hpp"

namespace rrr::planner {

const char* to_string(ObstacleMode mode) noexcept {
  return mode == ObstacleMode::kConstraint ? "constraint" : "penalty";
}
std::optional<ObstacleMode> obstacle_mode_from_string(const std::string& word) noexcept {
  if (word == "constraint") return ObstacleMode::kConstraint;
  if (word == "penalty") return ObstacleMode::kPenalty;
  return std::nullopt;
}
const char* to_string(SolveMode mode) noexcept {
  return mode == SolveMode::kRealTimeIteration ? "rti" : "full";
}
std::optional<SolveMode> solve_mode_from_string(const std::string& word) noexcept {
  if (word == "rti") return SolveMode::kRealTimeIteration;
  if (word == "full") return SolveMode::kFullConvergence;
  return std::nullopt;
}

namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) { return std::isfinite(x) && x >= 0.0; }
}  // namespace

std::optional<std::string> validate(const PlannerSettings& s) {
  if (s.horizon < 1 || s.horizon > kMaxHorizon)
    return "planner.horizon must be 1.." + std::to_string(kMaxHorizon) + " intervals (got " +
           std::to_string(s.horizon) + ")";
  if (!positive(s.dt) || s.dt > 1.0) return "planner.dt must be in (0, 1] s";
  if (s.max_obstacles < 0 || s.max_obstacles > 16) return "planner.max_obstacles must be 0..16";
  for (double r : s.link_radius)
    if (!non_negative(r)) return "planner.link_radius must be finite and >= 0 m";
  if (!non_negative(s.tool_radius)) return "planner.tool_radius must be finite and >= 0 m";
  if (!non_negative(s.clearance_margin)) return "planner.clearance_margin must be finite and >= 0 m";
  if (s.points_per_interval < 1 || s.points_per_interval > 8) return "planner.points_per_interval must be 1..8";
  if (!positive(s.w_q)) return "planner.w_q must be > 0";
  if (!positive(s.w_qd)) return "planner.w_qd must be > 0";
  if (!positive(s.w_qdd)) return "planner.w_qdd must be > 0";
  if (!non_negative(s.w_terminal)) return "planner.w_terminal must be >= 0";
  if (!non_negative(s.w_penalty)) return "planner.w_penalty must be >= 0";
  if (s.qp_solver != "qrqp" && s.qp_solver != "osqp" && s.qp_solver != "qpoases" && s.qp_solver != "daqp" &&
      s.qp_solver != "proxqp" && s.qp_solver != "hpipm")
    return "planner.qp_solver must be one of hpipm, qrqp, osqp, qpoases, daqp, proxqp (got \"" + s.qp_solver + "\")";
  if (s.max_sqp_iterations < 1 || s.max_sqp_iterations > 1000) return "planner.max_sqp_iterations must be 1..1000";
  if (!positive(s.sqp_tolerance)) return "planner.sqp_tolerance must be > 0";
  return std::nullopt;
}

std::optional<std::string> validate(const std::vector<SphereObstacle>& obstacles) {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const SphereObstacle& o = obstacles[i];
    const std::string name = "obstacle " + std::to_string(i);
    if (!o.center.allFinite()) return name + ": the centre must be finite (m)";
    if (!o.velocity.allFinite()) return name + ": the velocity must be finite (m/s)";
    if (!positive(o.radius)) return name + ": the radius must be finite and > 0 m";
  }
  return std::nullopt;
}

}  // namespace rrr::planner
