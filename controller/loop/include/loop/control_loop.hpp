#pragma once
/// \file control_loop.hpp
/// The fixed-step control loop: each tick k at t_k = k / rate
///   1. (real time) sleep until the absolute deadline start + k period
///   2. q_d, qd_d, qdd_d = trajectory(t_k), or with the planner on the
///      plan it follows (every planner period the measured state goes to the
///      planner thread, and each accepted plan is entered through a blend:
///      planner/plan_follower.hpp); the sensors read the plant
///      (quantized, noisy, estimated rates: JointSensors)
///   3. tau = saturate(controller(desired, measured))
///   4. the arm is written: tau held over [t_k, t_{k+1}] (zero-order hold; the
///      simulated arm integrates its plant), or the previous tick's tau when
///      the torque is delayed a tick
///   5. checks: finite state and torque, integrator flag, joint limits
///   6. hands a TickSample to the telemetry ring (never waits in real time);
///      what is derived from the state (qdd, tool pose) is computed by the
///      consumer (TickDerivation), not on this thread; with the adaptive
///      law, every 10 ms a ParameterSample (theta^) to the parameter ring
/// On any stop other than completion (signal, STOP command, emergency stop,
/// fault, overruns) the loop's last act is the safe stop: it commands zero
/// torque, hands that sample over (safe_stop set) and lets the plant run one
/// period under it, so the final state is the one after the zero torque.
///
/// Everything is allocated in the constructor; run() neither allocates nor
/// throws nor does I/O. Deadlines are absolute, so the phase is kept: after
/// an overrun the next ticks start at once until the loop is back on its grid.

#include <atomic>
#include <cstdint>
#include <memory>

#include "controller/momentum_observer.hpp"
#include "hardware/arm_interface.hpp"
#include "loop/loop_channels.hpp"
#include "loop/loop_config.hpp"
#include "loop/loop_result.hpp"
#include "planner/plan_follower.hpp"

namespace rrr {

class AdaptiveController;

class ControlLoop {
 public:
  /// Builds plant and controller; throws ConfigError or std::invalid_argument
  /// on bad input. `telemetry` may be null (no samples handed off).
  ControlLoop(const LoopConfig& config, SpscRing<TickSample>* telemetry);
  ControlLoop(const LoopConfig& config, const LoopChannels& channels);
  /// With the arm given (null: the simulated arm, the configuration's plant
  /// and sensors). The controller is the same for every arm.
  ControlLoop(const LoopConfig& config, const LoopChannels& channels, std::unique_ptr<hardware::ArmInterface> arm);
  ~ControlLoop();

  /// Runs until the duration is over, `stop` becomes true, or a fault.
  /// Real-time safe after the first tick. Call once.
  void run(const std::atomic<bool>& stop) noexcept;

  const LoopResult& result() const noexcept { return result_; }
  /// Ticks done so far (any thread).
  std::int64_t ticks_done() const noexcept { return ticks_done_.load(std::memory_order_acquire); }
  const LoopConfig& config() const noexcept { return config_; }

 private:
  void finish_fault_text();
  void emit(LoopEvent::Kind kind, LoopMode mode, std::int64_t tick, std::int64_t seq,
            const char* reason = nullptr, bool planner_goal = false) noexcept;
  // nullptr: applied; else why not (static storage), the trajectory unchanged.
  const char* apply_command(const LoopCommand& cmd, double t, const PlantState& x) noexcept;
  TickSample* claim_sample(bool wait) noexcept;
  void safe_stop(std::int64_t k, double period, std::int64_t epoch_offset_us) noexcept;
  // The planner's part of tick k: hand over the measured state every
  // planner period (offline: and wait for its answer), follow what arrived.
  // False: offline, the planner did not answer within its timeout (a fault).
  bool exchange_with_planner(std::int64_t k, double t, const PlantState& x, const std::atomic<bool>& stop) noexcept;
  void take_plan(const planner::PlanMessage& m, std::int64_t k, double t) noexcept;
  DesiredState desired_at(double t) const noexcept;
  // theta^ after tick k into the parameter ring (adaptive law only).
  void hand_parameters(std::int64_t k, double t, std::int64_t utime, bool run_ended) noexcept;

  LoopConfig config_;
  LoopChannels channels_;
  SpscRing<TickSample>* telemetry_;
  std::unique_ptr<hardware::ArmInterface> arm_;  // read(): the state the controller sees; write(): tau over the tick
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<MomentumObserver> observer_;  // "controller.observer": null when off
  AdaptiveController* adaptive_ = nullptr;  // controller_ (or the law inside it) when the law is adaptive
  // Lambda of a law with a sliding variable (sliding_mode, adaptive), 1/s;
  // empty for the others. The telemetry's s is formed with it.
  JointVector sliding_lambda_;
  long parameter_every_ = 1;  // ticks between two parameter samples (parameter_sample_every)
  std::int64_t law_tick_ = -1;  // the last tick whose law ran
  JointVector delayed_torque_;  // computed last tick, applied this tick (torque_delay_ticks = 1)
  QuinticTrajectory trajectory_;
  LoopResult result_;
  std::atomic<std::int64_t> ticks_done_{0};
  // Fault details recorded on the RT thread as plain values; text built later.
  int fault_kind_ = 0, fault_flag_ = 0;
  bool safe_stop_failed_ = false;  ///< the safe stop's own step failed ...
  int safe_stop_flag_ = 0;         ///< ... with this flag
  LimitCheck fault_limit_;
  LoopCommand command_scratch_;  // a member: no 2 kB to construct per tick
  std::int64_t fault_tick_ = -1;
  bool stick_slip_ = false;  // the plant has friction modes for the samples to carry
  // The planner (config.planner.enabled, with both planner channels): the
  // plan followed, and the scratch an answer is popped into (17 kB: a member).
  bool planner_on_ = false;     // states handed over, answers taken
  bool follow_plans_ = false;   // and followed (planner.follow; false: shadow mode)
  long planner_every_ = 0;  // ticks between two states handed to the planner
  std::int64_t goal_generation_ = 0;  // 0: planner.goal_q; +1 per planner goal applied
  bool resumed_ = false;           // the planner was idle: tell it with the next state
  bool takeover_pending_ = false;  // a planner goal came while a command had the arm: the trajectory keeps it until the first plan
  planner::PlanFollower follower_;
};

}  // namespace rrr
