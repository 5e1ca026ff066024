#pragma once
/// \file lcm_bridge.hpp
/// Wires the control loop to LCM, off the real-time thread:
///   - TelemetryPublisher drains the loop's sample and event rings on its own
///     thread and publishes arm_state_t (or arm_state_batch_t), loop_timing_t
///     and status_t; it also writes the optional trace CSV.
///   - CommandServer receives command_t on its own thread, decodes and
///     validates it, answers on the status channel, and hands accepted
///     commands to the loop through a lock-free ring (emergency stop through
///     an atomic, so it is never refused).
/// The real-time thread never encodes, allocates, locks or calls into LCM.

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "app/control_loop.hpp"
#include "rrr_msgs/arm_state_batch_t.hpp"
#include "rrr_msgs/arm_state_t.hpp"
#include "rrr_msgs/command_t.hpp"
#include "rrr_msgs/loop_timing_t.hpp"
#include "rrr_msgs/status_t.hpp"

namespace rrr {

/// The arm state message of a tick.
rrr_msgs::arm_state_t to_state_message(const TickSample& s);
/// The timing message of a tick; period in s.
rrr_msgs::loop_timing_t to_timing_message(const TickSample& s, double period_s);

enum class CommandVerdict { kAccepted, kRejected, kMalformed };

/// Decodes and validates the bytes of a command_t. On kAccepted, `out` holds
/// the command for the loop (or `emergency` is true); on kRejected or
/// kMalformed, `reason` says why. `seq` is the command's seq when it could be
/// read (else -1). Never throws, never allocates more than the reason text;
/// waypoint counts are checked before decoding, so a huge count costs nothing.
CommandVerdict decode_command(const void* data, int size, const JointLimits& limits, LoopCommand& out,
                              bool& emergency, std::int64_t& seq, std::string& reason) noexcept;

/// Counters shared by the publisher and the command server (any thread).
struct CommandCounters {
  std::atomic<std::int64_t> accepted{0}, rejected{0}, malformed{0};
};

class TelemetryPublisher {
 public:
  /// `lcm` may be null (no publishing; the trace CSV still works).
  TelemetryPublisher(lcm::LCM* lcm, const LoopConfig& config, SpscRing<TickSample>& samples,
                     SpscRing<LoopEvent>& events, const CommandCounters& counters, std::FILE* trace);
  ~TelemetryPublisher();
  void start();
  /// Drains what is left after `loop_done` and stops the thread.
  void finish();
  std::int64_t published() const noexcept { return published_.load(); }
  /// publish() calls that LCM reported as failed (e.g. a full send buffer).
  std::int64_t publish_failures() const noexcept { return failures_.load(); }
  /// After finish(): the final status, with the fault text if any.
  void publish_final(const std::string& fault) {
    fault_ = fault;
    publish_status(-1, true, "");
  }
  /// Publishes a status message now (command answers; any thread).
  void publish_status(std::int64_t command_seq, bool accepted, const std::string& reason);

 private:
  void run();
  void publish_sample(const TickSample& s);
  void flush_batch();
  void pace();

  lcm::LCM* lcm_;
  const LoopConfig& config_;
  SpscRing<TickSample>& samples_;
  SpscRing<LoopEvent>& events_;
  const CommandCounters& counters_;
  std::FILE* trace_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<std::int64_t> published_{0};
  std::atomic<std::int64_t> failures_{0};
  std::atomic<std::int64_t> last_tick_{0};
  std::atomic<int> mode_{LoopEvent::kRunning};
  std::string fault_;
  rrr_msgs::arm_state_batch_t batch_;
  long batch_size_;
  std::chrono::duration<double> min_gap_;
  std::chrono::steady_clock::time_point next_send_{};
};

class CommandServer {
 public:
  CommandServer(lcm::LCM& lcm, const LoopConfig& config, SpscRing<LoopCommand>& commands,
                std::atomic<std::int64_t>& emergency_stop, CommandCounters& counters, TelemetryPublisher& status);
  ~CommandServer();
  void start();
  void stop();

 private:
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM& lcm_;
  const LoopConfig& config_;
  SpscRing<LoopCommand>& commands_;
  std::atomic<std::int64_t>& emergency_stop_;
  CommandCounters& counters_;
  TelemetryPublisher& status_;
  lcm::Subscription* subscription_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  LoopCommand scratch_;
};

}  // namespace rrr
