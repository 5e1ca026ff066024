#include "hardware/robot_servo.hpp"

#include <cmath>
#include <stdexcept>

namespace rrr::hardware {

const char* robot_mode_name(RobotMode m) noexcept {
  switch (m) {
    case RobotMode::kOk: return "ok";
    case RobotMode::kBraking: return "braking";
    case RobotMode::kFault: return "fault";
  }
  return "?";
}

const char* command_verdict_name(CommandVerdict v) noexcept {
  switch (v) {
    case CommandVerdict::kAccepted: return "accepted";
    case CommandVerdict::kWrongJointCount: return "wrong joint count";
    case CommandVerdict::kNotFinite: return "a torque is not finite";
    case CommandVerdict::kOverLimit: return "a torque is over its limit";
    case CommandVerdict::kUnknownSeq: return "answers a state the robot has not published";
    case CommandVerdict::kDuplicate: return "duplicate: answers the same state as the last accepted command";
    case CommandVerdict::kOutOfOrder: return "out of order: answers an older state than the last accepted command";
    case CommandVerdict::kStale: return "stale: answers a state older than servo.command_timeout_ms";
    case CommandVerdict::kUnknownKind: return "unknown command kind";
    case CommandVerdict::kResetRefused: return "reset refused: the state is outside its limits";
    case CommandVerdict::kBraking: return "dropped: the robot is braking until a reset";
  }
  return "?";
}

std::optional<std::string> validate(const RobotServoConfig& c, int n) {
  if (!std::isfinite(c.period_s) || c.period_s <= 0.0 || c.period_s > 1.0) {
    return "loop.rate_hz: the servo period must be in (0, 1] s";
  }
  if (!std::isfinite(c.command_timeout_s) || c.command_timeout_s < c.period_s * (1.0 - 1e-9)) {
    return "servo.command_timeout_ms: must be finite and at least one servo period";
  }
  if (c.command_timeout_s > 10.0) return "servo.command_timeout_ms: at most 10000 ms";
  // The watchdog works in whole ticks: a timeout between two would brake at
  // the shorter silence without saying so.
  const double periods = c.command_timeout_s / c.period_s;
  if (std::abs(periods - std::round(periods)) > 1e-6) {
    return "servo.command_timeout_ms: must be a whole number of servo periods (1 / loop.rate_hz)";
  }
  if (c.late_window < 1 || c.late_window > 4096) return "servo.late_window: must be in 1 .. 4096 ticks";
  if (c.max_late < 0 || c.max_late >= c.late_window) return "servo.max_late: must be in 0 .. late_window - 1";
  if (c.damping.size() != n) return "servo.damping: needs one entry per joint (" + std::to_string(n) + ")";
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(c.damping[i]) || c.damping[i] < 0.0) {
      return "servo.damping[" + std::to_string(i) + "]: must be finite and >= 0 N m s/rad";
    }
  }
  if (auto e = rrr::validate(c.limits)) return "limits: " + *e;
  if (c.limits.tau_max.size() != n) return "limits: needs one entry per joint (" + std::to_string(n) + ")";
  return std::nullopt;
}

RobotServo::RobotServo(const ArmModel& model, const RobotServoConfig& config)
    : model_(model.clone()), config_(config), n_(model.dof()) {
  if (auto e = validate(config_, n_)) throw std::invalid_argument(*e);
  // Whole periods of silence the watchdog rides out (3 ms / 1 ms = 3).
  timeout_ticks_ = std::llround(config_.command_timeout_s / config_.period_s);
  held_tau_ = JointVector::Zero(n_);
  out_.tau = JointVector::Zero(n_);
}

CommandVerdict RobotServo::offer(const RobotCommand& c, std::int64_t now_seq) noexcept {
  RobotCounters& k = counters_;
  if (c.kind != RobotCommand::kTorque && c.kind != RobotCommand::kReset) {
    ++k.unknown_kind;
    return CommandVerdict::kUnknownKind;
  }
  if (c.joints != n_ || (c.kind == RobotCommand::kTorque && c.tau.size() != n_)) {
    ++k.wrong_joints;
    return CommandVerdict::kWrongJointCount;
  }
  if (c.kind == RobotCommand::kTorque) {
    if (!c.tau.allFinite()) {
      ++k.not_finite;
      return CommandVerdict::kNotFinite;
    }
    for (int i = 0; i < n_; ++i) {
      if (std::abs(c.tau[i]) > config_.limits.tau_max[i]) {
        ++k.over_limit;
        return CommandVerdict::kOverLimit;
      }
    }
  }
  if (c.answers_seq < 0 || c.answers_seq >= now_seq) {
    ++k.unknown_seq;
    return CommandVerdict::kUnknownSeq;
  }
  if (now_seq - c.answers_seq > timeout_ticks_) {
    ++k.stale;
    return CommandVerdict::kStale;
  }
  if (c.answers_seq == last_answered_) {
    ++k.duplicate;
    return CommandVerdict::kDuplicate;
  }
  if (c.answers_seq < last_answered_) {
    ++k.out_of_order;
    return CommandVerdict::kOutOfOrder;
  }
  if (c.kind == RobotCommand::kReset) {
    if (mode_ == RobotMode::kFault && !state_in_limits_) {
      ++k.resets_refused;
      return CommandVerdict::kResetRefused;
    }
    ++k.resets;
    if (mode_ == RobotMode::kOk) return CommandVerdict::kAccepted;  // nothing to leave: it feeds no watchdog
    // Out of braking: the damped hold stays on until the first torque
    // command, and the late window starts empty (or it would trip again).
    last_answered_ = c.answers_seq;
    last_valid_tick_ = now_seq;
    mode_ = RobotMode::kOk;
    reason_ = "";
    have_command_ = false;
    held_seq_ = -1;
    for (int i = 0; i < config_.late_window; ++i) late_ring_[i] = 0;
    late_in_window_ = 0;
    late_this_tick_ = 0;
    return CommandVerdict::kAccepted;
  }
  if (mode_ != RobotMode::kOk) {
    ++k.while_braking;
    return CommandVerdict::kBraking;
  }
  last_answered_ = c.answers_seq;
  last_valid_tick_ = now_seq;
  held_tau_ = c.tau;
  held_seq_ = c.answers_seq;
  have_command_ = true;
  ++k.accepted;
  if (c.answers_seq < now_seq - 1) {
    ++k.late;
    ++late_this_tick_;
  } else {
    fresh_this_tick_ = true;
  }
  return CommandVerdict::kAccepted;
}

void RobotServo::stop(RobotMode mode, const char* reason) noexcept {
  mode_ = mode;
  reason_ = reason;
  have_command_ = false;
  held_seq_ = -1;
}

JointVector RobotServo::braking_torque(const JointVector& q, const JointVector& qd) const noexcept {
  if (config_.brake == BrakeKind::kZeroTorque || !q.allFinite() || !qd.allFinite()) return JointVector::Zero(n_);
  // tau = g(q) - D qd, each joint clamped to its limit.
  return saturate(model_->gravity_terms(q) - config_.damping.cwiseProduct(qd), config_.limits).applied;
}

const ServoOutput& RobotServo::tick(std::int64_t seq, const JointVector& q, const JointVector& qd) noexcept {
  RobotCounters& k = counters_;
  // Fault: the state is not finite or outside its envelope.
  const char* fault = nullptr;
  if (!q.allFinite() || !qd.allFinite()) {
    fault = "fault: the measured state is not finite";
  } else {
    PlantState x;
    x.q = q;
    x.qd = qd;
    const LimitCheck lc = check_limits(x, config_.limits);
    if (lc.violation == LimitViolation::kVelocity) fault = "fault: a joint is over its velocity limit";
    else if (lc.violation != LimitViolation::kNone) fault = "fault: a joint is outside its position limits";
  }
  state_in_limits_ = fault == nullptr;
  if (fault && mode_ != RobotMode::kFault) {
    ++k.faults;
    stop(RobotMode::kFault, fault);
  }

  // Late commands in the last late_window ticks, this one included.
  const int slot = static_cast<int>(seq % config_.late_window);
  late_in_window_ += late_this_tick_ - late_ring_[slot];
  late_ring_[slot] = late_this_tick_;
  late_this_tick_ = 0;

  if (mode_ == RobotMode::kOk) {
    if (late_in_window_ > config_.max_late) {
      ++k.late_trips;
      stop(RobotMode::kBraking, "watchdog: too many late commands (servo.max_late in servo.late_window ticks)");
    } else if (seq - last_valid_tick_ >= timeout_ticks_) {
      ++k.timeouts;
      stop(RobotMode::kBraking, "watchdog: no valid command within servo.command_timeout_ms");
    } else if (have_command_ && !fresh_this_tick_) {
      ++k.missed;  // no on-time answer: the previous torque, or a late one, is applied
    }
  }
  fresh_this_tick_ = false;

  out_.mode = mode_;
  out_.reason = reason_;
  if (mode_ == RobotMode::kOk && have_command_) {
    out_.tau = held_tau_;
    out_.command_seq = held_seq_;
    out_.command_age_s = static_cast<double>(seq - held_seq_) * config_.period_s;
  } else {
    out_.tau = braking_torque(q, qd);
    out_.command_seq = -1;
    out_.command_age_s = -1.0;
  }
  return out_;
}

}  // namespace rrr::hardware
