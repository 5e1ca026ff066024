#pragma once
/// \file control_app.hpp
/// The whole of rrr_control as one object: the control loop on its own
/// (real-time) thread, the telemetry publisher and the command server on
/// theirs, and the preallocated rings between them. main() and the tests use
/// it the same way:
///
///   ControlApp app(config, lcm_or_null, trace_file_or_null);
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

#include "app/control_loop.hpp"
#include "app/lcm_bridge.hpp"

namespace rrr {

class ControlApp {
 public:
  /// `lcm` may be null (no telemetry, no commands); `trace` may be null.
  /// `telemetry_capacity`: samples the ring holds before the loop drops (real
  /// time) or waits (batch).
  ControlApp(const LoopConfig& config, lcm::LCM* lcm, std::FILE* trace, std::size_t telemetry_capacity = 1 << 15);
  ~ControlApp();

  void start(const std::atomic<bool>& stop);
  /// Joins the loop, drains and stops the publisher and the command server,
  /// publishes the final status.
  const LoopResult& wait();
  bool done() const noexcept { return loop_done_.load(std::memory_order_acquire); }
  std::int64_t ticks_done() const noexcept { return loop_->ticks_done(); }
  std::int64_t published() const noexcept { return publisher_.published(); }
  std::int64_t publish_failures() const noexcept { return publisher_.publish_failures(); }
  const CommandCounters& counters() const noexcept { return counters_; }
  /// Set by the real-time settings of the loop thread (empty if all applied).
  const std::string& warnings() const noexcept { return warnings_; }

 private:
  LoopConfig config_;
  SpscRing<TickSample> samples_;
  SpscRing<LoopEvent> events_;
  SpscRing<LoopCommand> commands_;
  std::atomic<std::int64_t> emergency_stop_{-1};
  CommandCounters counters_;
  std::unique_ptr<ControlLoop> loop_;
  TelemetryPublisher publisher_;
  std::unique_ptr<CommandServer> server_;
  std::thread rt_;
  std::atomic<bool> loop_done_{false};
  std::string warnings_;
  bool waited_ = false;
};

}  // namespace rrr
