#pragma once
/// \file plan_exchange.hpp
/// The two messages between the loop and its planner thread, both fixed
/// size (they travel through lock-free rings, loop/spsc_ring.hpp):
///   loop -> planner: MeasuredState, every planner period (the state the
///                    next solve starts from);
///   planner -> loop: PlanMessage, one answer per solve (accepted or not).
/// Units: t s, q rad, qd rad/s.

#include <cstdint>

#include "planner/plan.hpp"

namespace rrr::planner {

struct MeasuredState {
  std::int64_t tick = -1;  ///< the loop's tick k
  double t = 0.0;          ///< t_k, s (simulated time since the run's start)
  int dof = 0;
  double q[kMaxJoints] = {};   ///< measured, rad
  double qd[kMaxJoints] = {};  ///< measured, rad/s
  /// The goal to plan to, rad, and its generation: 0 is the configuration's
  /// planner.goal_q, and each planner goal the loop applies adds 1.
  std::int64_t goal_generation = 0;
  double goal[kMaxJoints] = {};
  /// The first state after the planner was idle (a command had the arm): the
  /// last plan is no warm start from here.
  bool resumed = false;
};

struct PlanMessage {
  std::int64_t answers_tick = -1;  ///< the MeasuredState::tick the solve started from
  std::int64_t goal_generation = 0;  ///< that state's goal_generation (an older one is not followed)
  bool accepted = false;           ///< false: refused (the loop keeps its plan); `plan` unset
  /// Refused, and the plan last accepted collides with the spheres now known
  /// (a new set came since): the loop holds where it is instead of following it.
  bool hold_now = false;
  Plan plan;                       ///< plan.t0 = that state's t
};

}  // namespace rrr::planner
