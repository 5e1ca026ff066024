#pragma once
/// \file lcm_arm.hpp
/// An arm on the other side of a wire: ArmInterface over LCM, the
/// controller's side of the contract in controller/hardware/README.md. The
/// robot (rrr_robot, or a driver for a real arm) publishes robot_state_t
/// every servo tick; the loop answers each state it reads with one
/// robot_command_t, and is paced by the states (event-driven, libfranka's
/// callback): read() waits for the next state.
///
/// Threads:
/// - the receiver (LCM's handle loop on this arm's own lcm::LCM): decodes each
///   robot_state_t, drops duplicates and out-of-order ones (counted), counts the
///   seqs it never saw, and queues the state with its arrival time;
/// - the loop's (read / write): takes the newest queued state (the older ones
///   are counted as missed: never answered), hands the command over;
/// - the publisher: publishes each command, woken by a semaphore, and
///   measures the state-to-command latency (the state's arrival at the
///   receiver to the command's publish returning).
///
/// Start-up: the constructor opens LCM and starts the threads; connect()
/// waits arm.connect_timeout_ms for the robot's first state, checks its joint
/// count, and takes its q, qd as the loop's initial state. The first read(): if the robot is braking (start-up, or a
/// controller restarted against it), a RESET answers each state until one
/// says OK, within arm.connect_timeout_ms. Afterwards: no state within
/// arm.state_timeout_ms is kLost; a state whose mode is not OK is
/// kRobotStopped. read() and write() do not allocate.
/// Units: s, rad, rad/s, N m; latencies ns.

#include <lcm/lcm-cpp.hpp>
#include <semaphore.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "hardware/arm_interface.hpp"
#include "loop/duration_histogram.hpp"
#include "loop/loop_config.hpp"
#include "loop/spsc_ring.hpp"

namespace rrr {

/// The link as the controller saw it (after the run).
struct LinkFigures {
  std::int64_t states_received = 0;  ///< robot_state_t decoded, of this arm, newer than any before (queued, or lost to `overflow`)
  std::int64_t answered = 0;         ///< states answered with a torque command
  std::int64_t gaps = 0;             ///< seqs jumped over on arrival (a jump of s counts s - 1; one that arrives later is also `stale`)
  std::int64_t duplicates = 0;       ///< the newest seq received again (dropped)
  std::int64_t stale = 0;            ///< a seq older than the newest received: reordered, or an older repeat (dropped).
                                     ///< A robot restarted (seq from 0) is all stale: the arm is then lost
  std::int64_t missed = 0;           ///< states received but not answered: a newer one was waiting
  std::int64_t late = 0;             ///< answered with a latency over one servo period
  std::int64_t malformed = 0;        ///< messages that did not decode, or not this arm's joint count
  std::int64_t overflow = 0;         ///< states or commands with no room in their ring
  std::int64_t resets_sent = 0;
  std::int64_t publish_failures = 0;
  std::int64_t receive_errors = 0;   ///< LCM handle errors (the receiver waits 10 ms after each)
  DurationHistogram latency;         ///< state arrival to command published, ns (torque commands)
  /// The robot's own counters in the last state received (robot_state_t).
  std::int64_t robot_accepted = 0, robot_late = 0, robot_missed = 0, robot_rejected = 0, robot_timeouts = 0,
               robot_late_trips = 0;
};

/// The figures as JSON: counts, and latency p50 / p99 / max in us.
nlohmann::json link_json(const LinkFigures& f);

class LcmArm final : public hardware::ArmInterface {
 public:
  /// Opens its own lcm::LCM on `url` (the robot's channels:
  /// config.lcm.robot_state_channel, robot_command_channel) and starts the
  /// receiver and publisher. Throws std::runtime_error if LCM cannot be opened.
  LcmArm(const LoopConfig& config, const std::string& url);
  /// Waits for the robot's first state. Throws std::runtime_error saying what
  /// is wrong (no state within arm.connect_timeout_ms, or states of another
  /// joint count). Start-up, before the loop's first read().
  void connect();
  /// The arm's own LCM instance (with memq:// a test plays the robot on it;
  /// its callbacks then run on the arm's receiver thread).
  lcm::LCM& lcm() noexcept { return *lcm_; }
  ~LcmArm() override;
  LcmArm(const LcmArm&) = delete;
  LcmArm& operator=(const LcmArm&) = delete;

  /// The robot's first state (its q, qd: the loop's initial state).
  const PlantState& first_state() const noexcept { return first_; }

  hardware::ArmReading read(std::int64_t k, const std::atomic<bool>& stop) noexcept override;
  /// Hands a TORQUE command answering the state just read to the publisher.
  StepResult write(const JointVector& tau, double t_next) noexcept override;
  const PlantState& state() const noexcept override { return state_; }
  bool paces_loop() const noexcept override { return true; }
  std::string stop_text() const override;

  /// Stops the threads (idempotent) and returns the link's figures.
  const LinkFigures& finish();
  /// Torque commands handed over so far (any thread: progress lines).
  std::int64_t answered() const noexcept { return answered_.load(std::memory_order_relaxed); }

 private:
  struct State;
  struct Command;
  void on_state(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void publish_loop();
  // Waits for a queued state until `give_up` (CLOCK_MONOTONIC ns); the newest into newest_.
  hardware::ArmReading::Status take_newest(std::int64_t give_up, const std::atomic<bool>& stop) noexcept;
  hardware::ArmReading::Status handshake(const std::atomic<bool>& stop) noexcept;
  void send(std::int8_t kind, const JointVector* tau) noexcept;
  hardware::ArmReading reading(hardware::ArmReading::Status s) noexcept;

  LoopConfig config_;
  std::string url_;
  int n_;
  std::int64_t period_ns_, state_timeout_ns_, connect_timeout_ns_;
  std::unique_ptr<lcm::LCM> lcm_;
  lcm::Subscription* subscription_ = nullptr;
  std::unique_ptr<SpscRing<State>> states_;
  std::unique_ptr<SpscRing<Command>> commands_;
  std::unique_ptr<State> newest_;
  sem_t state_ready_, wake_publisher_;
  std::thread receiver_, publisher_;
  std::atomic<bool> stop_threads_{false};
  std::atomic<bool> loop_reading_{false};  // the first read() began: a full state ring is a loss from now on
  bool finished_ = false;
  // Receiver thread only, read after finish().
  std::int64_t last_seq_ = -1;
  LinkFigures link_;
  std::atomic<std::int64_t> answered_{0};
  // Loop thread only.
  bool connected_ = false;   // the handshake done: the robot said OK
  std::int64_t seq0_ = 0;    // the seq of the loop's tick 0
  std::int64_t missed_ = 0, overflow_ = 0, resets_ = 0;
  PlantState first_, state_;
  std::int8_t stop_mode_ = 0;
  char stop_reason_[128] = {};
  bool stop_was_lost_ = false;
  bool stop_in_handshake_ = false;
  // Publisher thread only.
  std::int64_t late_ = 0, publish_failures_ = 0;
  std::int64_t receive_errors_ = 0;  // the receiver's
  DurationHistogram latency_;
};

}  // namespace rrr
