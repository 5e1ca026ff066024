#pragma once
/// \file control_loop.hpp
/// The fixed-step control loop: each tick k at t_k = k / rate
///   1. (real time) sleep until the absolute deadline start + k period
///   2. q_d, qd_d, qdd_d = trajectory(t_k)
///   3. tau = saturate(controller(desired, measured))
///   4. plant integrates [t_k, t_{k+1}] with tau held (zero-order hold)
///   5. checks: finite state and torque, integrator flag, joint limits
///   6. hands a TickSample to the telemetry ring (never waits in real time)
/// Everything is allocated in the constructor; run() neither allocates nor
/// throws nor does I/O. Deadlines are absolute, so the phase is kept: after
/// an overrun the next ticks start at once until the loop is back on its grid.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "app/duration_histogram.hpp"
#include "app/loop_config.hpp"
#include "app/spsc_ring.hpp"

namespace rrr {

/// One tick, as published (fixed size, trivially copyable).
struct TickSample {
  std::int64_t tick = 0;
  double t = 0.0;                     ///< sample time t_k, s
  std::int64_t utime = 0;             ///< wall clock at the tick, us since the epoch
  double q[3], qd[3], qdd[3];         ///< measured state at t_k; qdd from the plant model, rad/s^2
  double q_d[3], qd_d[3], qdd_d[3];   ///< desired at t_k
  double tau_cmd[3], tau[3];          ///< commanded (before saturation) and applied torque, N m
  double tip[2];                      ///< arm tip x, y at t_k, m
  double error[3];                    ///< tracking error q_d - q, rad
  double wake_latency_ns = 0.0;       ///< wake time minus deadline (0 in batch mode)
  double compute_ns = 0.0;            ///< controller + plant + checks
  std::int64_t overruns = 0;          ///< total so far
  std::int64_t dropped = 0;           ///< telemetry samples dropped so far
  std::int32_t steps = 0, rhs_evals = 0;  ///< integrator cost of this tick
};

enum class StopReason { kCompleted, kSignal, kFault, kOverruns, kEmergencyStop, kStopCommand };

/// A validated command, handed to the loop through a lock-free ring.
struct LoopCommand {
  enum Kind : std::int8_t { kTrajectory = 1, kHold = 2, kStop = 3 };
  Kind kind = kHold;
  std::int64_t seq = -1;
  std::int32_t num_waypoints = 0;
  Waypoint waypoints[QuinticTrajectory::kMaxWaypoints];
};

/// What the loop tells the non-real-time side (mode changes, applied commands).
struct LoopEvent {
  enum Kind : std::int8_t { kModeChanged = 1, kCommandApplied = 2, kStopped = 3 };
  enum Mode : std::int8_t { kRunning = 1, kHolding = 2, kStoppedMode = 3, kFaultMode = 4, kEmergencyStopped = 5 };
  Kind kind = kModeChanged;
  Mode mode = kRunning;
  std::int64_t tick = 0;
  std::int64_t seq = -1;  ///< the command applied (kCommandApplied)
};

/// Optional links between the loop and the outside, all preallocated.
struct LoopChannels {
  SpscRing<TickSample>* telemetry = nullptr;  ///< loop -> publisher
  SpscRing<LoopCommand>* commands = nullptr;  ///< command thread -> loop
  SpscRing<LoopEvent>* events = nullptr;      ///< loop -> publisher
  /// Set (to the command's seq, >= 0) by the command thread for an emergency
  /// stop; checked by the loop every tick, so it bypasses any full queue.
  std::atomic<std::int64_t>* emergency_stop = nullptr;
};
const char* stop_reason_name(StopReason r) noexcept;

/// What run() reports.
struct LoopResult {
  StopReason reason = StopReason::kCompleted;
  std::string fault;  ///< filled after run() returns, off the real-time path
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;
  std::int64_t max_consecutive_overruns = 0;
  std::int64_t saturated_ticks = 0;   ///< ticks in which at least one joint saturated
  std::int64_t saturation_count = 0;  ///< joint-ticks saturated
  std::int64_t telemetry_dropped = 0;
  std::int64_t commands_applied = 0;
  std::int64_t events_dropped = 0;
  std::int64_t emergency_stop_seq = -1;
  DurationHistogram wake_latency, compute;
  DurationHistogram plant;  ///< time in the plant's step_to() alone
  double wall_s = 0.0;
  double sim_s = 0.0;
  Vector3 err_sq_sum = Vector3::Zero(), err_max = Vector3::Zero(), final_error = Vector3::Zero();
  Vector3 peak_torque = Vector3::Zero();
  std::int64_t steps = 0, rhs_evals = 0, max_steps_tick = 0, max_rhs_tick = 0;
  PlantState final_state;
  Vector3 final_torque = Vector3::Zero();
};

class ControlLoop {
 public:
  /// Builds plant and controller; throws std::invalid_argument on bad input.
  /// `telemetry` may be null (no samples handed off).
  ControlLoop(const LoopConfig& config, SpscRing<TickSample>* telemetry);
  ControlLoop(const LoopConfig& config, const LoopChannels& channels);
  ~ControlLoop();

  /// Runs until the duration is over, `stop` becomes true, or a fault.
  /// Real-time safe after the first tick. Call once.
  void run(const std::atomic<bool>& stop) noexcept;

  const LoopResult& result() const noexcept { return result_; }
  /// Ticks done so far (any thread).
  std::int64_t ticks_done() const noexcept { return ticks_done_.load(std::memory_order_relaxed); }
  const LoopConfig& config() const noexcept { return config_; }

 private:
  void finish_fault_text();

  void emit(LoopEvent::Kind kind, LoopEvent::Mode mode, std::int64_t tick, std::int64_t seq) noexcept;
  bool apply_command(const LoopCommand& cmd, double t, const PlantState& x) noexcept;

  LoopConfig config_;
  LoopChannels channels_;
  SpscRing<TickSample>* telemetry_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<Controller> controller_;
  QuinticTrajectory trajectory_;
  LoopResult result_;
  std::atomic<std::int64_t> ticks_done_{0};
  // Fault details recorded on the RT thread as plain values; text built later.
  int fault_kind_ = 0, fault_flag_ = 0;
  LimitCheck fault_limit_;
  LoopCommand command_scratch_;
  std::int64_t fault_tick_ = -1;
};

/// Applies RealtimeSettings to the calling thread; returns warnings (one per
/// setting that could not be applied). Start-up only.
std::string apply_realtime_settings(const RealtimeSettings& s);

}  // namespace rrr
