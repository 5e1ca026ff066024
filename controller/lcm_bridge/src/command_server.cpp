#include "lcm_bridge/command_server.hpp"

#include <chrono>

#include "lcm_bridge/command_decoder.hpp"
#include "lcm_bridge/planner_input_decoder.hpp"
#include "rrr_msgs/command_t.hpp"

namespace rrr {

CommandServer::CommandServer(lcm::LCM& lcm, const LoopConfig& config, SpscRing<LoopCommand>& commands,
                             std::atomic<std::int64_t>& emergency_stop, const std::atomic<bool>& commands_closed,
                             BridgeCounters& counters, TelemetryPublisher& status, const ControlLoop& loop,
                             PlannerWorker* planner)
    : lcm_(lcm),
      config_(config),
      commands_(commands),
      emergency_stop_(emergency_stop),
      commands_closed_(commands_closed),
      counters_(counters),
      loop_(loop),
      status_(status),
      planner_(planner) {
  if (planner_) {
    arm_ = config_.controller_arm_model();
    last_goal_ = config_.planner.goal_q;
  }
  subscription_ = lcm_.subscribe(config_.lcm.command_channel, &CommandServer::on_message, this);
  goal_subscription_ = lcm_.subscribe(config_.lcm.planner_goal_channel, &CommandServer::on_planner_goal, this);
  obstacles_subscription_ = lcm_.subscribe(config_.lcm.obstacles_channel, &CommandServer::on_obstacles, this);
  goal_subscription_->setQueueCapacity(1000);
  obstacles_subscription_->setQueueCapacity(1000);
  // LCM queues 30 messages per subscription by default and drops the rest
  // silently when the handler falls behind: a burst of commands must instead
  // be answered one by one (accepted, or rejected as "queue full").
  subscription_->setQueueCapacity(100000);
}

CommandServer::~CommandServer() {
  stop();
  if (subscription_) lcm_.unsubscribe(subscription_);
  if (goal_subscription_) lcm_.unsubscribe(goal_subscription_);
  if (obstacles_subscription_) lcm_.unsubscribe(obstacles_subscription_);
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
    status_.publish_status(seq, false, reason, std::nullopt, false, config_.lcm.command_channel);
    return;
  }
  if (v == CommandVerdict::kAccepted && commands_closed_.load(std::memory_order_acquire)) {
    // Valid, but the loop has stopped taking commands: it will never apply it.
    counters_.not_applied.fetch_add(1);
    status_.publish_status(seq, false, "not applied: the loop has stopped and takes no more commands", std::nullopt, false,
                          config_.lcm.command_channel);
    return;
  }
  // The acceptance's tick: the last one the loop had finished before it could
  // see the command, which it therefore takes at a later tick (-1: none yet).
  const std::int64_t tick_before = loop_.ticks_done() - 1;
  if (v == CommandVerdict::kAccepted && emergency) {
    std::int64_t expected = -1;
    emergency_stop_.compare_exchange_strong(expected, seq < 0 ? 0 : seq);
    counters_.accepted.fetch_add(1);
    status_.publish_status(seq, true, "", tick_before, false, config_.lcm.command_channel);
    return;
  }
  if (v == CommandVerdict::kAccepted && !commands_.try_push(scratch_)) {
    reason = "command queue full (the loop applies at most 8 commands per tick)";
    counters_.rejected.fetch_add(1);
    status_.publish_status(seq, false, reason, std::nullopt, false, config_.lcm.command_channel);
    return;
  }
  if (v == CommandVerdict::kRejected) {
    counters_.rejected.fetch_add(1);
    status_.publish_status(seq, false, reason, std::nullopt, false, config_.lcm.command_channel);
    return;
  }
  counters_.accepted.fetch_add(1);
  status_.publish_status(seq, true, "", tick_before, false, config_.lcm.command_channel);
}

bool CommandServer::queue_and_answer(const LoopCommand& cmd, const std::string& channel) {
  if (commands_closed_.load(std::memory_order_acquire)) {
    counters_.not_applied.fetch_add(1);
    status_.publish_status(cmd.seq, false, "not applied: the loop has stopped and takes no more commands", std::nullopt,
                           false, channel);
    return false;
  }
  const std::int64_t tick_before = loop_.ticks_done() - 1;
  if (!commands_.try_push(cmd)) {
    counters_.rejected.fetch_add(1);
    status_.publish_status(cmd.seq, false, "command queue full (the loop applies at most 8 commands per tick)",
                           std::nullopt, false, channel);
    return false;
  }
  counters_.accepted.fetch_add(1);
  status_.publish_status(cmd.seq, true, "", tick_before, false, channel);
  return true;
}

bool CommandServer::refused_planner_off(std::int64_t seq, const std::string& channel) {
  if (planner_) return false;
  counters_.rejected.fetch_add(1);
  status_.publish_status(seq, false, "the planner is off (planner.enabled false)", std::nullopt, false, channel);
  return true;
}

void CommandServer::on_planner_goal(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  std::int64_t seq = planner_input_seq(rbuf->data, static_cast<int>(rbuf->data_size));
  std::string reason;
  if (refused_planner_off(seq, channel)) return;
  CommandVerdict v = decode_planner_goal(rbuf->data, static_cast<int>(rbuf->data_size), config_, *arm_,
                                               last_goal_, scratch_, seq, reason);
  if (v == CommandVerdict::kAccepted) {
    // No plan can end where a sphere that stays put leaves the arm no room.
    const double t_now = static_cast<double>(loop_.ticks_done()) * config_.period_s();
    if (auto why = planner_->goal_blocked(scratch_.waypoints[0].q, t_now)) {
      reason = *why;
      v = CommandVerdict::kRejected;
    }
  }
  if (v != CommandVerdict::kAccepted) {
    (v == CommandVerdict::kMalformed ? counters_.malformed : counters_.rejected).fetch_add(1);
    status_.publish_status(seq, false, reason, std::nullopt, false, channel);
    return;
  }
  if (queue_and_answer(scratch_, channel)) last_goal_ = scratch_.waypoints[0].q;  // the next pose IK's seed
}

void CommandServer::on_obstacles(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  std::int64_t seq = planner_input_seq(rbuf->data, static_cast<int>(rbuf->data_size));
  std::string reason;
  if (refused_planner_off(seq, channel)) return;
  std::vector<planner::SphereObstacle> spheres;
  const CommandVerdict v = decode_obstacles(rbuf->data, static_cast<int>(rbuf->data_size),
                                            config_.planner.settings.max_obstacles, spheres, seq, reason);
  if (v == CommandVerdict::kAccepted && commands_closed_.load(std::memory_order_acquire)) {
    counters_.not_applied.fetch_add(1);  // the planner thread has stopped with the loop
    status_.publish_status(seq, false, "not applied: the loop has stopped and takes no more commands", std::nullopt,
                           false, channel);
    return;
  }
  if (v == CommandVerdict::kAccepted) {
    // The centres are where the spheres are at the loop's next tick, the first that can see them.
    const std::int64_t tick_before = loop_.ticks_done() - 1;
    if (auto why = planner_->offer_obstacles(spheres, static_cast<double>(tick_before + 1) * config_.period_s())) {
      counters_.rejected.fetch_add(1);
      status_.publish_status(seq, false, *why, std::nullopt, false, channel);
      return;
    }
    counters_.accepted.fetch_add(1);
    // Taken: obstacles are the world, not a request. When they leave the
    // goal in force no room, the answer says so.
    const auto blocked = planner_->goal_blocked(last_goal_, static_cast<double>(tick_before + 1) * config_.period_s());
    status_.publish_status(seq, true, blocked ? "taken, but " + *blocked + ": the arm will stop short of its goal" : "",
                           tick_before, false, channel);
    return;
  }
  (v == CommandVerdict::kMalformed ? counters_.malformed : counters_.rejected).fetch_add(1);
  status_.publish_status(seq, false, reason, std::nullopt, false, channel);
}

}  // namespace rrr
