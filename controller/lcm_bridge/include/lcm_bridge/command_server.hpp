#pragma once
/// \file command_server.hpp
/// Receives command_t on its own thread, decodes and validates it, answers
/// every command on the status channel, and hands accepted ones to the loop
/// through a lock-free ring (an emergency stop through an atomic, so it is
/// never refused while the loop runs). Once the loop takes no more commands,
/// each new one is answered "not applied" with the reason.
///
/// The planner's inputs come the same way: planner_goal_t (lcm.planner_goal_
/// channel) is validated, its task-space goal solved by the IK, and queued
/// to the loop like a command; obstacles_t (lcm.obstacles_channel) is
/// validated and offered to the planner thread. Both are answered like a
/// command (status_t.answered_channel names the channel), and refused with
/// the reason while the planner is off.

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "lcm_bridge/bridge_counters.hpp"
#include "lcm_bridge/planner_worker.hpp"
#include "lcm_bridge/telemetry_publisher.hpp"
#include "loop/control_loop.hpp"
#include "loop/loop_channels.hpp"
#include "loop/loop_config.hpp"

namespace rrr {

class CommandServer {
 public:
  /// `loop`: read for its ticks done, the acceptance's tick (status_t.tick).
  /// `planner`: the planner thread (null: the planner is off).
  CommandServer(lcm::LCM& lcm, const LoopConfig& config, SpscRing<LoopCommand>& commands,
                std::atomic<std::int64_t>& emergency_stop, const std::atomic<bool>& commands_closed,
                BridgeCounters& counters, TelemetryPublisher& status, const ControlLoop& loop,
                PlannerWorker* planner = nullptr);
  ~CommandServer();
  void start();
  void stop();

 private:
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_planner_goal(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_obstacles(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  // Queues an accepted command (or planner goal) and answers it on arrival; false: refused (closed, full).
  bool queue_and_answer(const LoopCommand& cmd, const std::string& channel);
  // Answers a planner input "the planner is off" when it is; true: answered.
  bool refused_planner_off(std::int64_t seq, const std::string& channel);

  lcm::LCM& lcm_;
  const LoopConfig& config_;
  SpscRing<LoopCommand>& commands_;
  std::atomic<std::int64_t>& emergency_stop_;
  const std::atomic<bool>& commands_closed_;
  BridgeCounters& counters_;
  const ControlLoop& loop_;
  TelemetryPublisher& status_;
  PlannerWorker* planner_;
  std::unique_ptr<ArmModel> arm_;  // the controller's model, for pose goals' IK (planner on)
  JointVector last_goal_;          // the last planner goal queued (the pose IK's seed), rad
  lcm::Subscription* subscription_ = nullptr;
  lcm::Subscription* goal_subscription_ = nullptr;
  lcm::Subscription* obstacles_subscription_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  LoopCommand scratch_;
};

}  // namespace rrr
