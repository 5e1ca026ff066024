#pragma once
/// \file loop_result.hpp
/// What ControlLoop::run() reports: why it stopped, counts, timing
/// histograms, tracking error and the plant's final state.

#include <cstdint>
#include <string>

#include "core/arm_model.hpp"
#include "core/plant.hpp"
#include "loop/duration_histogram.hpp"

namespace rrr {

/// kArmLost: a remote arm sent no state within arm.state_timeout_ms, or
/// stopped itself (its state's mode braking or fault).
enum class StopReason { kCompleted, kSignal, kFault, kOverruns, kEmergencyStop, kStopCommand, kArmLost };
const char* stop_reason_name(StopReason r) noexcept;

struct LoopResult {
  StopReason reason = StopReason::kCompleted;
  std::string fault;  ///< filled after run() returns, off the real-time path
  std::int64_t ticks = 0;  ///< control ticks done (the safe-stop tick not included)
  std::int64_t overruns = 0;
  std::int64_t max_consecutive_overruns = 0;
  std::int64_t saturated_ticks = 0;   ///< ticks in which at least one joint saturated
  std::int64_t saturation_count = 0;  ///< joint-ticks saturated
  std::int64_t telemetry_dropped = 0;
  std::int64_t commands_applied = 0;
  std::int64_t events_dropped = 0;    ///< loop events lost to a full event ring
  std::int64_t parameters_dropped = 0;  ///< theta^ samples lost to a full parameter ring (real time only)
  std::int64_t emergency_stop_seq = -1;
  /// The planner thread, seen from the loop (config.planner.enabled).
  struct Planning {
    bool active = false;
    std::int64_t states_handed = 0;   ///< measured states given to the planner
    std::int64_t states_dropped = 0;  ///< not given: its ring was full (real time)
    std::int64_t answers = 0;         ///< plan messages received (accepted or not)
    std::int64_t late_answers = 0;    ///< of which arrived a planner period or more after their state (real time)
    std::int64_t plans_followed = 0;  ///< accepted plans handed over to (PlanFollower)
    std::int64_t stale_plans = 0;     ///< accepted plans that ended before they arrived: not followed
    std::int64_t plans_shadowed = 0;  ///< accepted plans not followed: shadow mode (planner.follow false)
    double first_plan_t = -1.0;       ///< time the first plan was followed, s (-1: none)
    std::int64_t released_tick = -1;  ///< a trajectory or hold command took the arm from the planner here (-1: never; the last time)
    std::int64_t goals_applied = 0;   ///< planner goals (planner_goal_t) applied
    std::int64_t old_goal_plans = 0;  ///< accepted plans for a goal already replaced: not followed
    std::int64_t collision_holds = 0; ///< refusals that stopped the arm: the followed plan hit spheres that came since
    bool following_at_end = false;    ///< the planner's plans moved the arm at the last tick
    JointVector goal_q;               ///< the last goal the planner was given, rad (planner.goal_q, then each applied)
  } planning;
  DurationHistogram wake_latency, compute;  ///< ns
  DurationHistogram plant;  ///< time in the plant's step_to() alone, ns (loop.profile_plant)
  DurationHistogram law;    ///< time in the law's compute() alone, ns (loop.profile_plant)
  /// compute less the plant's step_to(), ns (loop.profile_plant): the loop's
  /// own work each tick, all that stays on its thread with a real arm.
  DurationHistogram loop_own;
  double wall_s = 0.0;
  double sim_s = 0.0;
  // Per joint (n entries, sized by the loop):
  JointVector err_sq_sum, err_max, final_error;  ///< rad^2, rad, rad
  JointVector peak_torque;                       ///< N m
  /// The applied torque's total variation, sum over ticks k >= 1 of
  /// |tau_k - tau_(k-1)|, N m per joint: how much the law chatters.
  JointVector torque_variation;
  std::int64_t steps = 0, rhs_evals = 0, max_steps_tick = 0, max_rhs_tick = 0;
  std::int64_t friction_events = 0;   ///< stick and breakaway events the plant located (stick-slip friction)
  /// The safe stop: zero torque was commanded at tick `ticks` (sample
  /// published with safe_stop set) and the plant ran one more period under it.
  bool safe_stop = false;
  PlantState final_state;              ///< the plant at the end (after the safe-stop period), rad, rad/s (theta too if flexible)
  JointVector final_torque;            ///< last applied torque, N m (zero after a safe stop)
  /// controller.type "adaptive" (AdaptiveController): theta^ at the start
  /// (after the start-up projection) and at the end, the model's parameter
  /// order and units; the ticks on which the projection acted and the
  /// constraints it enforced; the constraints the nominal itself violated.
  struct Adaptation {
    bool active = false;
    ParameterVector initial, final;
    ParameterVector gamma;  ///< Gamma's diagonal, [theta_k]^2 / (N m rad)
    std::int64_t projection_ticks = 0, projected_constraints = 0;
    int start_projections = 0;
    int adapted = 0;  ///< parameters with Gamma_k > 0 (the others stay at their start)
  } adaptation;
  /// The momentum observer ("controller.observer"): its residual r, N m per
  /// joint: the sum of squares over the ticks (RMS = sqrt(sum / ticks)), the
  /// largest |r| and the last r.
  struct Observer {
    bool active = false;
    JointVector r_sq_sum, r_max, r_final;
  } observer;
};

}  // namespace rrr
