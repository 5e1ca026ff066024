#pragma once
/// \file telemetry_publisher.hpp
/// Drains the loop's sample and event rings on its own thread and publishes
/// arm_state_t (or arm_state_batch_t), loop_timing_t and status_t, and with
/// the adaptive law parameter_estimate_t; writes the optional trace. Never on the real-time thread. Computes each sample's
/// derived fields (qdd, tool pose: TickDerivation) before both.
///
/// Thread contract: start() / finish() / publish_final() from the owning
/// thread; publish_status() from any thread (LCM's publish is thread-safe).

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "lcm_bridge/bridge_counters.hpp"
#include "lcm_bridge/trace_writer.hpp"
#include "loop/loop_channels.hpp"
#include "loop/loop_config.hpp"
#include "loop/loop_result.hpp"
#include "rrr_msgs/arm_state_batch_t.hpp"
#include "rrr_msgs/parameter_estimate_t.hpp"

namespace rrr {

class TelemetryPublisher {
 public:
  /// `lcm` may be null (no publishing; the trace still works); `trace` may be null.
  TelemetryPublisher(lcm::LCM* lcm, const LoopConfig& config, SpscRing<TickSample>& samples,
                     SpscRing<LoopEvent>& events, BridgeCounters& counters, TraceWriter* trace);
  ~TelemetryPublisher();
  /// Before start(), with the adaptive law: drain `ring` too and publish
  /// each ParameterSample as a parameter_estimate_t, completed with what
  /// does not change during the run (the controller model's names,
  /// `adaptation`'s theta^(0) and Gamma, the plant's truth). Allocates.
  void publish_parameters_from(SpscRing<ParameterSample>& ring, const LoopResult::Adaptation& adaptation);
  void start();
  /// Drains what is left (the loop has ended) and stops the thread.
  void finish();
  /// After finish(): the final status, with the fault text and the loop's
  /// own loss counters (events and samples dropped).
  void publish_final(const LoopResult& result);
  /// Publishes a status message now (command answers; any thread). `tick`:
  /// the status's tick (none: the last tick this thread has seen);
  /// `applied`: the answer that a command was applied (at `tick`);
  /// `answered_channel`: the channel the answered message came on ("": none).
  void publish_status(std::int64_t command_seq, bool accepted, const std::string& reason,
                      std::optional<std::int64_t> tick = std::nullopt, bool applied = false,
                      const std::string& answered_channel = {});

 private:
  void run();
  void publish_sample(TickSample& s);  // fills the sample's derived fields
  void flush_batch();
  void publish_timing(const TickSample& s);
  void publish_parameters(const ParameterSample& p);
  void drain_parameters();
  void pace();

  lcm::LCM* lcm_;
  const LoopConfig& config_;
  SpscRing<TickSample>& samples_;
  SpscRing<LoopEvent>& events_;
  SpscRing<ParameterSample>* parameters_ = nullptr;  // null: no adaptive law, or no LCM
  rrr_msgs::parameter_estimate_t parameter_msg_;      // the constant fields filled once
  BridgeCounters& counters_;
  TraceWriter* trace_;
  TickDerivation derive_;  // qdd and tool pose from each sample, with this thread's own model
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<std::int64_t> last_tick_{0};
  std::atomic<int> mode_{static_cast<int>(LoopMode::kRunning)};
  std::mutex final_mutex_;  // guards the final figures below (read by publish_status)
  std::string fault_;
  std::int64_t events_dropped_ = 0, telemetry_dropped_ = 0, parameters_dropped_ = 0;
  rrr_msgs::arm_state_batch_t batch_;
  TickSample last_batched_{};  // the newest sample in batch_, for its timing message
  long batch_size_;
  std::chrono::duration<double> min_gap_;
  std::chrono::steady_clock::time_point next_send_{};
};

}  // namespace rrr
