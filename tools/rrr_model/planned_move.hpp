#pragma once
// rrr_model plan: the planner (controller/planner) in closed loop with the
// plant and the computed-torque law, offline and deterministic: at every
// planner sample (every dt of the plan, in simulated time) the planner
// solves from the measured state, synchronously; in between, the loop
// follows the last accepted plan at its own rate (1 kHz), with the torque
// saturated at the arm's limits. With the guide (the default), a
// collision-free joint-space path is planned once at t = 0 (the spheres where
// they are then), and each solve is given its sub-goal (planner/guided_planner.hpp). A refused solve keeps the last plan,
// which ends at rest: the arm holds where that plan ends.
//
// Units: s, rad, rad/s, N m, m.
#include <nlohmann/json.hpp>
#include <vector>

#include "core/robot_description.hpp"
#include "planner/guide_path.hpp"
#include "planner/planner_settings.hpp"

namespace rrr::tools {

struct PlannedMove {
  JointVector q0, qd0, goal;                   ///< rad, rad/s, rad
  std::vector<planner::SphereObstacle> obstacles;  ///< centres at t = 0, m; velocities m/s
  planner::PlannerSettings settings;
  double duration = 5.0;      ///< s
  double loop_dt = 1e-3;      ///< the loop's tick, s
  double goal_tol = 1e-3;     ///< reached: max_j |q_j - goal_j| below this at the end, rad
  double kp = 400.0, kd = 40.0;  ///< computed torque, 1/s^2 and 1/s (the shipped configuration's)
  /// Follow a global guide (guide_path.hpp): the planner is given the
  /// guide's sub-goal in place of the goal. Without it, the goal itself
  /// (the bare NMPC, which stops at local minima).
  bool guide = true;
  planner::GuideSettings guide_settings;
  /// Model error: the plant's link masses and inertias are (1 + mass_error)
  /// times the nominal; the planner and the law keep the nominal. > -1.
  double mass_error = 0.0;
  /// The loop's law: "computed_torque" (Kp, Kd above), "observer"
  /// (computed torque with the momentum observer's estimate of the torque
  /// the model does not explain fed forward, tau = tau_CT - r, De Luca and
  /// Mattone 2003, controller/momentum_observer.hpp; any arm) or "adaptive"
  /// (Slotine-Li, controller/adaptive.hpp, with the RRR's tested gains:
  /// lambda 20 1/s, K_D 2.6, 0.6, 0.1 N m s/rad, Gamma_k = 100 theta_k(0)^2;
  /// the RRR only: no gains are tested for another arm).
  std::string law = "computed_torque";
  double observer_gain = 200.0;  ///< "observer": K_O, 1/s on every joint, in (0, 1 / loop_dt]
};

/// Runs the move; the JSON of `rrr_model plan` (tools/README.md). Throws
/// std::invalid_argument naming a value out of range, std::runtime_error if
/// the plant fails.
nlohmann::json run_planned_move(const RobotDescription& arm, const PlannedMove& move);

}  // namespace rrr::tools
