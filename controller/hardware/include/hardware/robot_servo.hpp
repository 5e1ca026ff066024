#pragma once
/// \file robot_servo.hpp
/// The robot's side of the wire between a controller and an arm: what a
/// robot does with the torque commands it receives, tick by tick, and how it
/// protects itself when they stop coming (libfranka's
/// `communication_constraints_violation`, ros2_control's hardware error
/// handling). `rrr_robot` runs it on its own servo clock; a driver for a real
/// arm implements the same contract (controller/hardware/README.md).
///
/// Every tick j (time t_j = t_0 + j T, T the servo period) the robot
///   1. offers each command received since tick j-1 to `offer()`, in arrival
///      order: it is validated, and the newest valid torque command is held;
///   2. calls `tick(j, x)` with the measured state x(t_j): the watchdog runs and
///      the result is the torque applied over [t_j, t_j+1) and the mode;
///   3. publishes state j (seq j) with that torque and mode.
/// A command answers the state whose seq it carries. One that answers state
/// j-1 and is taken at tick j is on time: the zero-order hold applies it one
/// period after the state it answers (libfranka's cycle).
///
/// Allocation-free after construction; no exceptions, no I/O.
/// Units: s, rad, rad/s, N m, N m s/rad.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "controller/limits.hpp"
#include "core/arm_model.hpp"

namespace rrr::hardware {

/// How the robot stops itself.
enum class BrakeKind {
  kDampedHold,  ///< tau = g(q) - D qd, within the torque limits
  kZeroTorque,  ///< tau = 0 (an arm that falls is acceptable, or has brakes)
};

/// The robot's mode, as published in robot_state_t.mode.
enum class RobotMode : std::int8_t { kOk = 0, kBraking = 1, kFault = 2 };
const char* robot_mode_name(RobotMode m) noexcept;

struct RobotServoConfig {
  double period_s = 1e-3;            ///< servo period T, s (1 kHz)
  /// No valid command for this long (s, a whole number N of periods): brake.
  /// Default 3 ms: with T = 1 ms, the last valid command taken at tick L,
  /// ticks L+1 and L+2 repeat it (counted as missed) and tick L+3 brakes:
  /// the first tick at which none has arrived for the timeout.
  double command_timeout_s = 3e-3;
  /// More than `max_late` late commands in the last `late_window` ticks: brake.
  int late_window = 100;
  int max_late = 10;
  BrakeKind brake = BrakeKind::kDampedHold;
  JointVector damping;               ///< D of the damped hold, N m s/rad, one per joint (>= 0)
  JointLimits limits;                ///< torque limits (a command over them is rejected), position and velocity envelopes (a fault)
};

/// Checks the ranges for an arm of n joints; the message names the field
/// ("servo.command_timeout_ms: ...").
std::optional<std::string> validate(const RobotServoConfig& c, int n);

/// One received command, decoded (robot_command_t).
struct RobotCommand {
  enum Kind : std::int8_t { kTorque = 1, kReset = 2 };
  std::int8_t kind = kTorque;
  std::int64_t answers_seq = -1;  ///< the seq of the state this command answers
  int joints = 0;                 ///< as sent (checked against the arm)
  JointVector tau;                ///< N m (kTorque; `joints` entries)
};

/// What became of one offered command.
enum class CommandVerdict {
  kAccepted,
  kWrongJointCount,
  kNotFinite,
  kOverLimit,
  kUnknownSeq,   ///< answers a state the robot has not published
  kDuplicate,    ///< answers the same state as the last accepted command
  kOutOfOrder,   ///< answers an older state than the last accepted command
  kStale,        ///< answers a state older than command_timeout
  kUnknownKind,
  kResetRefused, ///< a reset in fault while the state is outside its limits
  kBraking,      ///< a torque command while braking or in fault: dropped until a reset
};
const char* command_verdict_name(CommandVerdict v) noexcept;

/// Counts since start-up, published with every state and in the summary.
struct RobotCounters {
  std::int64_t accepted = 0;      ///< torque commands accepted (resets not included)
  std::int64_t late = 0;          ///< accepted, but answering a state before j-1
  std::int64_t missed = 0;        ///< ticks in OK, a torque held, with no on-time command (the previous torque, or a late one, applied)
  std::int64_t malformed = 0;     ///< could not be decoded (counted by the transport: count_malformed)
  std::int64_t wrong_joints = 0;
  std::int64_t not_finite = 0;
  std::int64_t over_limit = 0;
  std::int64_t unknown_seq = 0;
  std::int64_t duplicate = 0;
  std::int64_t out_of_order = 0;
  std::int64_t stale = 0;
  std::int64_t unknown_kind = 0;
  std::int64_t resets = 0;        ///< accepted resets (in OK one changes nothing)
  std::int64_t resets_refused = 0;
  std::int64_t while_braking = 0; ///< torque commands dropped while braking or in fault (valid, but not applied)
  std::int64_t timeouts = 0;      ///< watchdog: braked for no valid command within command_timeout
  std::int64_t late_trips = 0;    ///< watchdog: braked for too many late commands
  std::int64_t faults = 0;        ///< entered fault (a limit left, a state not finite)
  /// Every rejected command, malformed ones included.
  std::int64_t rejected() const noexcept {
    return malformed + wrong_joints + not_finite + over_limit + unknown_seq + duplicate + out_of_order + stale +
           unknown_kind + resets_refused;
  }
};

/// What tick() decided for [t_j, t_j+1).
struct ServoOutput {
  JointVector tau;                  ///< torque applied, N m
  RobotMode mode = RobotMode::kBraking;
  const char* reason = "";          ///< why the robot is braking or in fault (static storage); "" when ok
  std::int64_t command_seq = -1;    ///< the state the applied command answers; -1 while braking
  /// t_j minus the time of the state that command answers, s (T for an
  /// on-time command); -1 while braking.
  double command_age_s = -1.0;
};

class RobotServo {
 public:
  /// `model`: the arm, for the gravity of the damped hold (copied). Throws
  /// std::invalid_argument naming the field when `config` is invalid.
  /// The robot starts braking ("start-up: waiting for a reset"): a controller
  /// takes it with a reset command, as after any stop.
  RobotServo(const ArmModel& model, const RobotServoConfig& config);

  /// Validates one command received before tick `now_seq` (the tick about to
  /// run: the robot has published states 0 .. now_seq - 1). Counts every
  /// rejection.
  CommandVerdict offer(const RobotCommand& c, std::int64_t now_seq) noexcept;
  /// A message that could not be decoded (garbage bytes): counted.
  void count_malformed() noexcept { ++counters_.malformed; }

  /// Tick `seq` at the measured state x(t_seq): runs the watchdog, returns the
  /// torque for [t_seq, t_seq+1). `seq` increases by one each call.
  const ServoOutput& tick(std::int64_t seq, const JointVector& q, const JointVector& qd) noexcept;

  const RobotCounters& counters() const noexcept { return counters_; }
  const ServoOutput& output() const noexcept { return out_; }
  const RobotServoConfig& config() const noexcept { return config_; }

 private:
  /// Into BRAKING or FAULT: the held torque is dropped.
  void stop(RobotMode mode, const char* reason) noexcept;
  JointVector braking_torque(const JointVector& q, const JointVector& qd) const noexcept;

  std::unique_ptr<ArmModel> model_;
  RobotServoConfig config_;
  int n_ = 0;
  std::int64_t timeout_ticks_ = 3;   ///< N = command_timeout / T
  RobotMode mode_ = RobotMode::kBraking;
  const char* reason_ = "start-up: waiting for a reset";
  bool have_command_ = false;        ///< a torque command is held (mode ok)
  JointVector held_tau_;
  std::int64_t held_seq_ = -1;       ///< the state the held command answers
  std::int64_t last_answered_ = -1;  ///< the newest state any accepted command answered
  std::int64_t last_valid_tick_ = 0; ///< the tick before which the last valid command (torque or reset) arrived
  bool fresh_this_tick_ = false;     ///< a command answering now_seq - 1 was accepted since the last tick
  bool state_in_limits_ = true;      ///< at the last tick (a reset from fault needs it)
  // Late commands in the last late_window ticks: a ring of per-tick counts.
  static constexpr int kMaxWindow = 4096;
  int late_ring_[kMaxWindow] = {};
  int late_in_window_ = 0;
  int late_this_tick_ = 0;
  RobotCounters counters_;
  ServoOutput out_;
};

}  // namespace rrr::hardware
