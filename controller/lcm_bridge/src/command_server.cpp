#include "lcm_bridge/command_server.hpp"

#include <chrono>

#include "lcm_bridge/command_decoder.hpp"
#include "rrr_msgs/command_t.hpp"

namespace rrr {

CommandServer::CommandServer(lcm::LCM& lcm, const LoopConfig& config, SpscRing<LoopCommand>& commands,
                             std::atomic<std::int64_t>& emergency_stop, const std::atomic<bool>& commands_closed,
                             BridgeCounters& counters, TelemetryPublisher& status, const ControlLoop& loop)
    : lcm_(lcm),
      config_(config),
      commands_(commands),
      emergency_stop_(emergency_stop),
      commands_closed_(commands_closed),
      counters_(counters),
      loop_(loop),
      status_(status) {
  subscription_ = lcm_.subscribe(config_.lcm.command_channel, &CommandServer::on_message, this);
  // LCM queues 30 messages per subscription by default and drops the rest
  // silently when the handler falls behind: a burst of commands must instead
  // be answered one by one (accepted, or rejected as "queue full").
  subscription_->setQueueCapacity(100000);
}

CommandServer::~CommandServer() {
  stop();
  if (subscription_) lcm_.unsubscribe(subscription_);
}

void CommandServer::start() {
  thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      if (lcm_.handleTimeout(50) < 0) {
        // Counted and reported; a short pause keeps a broken socket from spinning a core.
        counters_.receive_errors.fetch_add(1);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  });
}

void CommandServer::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void CommandServer::on_message(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  bool emergency = false;
  std::int64_t seq = -1;
  std::string reason;
  const CommandVerdict v =
      decode_command(rbuf->data, static_cast<int>(rbuf->data_size), config_.limits, scratch_, emergency, seq, reason);
  if (v == CommandVerdict::kMalformed) {
    counters_.malformed.fetch_add(1);
    status_.publish_status(seq, false, reason);
    return;
  }
  if (v == CommandVerdict::kAccepted && commands_closed_.load(std::memory_order_acquire)) {
    // Valid, but the loop has stopped taking commands: it will never apply it.
    counters_.not_applied.fetch_add(1);
    status_.publish_status(seq, false, "not applied: the loop has stopped and takes no more commands");
    return;
  }
  // The acceptance's tick: the last one the loop had finished before it could
  // see the command, which it therefore takes at a later tick (-1: none yet).
  const std::int64_t tick_before = loop_.ticks_done() - 1;
  if (v == CommandVerdict::kAccepted && emergency) {
    std::int64_t expected = -1;
    emergency_stop_.compare_exchange_strong(expected, seq < 0 ? 0 : seq);
    counters_.accepted.fetch_add(1);
    status_.publish_status(seq, true, "", tick_before);
    return;
  }
  if (v == CommandVerdict::kAccepted && !commands_.try_push(scratch_)) {
    reason = "command queue full (the loop applies at most 8 commands per tick)";
    counters_.rejected.fetch_add(1);
    status_.publish_status(seq, false, reason);
    return;
  }
  if (v == CommandVerdict::kRejected) {
    counters_.rejected.fetch_add(1);
    status_.publish_status(seq, false, reason);
    return;
  }
  counters_.accepted.fetch_add(1);
  status_.publish_status(seq, true, "", tick_before);
}

}  // namespace rrr
