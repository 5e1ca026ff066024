#pragma once
/// \file command_server.hpp
/// Receives command_t on its own thread, decodes and validates it, answers
/// every command on the status channel, and hands accepted ones to the loop
/// through a lock-free ring (an emergency stop through an atomic, so it is
/// never refused while the loop runs). Once the loop takes no more commands,
/// each new one is answered "not applied" with the reason.

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "lcm_bridge/bridge_counters.hpp"
#include "lcm_bridge/telemetry_publisher.hpp"
#include "loop/control_loop.hpp"
#include "loop/loop_channels.hpp"
#include "loop/loop_config.hpp"

namespace rrr {

class CommandServer {
 public:
  /// `loop`: read for its ticks done, the acceptance's tick (status_t.tick).
  CommandServer(lcm::LCM& lcm, const LoopConfig& config, SpscRing<LoopCommand>& commands,
                std::atomic<std::int64_t>& emergency_stop, const std::atomic<bool>& commands_closed,
                BridgeCounters& counters, TelemetryPublisher& status, const ControlLoop& loop);
  ~CommandServer();
  void start();
  void stop();

 private:
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM& lcm_;
  const LoopConfig& config_;
  SpscRing<LoopCommand>& commands_;
  std::atomic<std::int64_t>& emergency_stop_;
  const std::atomic<bool>& commands_closed_;
  BridgeCounters& counters_;
  const ControlLoop& loop_;
  TelemetryPublisher& status_;
  lcm::Subscription* subscription_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  LoopCommand scratch_;
};

}  // namespace rrr
