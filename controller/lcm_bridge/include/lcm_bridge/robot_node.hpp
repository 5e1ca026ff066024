#pragma once
/// \file robot_node.hpp
/// A simulated robot that behaves like a real one (rrr_robot): the plant,
/// its friction and its sensors on the robot's own servo clock, RobotServo
/// (controller/hardware) deciding each tick's torque, and LCM on the wire.
///
/// Threads:
/// - the servo thread (run(), the caller's): absolute deadlines t_j = t_0 + j T;
///   each tick it takes the received commands, measures, runs RobotServo,
///   hands the state to the publisher and steps the plant to t_j+1. No
///   allocation, no I/O, no locks after start-up;
/// - the receiver: LCM's handle loop; it decodes each robot_command_t and
///   queues it (SpscRing) with a malformed mark for what does not decode;
/// - the publisher: publishes robot_state_t for each tick the servo hands it,
///   woken by a semaphore.
///
/// Input: robot_command_t on LcmSettings::robot_command_channel.
/// Output: robot_state_t on LcmSettings::robot_state_channel, every tick.
/// Units: s, rad, rad/s, N m; times in messages in us.

#include <lcm/lcm-cpp.hpp>
#include <semaphore.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "hardware/robot_servo.hpp"
#include "loop/duration_histogram.hpp"
#include "loop/loop_config.hpp"
#include "loop/spsc_ring.hpp"

namespace rrr {

/// What a robot run did (printed as its summary).
struct RobotRunResult {
  std::int64_t ticks = 0;              ///< servo ticks run (states published or dropped)
  std::int64_t overruns = 0;           ///< ticks whose work ended after the next deadline
  DurationHistogram wake_latency;      ///< wake-up minus deadline, ns
  DurationHistogram compute;           ///< a tick's work, ns
  /// State-to-command round trip, ns: from the tick handing state j to the
  /// publisher to the arrival (at the receiver) of the accepted command that
  /// answers j. Every accepted command (resets and late ones included).
  DurationHistogram round_trip;
  std::int64_t states_dropped = 0;     ///< states the publisher had no room for (not published)
  std::int64_t commands_overflow = 0;  ///< commands the receiver had no room for (not seen by the servo)
  std::int64_t receive_errors = 0;     ///< LCM handle errors
  std::int64_t first_braking_tick = -1;  ///< the first tick in BRAKING or FAULT after one in OK; -1 none
  std::int64_t last_braking_tick = -1;   ///< the last such tick; -1 none
  std::int64_t brakings = 0;             ///< changes from OK to BRAKING or FAULT
  hardware::RobotCounters counters;
  hardware::RobotMode final_mode = hardware::RobotMode::kBraking;
  std::string final_reason;
  std::string stop_reason;             ///< "completed", "signal", "plant: ..." (integrator failure)
  PlantState final_state;
};

/// The run as JSON (rrr_robot's summary): ticks, timing (us), every counter,
/// the final mode and state. Start-up / shut-down only.
nlohmann::json robot_summary_json(const LoopConfig& config, const RobotRunResult& r);

class RobotNode {
 public:
  /// `lcm` is the node's: only its receiver thread may handle() it (a second
  /// handler thread would make two producers of the command ring).
  /// Builds the plant, sensors and servo from `config` (its arm, plant.*,
  /// sensing, limits, loop.rate_hz, loop.duration_s, servo) and subscribes.
  /// Throws std::invalid_argument naming the field when something cannot run
  /// on a robot (loop.offline, controller.torque_delay_ticks: the wire is the
  /// delay) or a servo setting is out of range.
  RobotNode(const LoopConfig& config, lcm::LCM& lcm);
  ~RobotNode();
  RobotNode(const RobotNode&) = delete;
  RobotNode& operator=(const RobotNode&) = delete;

  /// Runs the servo clock on the calling thread for loop.duration_s (0: until
  /// `stop`), then stops the receiver and publisher.
  RobotRunResult run(const std::atomic<bool>& stop);

 private:
  struct Received;
  struct StateSample;
  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void publish_loop();

  LoopConfig config_;
  lcm::LCM& lcm_;
  lcm::Subscription* subscription_ = nullptr;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<JointSensors> sensors_;
  std::unique_ptr<hardware::RobotServo> servo_;
  std::unique_ptr<SpscRing<Received>> received_;
  std::unique_ptr<SpscRing<StateSample>> states_;
  std::atomic<std::int64_t> commands_overflow_{0};
  std::atomic<std::int64_t> receive_errors_{0};
  std::atomic<bool> stop_threads_{false};
  sem_t wake_publisher_;
  std::thread receiver_, publisher_;
};

}  // namespace rrr
