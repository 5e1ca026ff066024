#pragma once
/// \file control_app.hpp
/// The whole of rrr_control as one object: the control loop on its own
/// (real-time) thread, the telemetry publisher and the command server on
/// theirs, the planner thread when config.planner.enabled, and the
/// preallocated rings between them. main() and the tests use
/// it the same way:
///
///   ControlApp app(config, lcm_or_null, trace_or_null);
///   app.start(stop_flag);            // threads run
///   ... app.ticks_done() ...         // progress from any thread
///   const LoopResult& r = app.wait();
///
/// Start-up (constructor, start) allocates and may throw; after that the loop
/// thread does not.

#include <atomic>
#include <cstdio>
#include <memory>
#include <thread>

#include "lcm_bridge/bridge_counters.hpp"
#include "lcm_bridge/command_server.hpp"
#include "lcm_bridge/lcm_arm.hpp"
#include "lcm_bridge/planner_worker.hpp"
#include "lcm_bridge/telemetry_publisher.hpp"
#include "lcm_bridge/trace_writer.hpp"
#include "loop/control_loop.hpp"
#include "loop/realtime_settings.hpp"

namespace rrr {

class ControlApp {
 public:
  /// `lcm` may be null (no telemetry, no commands); `trace` may be null.
  /// `telemetry_capacity`: samples the ring holds before the loop drops (real
  /// time) or waits (offline mode). The default, 2^13, is 8.2 s of a 1 kHz
  /// loop (0.82 s at 10 kHz) for the publisher to fall behind by, in about
  /// 6 MiB of locked memory (2^15 took 24 MiB and put rrr_control over its
  /// 32 MiB target).
  ControlApp(const LoopConfig& config, lcm::LCM* lcm, TraceWriter* trace, std::size_t telemetry_capacity = 1 << 13);
  ~ControlApp();

  /// Starts the threads. The loop thread first applies the real-time
  /// settings (not offline), each refusal reported to `warn` as it happens
  /// (default: stderr). `around_run`, if given, is called on the loop thread
  /// with true just before the loop runs and false just after (instrumentation:
  /// the tests count the loop thread's allocations with it).
  void start(const std::atomic<bool>& stop, std::function<void(const std::string&)> warn = {},
             std::function<void(bool)> around_run = {});
  /// Joins the loop, answers commands it never applied, drains and stops the
  /// publisher and the command server, publishes the final status.
  const LoopResult& wait();
  bool done() const noexcept { return loop_done_.load(std::memory_order_acquire); }
  std::int64_t ticks_done() const noexcept { return loop_->ticks_done(); }
  const BridgeCounters& counters() const noexcept { return counters_; }
  /// The real-time settings granted to the loop thread (valid after wait()).
  const RealtimeGrant& realtime_grant() const noexcept { return grant_; }
  /// The link to a remote arm (arm.kind "lcm"; valid after wait()); null for the simulated arm.
  const LinkFigures* link() const noexcept { return lcm_arm_ ? &link_ : nullptr; }
  /// The remote arm (arm.kind "lcm"), for progress lines; null otherwise.
  const LcmArm* lcm_arm() const noexcept { return lcm_arm_; }
  /// The planner thread's report (valid after wait()); null when the planner is off.
  const PlannerReport* planner_report() const noexcept { return planner_ ? &planner_->report() : nullptr; }

 private:
  LoopConfig config_;
  SpscRing<TickSample> samples_;
  SpscRing<LoopEvent> events_;
  SpscRing<ParameterSample> parameters_;  // theta^ (adaptive law), 10 s of samples at one per 10 ms
  SpscRing<LoopCommand> commands_;
  SpscRing<planner::MeasuredState> planner_states_;  // loop -> planner thread
  SpscRing<planner::PlanMessage> plans_;             // planner thread -> loop
  std::unique_ptr<PlannerWorker> planner_;           // config.planner.enabled
  std::atomic<std::int64_t> emergency_stop_{-1};
  std::atomic<bool> commands_closed_{false};
  BridgeCounters counters_;
  TraceWriter* trace_;
  // arm.kind "lcm": the arm the loop owns, connected at construction (its
  // first state is the loop's initial state); null for the simulated arm.
  std::unique_ptr<hardware::ArmInterface> connect_arm();
  LcmArm* lcm_arm_ = nullptr;
  LinkFigures link_;
  std::unique_ptr<ControlLoop> loop_;
  TelemetryPublisher publisher_;
  std::unique_ptr<CommandServer> server_;
  std::thread rt_;
  std::atomic<bool> loop_done_{false};
  RealtimeGrant grant_;
  bool waited_ = false;
};

}  // namespace rrr
