#include "loop/control_loop.hpp"

#include <time.h>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "controller/adaptive.hpp"
#include "controller/sliding_surface.hpp"
#include "hardware/simulated_arm.hpp"
#include "loop/control_law.hpp"
#include "loop/monotonic_clock.hpp"

namespace rrr {
namespace {

enum FaultKind { kNoFault, kIntegrator, kNanState, kNanTorque, kLimit, kPlannerSilent, kArmStopped };

void busy_wait_ns(double ns) noexcept {
  const std::int64_t end = now_ns(CLOCK_MONOTONIC) + static_cast<std::int64_t>(ns);
  while (now_ns(CLOCK_MONOTONIC) < end) {
  }
}

// The whole state, motors included (theta, thetad are empty for rigid joints).
bool all_finite(const PlantState& x) noexcept {
  return x.q.allFinite() && x.qd.allFinite() && x.theta.allFinite() && x.thetad.allFinite();
}

// dst[i] = src[i] for i < n, without memcpy (copy_joints, joint_vector.hpp;
// perf: the memcpy calls were 7 % of the RRR's tick in fill_motion alone).
void copy_n(double* dst, const double* src, Eigen::Index n) noexcept { copy_joints(dst, src, static_cast<int>(n)); }

void copy_joints(double* dst, const JointVector& v) noexcept { copy_n(dst, v.data(), v.size()); }

// dst = src, without memcpy (copy_n).
void assign(JointVector& dst, const JointVector& src) noexcept {
  dst.resize(src.size());
  copy_n(dst.data(), src.data(), src.size());
}

using FrictionModes = std::array<std::int8_t, kMaxJoints>;

// The plant's friction modes before its step (the previous tick's end): with
// the state and the torque they determine qdd at t_k (TickDerivation::fill).
void read_modes(const hardware::ArmInterface& arm, int n, bool stick_slip, FrictionModes& modes) noexcept {
  for (int i = 0; i < n; ++i) modes[i] = stick_slip ? static_cast<std::int8_t>(arm.friction_mode(i)) : 0;
}

// The motion part of a sample: the measured and the true state at t_k, the
// friction modes before the step, the desired motion, both torques and the
// error e = q_d - q_true. The derived quantities (qdd, tip pose) are computed
// from these off the loop's thread (TickDerivation::fill).
void fill_motion(TickSample& s, int n, std::int64_t k, double t, std::int64_t utime, const PlantState& x,
                 const PlantState& measured, const FrictionModes& modes, const DesiredState& d,
                 const JointVector& tau_cmd, const JointVector& tau, const JointVector& e) noexcept {
  s.tick = k;
  s.t = t;
  s.utime = utime;
  s.joints = n;
  copy_joints(s.q, measured.q);
  copy_joints(s.qd, measured.qd);
  copy_joints(s.q_true, x.q);
  copy_joints(s.qd_true, x.qd);
  s.motors = x.theta.size() == n ? n : 0;
  if (s.motors) {
    copy_joints(s.theta, x.theta);
    copy_joints(s.thetad, x.thetad);
  }
  for (int i = 0; i < n; ++i) s.friction_modes[i] = modes[i];
  copy_joints(s.q_d, d.q);
  copy_joints(s.qd_d, d.qd);
  copy_joints(s.qdd_d, d.qdd);
  copy_joints(s.tau_cmd, tau_cmd);
  copy_joints(s.tau, tau);
  copy_joints(s.error, e);
}

// The law's s (SlidingSurface) at the measured state (the one the law saw),
// and the observer's r; each marked absent with a count 0.
void fill_estimates(TickSample& s, int n, const JointVector& lambda, const PlantState& measured,
                    const DesiredState& d, const MomentumObserver* observer) noexcept {
  s.sliding_joints = lambda.size() == n ? n : 0;
  if (s.sliding_joints) copy_joints(s.sliding, SlidingSurface::at(lambda, d, measured).s);
  s.observer_joints = observer ? n : 0;
  for (int i = 0; i < n; ++i) s.disturbance[i] = observer ? observer->residual()[i] : 0.0;
}

}  // namespace

const char* stop_reason_name(StopReason r) noexcept {
  switch (r) {
    case StopReason::kCompleted: return "completed";
    case StopReason::kSignal: return "signal";
    case StopReason::kFault: return "fault";
    case StopReason::kOverruns: return "overruns";
    case StopReason::kEmergencyStop: return "emergency_stop";
    case StopReason::kStopCommand: return "stop_command";
    case StopReason::kArmLost: return "arm_lost";
  }
  return "?";
}

ControlLoop::ControlLoop(const LoopConfig& config, SpscRing<TickSample>* telemetry)
    : ControlLoop(config, LoopChannels{telemetry, nullptr, nullptr, nullptr, nullptr}) {}

ControlLoop::ControlLoop(const LoopConfig& config, const LoopChannels& channels)
    : ControlLoop(config, channels, nullptr) {}

ControlLoop::ControlLoop(const LoopConfig& config, const LoopChannels& channels,
                         std::unique_ptr<hardware::ArmInterface> arm)
    : config_(config),
      channels_(channels),
      telemetry_(channels.telemetry),
      arm_(std::move(arm)),
      delayed_torque_(JointVector::Zero(config.dof())) {
  validate_loop_config(config_);
  stick_slip_ = config_.plant_options.friction.model == FrictionModel::kStickSlip;
  if (!arm_) {
    arm_ = std::make_unique<hardware::SimulatedArm>(
        make_plant(*config_.plant_model(), config_.integrator, 0.0, config_.initial, config_.plant_options),
        config_.sensing, config_.period_s(), config_.faults.nan_state_tick);
  }
  const std::unique_ptr<ArmModel> model = config_.controller_arm_model();
  const int n = config_.dof();
  ControlLaw law = make_control_law(config_, *model);
  controller_ = std::move(law.law);
  adaptive_ = law.adaptive;
  if (config_.controller == ControllerType::kSlidingMode) sliding_lambda_ = config_.sliding_mode.lambda;
  if (adaptive_) {
    sliding_lambda_ = config_.adaptive.lambda;
    result_.adaptation.active = true;
    result_.adaptation.initial = adaptive_->initial_estimate();
    result_.adaptation.final = adaptive_->initial_estimate();
    result_.adaptation.gamma = adaptive_->gains().gamma;
    result_.adaptation.start_projections = adaptive_->start_projections();
    result_.adaptation.adapted = static_cast<int>((adaptive_->gains().gamma.array() > 0).count());
  }
  if (config_.observer_gain.size() != 0) {
    // With the friction feed-forward, its model is part of the observer's: r is what it misses.
    const std::optional<JointFriction> friction_model = config_.compensation_friction_model();
    observer_ = std::make_unique<MomentumObserver>(*model, config_.observer_gain, config_.period_s(),
                                                   friction_model ? &*friction_model : nullptr);
    result_.observer.active = true;
  }
  if (auto err = QuinticTrajectory::build(config_.initial.q, 0.0, config_.trajectory, trajectory_)) {
    throw std::invalid_argument("trajectory: " + *err);
  }
  result_.final_state = config_.initial;
  result_.err_sq_sum = result_.err_max = result_.final_error = JointVector::Zero(n);
  result_.peak_torque = result_.final_torque = result_.torque_variation = JointVector::Zero(n);
  result_.observer.r_sq_sum = result_.observer.r_max = result_.observer.r_final = JointVector::Zero(n);
  parameter_every_ = parameter_sample_every(config_.rate_hz);
  if (config_.planner.enabled) {
    if (!channels_.plans || !channels_.planner_states) {
      throw std::invalid_argument("planner.enabled: the loop was given no planner channels");
    }
    planner_on_ = true;
    follow_plans_ = config_.planner.follow;
    planner_every_ = std::lround(config_.rate_hz / config_.planner.rate_hz);
    // Blend over one planner period (the next plan arrives about then), at
    // least 10 ticks, so that a fast planner's blend stays smooth.
    follower_ = planner::PlanFollower(config_.initial.q, std::max(1.0 / config_.planner.rate_hz, 10.0 * config_.period_s()));
    result_.planning.active = true;
    result_.planning.goal_q = config_.planner.goal_q;
  }
}

DesiredState ControlLoop::desired_at(double t) const noexcept {
  if (!follow_plans_) return trajectory_.evaluate(t);
  const planner::PlanPoint p = follower_.sample(t);
  DesiredState d;
  d.q = p.q;
  d.qd = p.qd;
  d.qdd = p.qdd;
  return d;
}

void ControlLoop::take_plan(const planner::PlanMessage& m, std::int64_t k, double t) noexcept {
  LoopResult::Planning& p = result_.planning;
  ++p.answers;
  if (k - m.answers_tick >= planner_every_) ++p.late_answers;  // after the next state was due
  if (!m.accepted) {
    // Refused: keep following the last plan (the planner counts why), unless
    // it would hit spheres that came since: then stop where the arm is asked to be.
    if (m.hold_now && follow_plans_ && m.goal_generation == goal_generation_) {
      follower_.hold(desired_at(t).q);
      ++p.collision_holds;
    }
    return;
  }
  if (m.goal_generation != goal_generation_) {
    ++p.old_goal_plans;  // solved for a goal since replaced
    return;
  }
  if (takeover_pending_ && m.plan.end_time() > t) {
    // The arm back from the trajectory: blend from its q_d, qd_d (continuous).
    const DesiredState d = trajectory_.evaluate(t);
    follower_.hand_over_from(planner::PlanPoint{d.q, d.qd, d.qdd}, m.plan, t);
    follow_plans_ = true;
    takeover_pending_ = false;
    ++p.plans_followed;
    if (p.first_plan_t < 0) p.first_plan_t = t;
    return;
  }
  if (m.plan.end_time() <= t) {
    ++p.stale_plans;  // over before it arrived: entering it would jump to its end
    return;
  }
  if (!follow_plans_) {
    ++p.plans_shadowed;  // shadow mode: the trajectory keeps the arm
    return;
  }
  follower_.hand_over(m.plan, t);
  ++p.plans_followed;
  if (p.first_plan_t < 0) p.first_plan_t = t;
}

bool ControlLoop::exchange_with_planner(std::int64_t k, double t, const PlantState& x,
                                        const std::atomic<bool>& stop) noexcept {
  LoopResult::Planning& p = result_.planning;
  bool wait_for = false;
  if (k % planner_every_ == 0) {
    planner::MeasuredState s;
    s.tick = k;
    s.t = t;
    s.dof = config_.dof();
    copy_joints(s.q, x.q);
    copy_joints(s.qd, x.qd);
    s.goal_generation = goal_generation_;
    copy_joints(s.goal, p.goal_q);
    s.resumed = resumed_;
    if (channels_.planner_states->try_push(s)) {
      ++p.states_handed;
      resumed_ = false;
      wait_for = config_.offline;  // offline: the answer is part of this tick (deterministic)
    } else {
      ++p.states_dropped;
    }
  }
  // At most 4 answers per tick keep the tick's cost bounded (the planner
  // sends one per state). Each is read in its ring slot, not copied out
  // (17 kB); the follower copies only the plan's nodes in use.
  for (int i = 0; i < 4; ++i) {
    const planner::PlanMessage* m = channels_.plans->try_front();
    if (!m) break;
    take_plan(*m, k, t);
    if (m->answers_tick == k) wait_for = false;
    channels_.plans->release();
  }
  const std::int64_t give_up =
      wait_for ? now_ns(CLOCK_MONOTONIC) + std::llround(config_.faults.planner_answer_timeout_s * 1e9) : 0;
  while (wait_for && !stop.load(std::memory_order_relaxed)) {  // offline only: not real time
    if (const planner::PlanMessage* m = channels_.plans->try_front()) {
      take_plan(*m, k, t);
      if (m->answers_tick == k) wait_for = false;
      channels_.plans->release();
    } else if (now_ns(CLOCK_MONOTONIC) > give_up) {
      return false;  // the planner is gone or stuck: a fault, not a hang
    } else {
      std::this_thread::yield();
    }
  }
  return true;
}

ControlLoop::~ControlLoop() = default;

void ControlLoop::emit(LoopEvent::Kind kind, LoopMode mode, std::int64_t tick, std::int64_t seq,
                       const char* reason, bool planner_goal) noexcept {
  if (!channels_.events) return;
  LoopEvent e;
  e.kind = kind;
  e.mode = mode;
  e.tick = tick;
  e.seq = seq;
  e.reason = reason;
  e.planner_goal = planner_goal;
  if (!channels_.events->try_push(e)) ++result_.events_dropped;
}

const char* ControlLoop::apply_command(const LoopCommand& cmd, double t, const PlantState& x) noexcept {
  switch (cmd.kind) {
    case LoopCommand::kTrajectory:
      // Rest-to-rest segments from where the arm is now.
      return QuinticTrajectory::build_rt(x.q, t, cmd.waypoints, cmd.num_waypoints, trajectory_);
    case LoopCommand::kHold:
      trajectory_ = QuinticTrajectory::hold(x.q);
      return nullptr;
    case LoopCommand::kStop:
      return nullptr;
    case LoopCommand::kPlannerGoal: {
      if (!config_.planner.enabled) return "the planner is off (planner.enabled false)";
      LoopResult::Planning& p = result_.planning;
      p.goal_q = cmd.waypoints[0].q;
      ++p.goals_applied;
      ++goal_generation_;
      // Back from a trajectory or hold: the trajectory keeps the arm until the
      // first plan for this goal, which is entered from its q_d, qd_d (take_plan).
      if (config_.planner.follow && !follow_plans_) takeover_pending_ = true;
      if (!planner_on_) resumed_ = true;
      planner_on_ = true;
      return nullptr;
    }
  }
  return "unknown command kind";
}

void ControlLoop::run(const std::atomic<bool>& stop) noexcept {
  const LoopConfig& c = config_;
  const std::int64_t n_ticks = c.ticks();
  const double period = c.period_s();
  const std::int64_t period_ns = std::llround(period * 1e9);
  const double spin_ns = c.realtime.spin_margin_us * 1e3;
  // An arm with its own clock (a robot over LCM) paces the loop: read()
  // waits for its state, so the loop neither sleeps nor counts overruns.
  const bool paced = arm_->paces_loop();
  const bool own_deadlines = !c.offline && !paced;
  LoopResult& r = result_;
  std::int64_t consecutive_overruns = 0;
  LoopMode mode = LoopMode::kRunning;
  emit(LoopEvent::kModeChanged, mode, 0, -1);

  const std::int64_t wall_start = now_ns(CLOCK_MONOTONIC);
  // The first deadline is one period after start-up, so tick 0 has its full period too.
  const std::int64_t start = wall_start + period_ns;
  const std::int64_t epoch_offset_us = (now_ns(CLOCK_REALTIME) - now_ns(CLOCK_MONOTONIC)) / 1000;

  std::int64_t k = 0;
  for (; k < n_ticks; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      r.reason = StopReason::kSignal;
      break;
    }
    const std::int64_t deadline = start + k * period_ns;
    double latency_ns = 0.0;
    std::int64_t wake = 0;
    if (own_deadlines) {
      if (spin_ns > 0) {
        sleep_until_ns(deadline - static_cast<std::int64_t>(spin_ns));
        while (now_ns(CLOCK_MONOTONIC) < deadline) {
        }
      } else {
        sleep_until_ns(deadline);
      }
      wake = now_ns(CLOCK_MONOTONIC);
      if (stop.load(std::memory_order_relaxed)) {
        r.reason = StopReason::kSignal;
        break;
      }
      latency_ns = static_cast<double>(wake - deadline);
    } else {
      wake = now_ns(CLOCK_MONOTONIC);
    }

    // The sample's slot, written at the tick's end: its 17 cache lines (1064
    // bytes) are fetched meanwhile (measured at 14 lines: 0.42 -> 0.39 us/tick
    // of CPU for the RRR's RK4).
    if (telemetry_) telemetry_->prefetch_next();

    // --- control ---------------------------------------------------------
    // The controller sees the arm's measured state, never the true one.
    const hardware::ArmReading reading = arm_->read(k, stop);
    if (reading.status == hardware::ArmReading::kStopped) {
      r.reason = StopReason::kSignal;
      break;
    }
    if (reading.status != hardware::ArmReading::kOk) {
      fault_kind_ = kArmStopped;
      fault_tick_ = k;
      r.reason = StopReason::kArmLost;
      break;
    }
    if (paced) {
      wake = now_ns(CLOCK_MONOTONIC);  // the state's hand-over: the tick's work starts here
      if (reading.tick > k) k = reading.tick;  // states skipped: time is the robot's
      if (k >= n_ticks) {
        k = n_ticks;
        break;
      }
    }
    const double t = static_cast<double>(k) * period;
    const PlantState& truth = *reading.truth;
    const PlantState& x = *reading.measured;
    if (channels_.emergency_stop) {
      const std::int64_t estop = channels_.emergency_stop->load(std::memory_order_acquire);
      if (estop >= 0) {
        r.emergency_stop_seq = estop;
        r.reason = StopReason::kEmergencyStop;
        break;
      }
    }
    if (channels_.commands) {
      // At most 8 commands per tick keep the tick's cost bounded; the rest wait.
      LoopCommand& cmd = command_scratch_;
      bool stop_requested = false;
      for (int n = 0; n < 8 && channels_.commands->try_pop(cmd); ++n) {
        const bool goal = cmd.kind == LoopCommand::kPlannerGoal;
        if (const char* why = apply_command(cmd, t, x)) {
          emit(LoopEvent::kCommandFailed, mode, k, cmd.seq, why, goal);  // answered "not applied", with why
        } else {
          ++r.commands_applied;
          if (!goal && cmd.kind != LoopCommand::kStop && (follow_plans_ || takeover_pending_)) {
            // A trajectory or hold command takes the arm (a planner goal gives it back).
            planner_on_ = follow_plans_ = takeover_pending_ = false;
            r.planning.released_tick = k;
          }
          if (cmd.kind == LoopCommand::kStop) {
            emit(LoopEvent::kCommandApplied, mode, k, cmd.seq);
            stop_requested = true;
            break;
          }
          const LoopMode m = cmd.kind == LoopCommand::kHold ? LoopMode::kHolding : LoopMode::kRunning;
          if (m != mode) {
            mode = m;
            emit(LoopEvent::kModeChanged, mode, k, -1);
          }
          emit(LoopEvent::kCommandApplied, mode, k, cmd.seq, nullptr, goal);  // in the mode it brought
        }
      }
      if (stop_requested) {
        r.reason = StopReason::kStopCommand;
        break;
      }
    }
    if (planner_on_ && !exchange_with_planner(k, t, x, stop)) {
      fault_kind_ = kPlannerSilent;
      fault_tick_ = k;
      r.reason = StopReason::kFault;
      break;
    }
    if (!follow_plans_ && !takeover_pending_ && mode == LoopMode::kRunning && t >= trajectory_.end_time()) {
      mode = LoopMode::kHolding;
      emit(LoopEvent::kModeChanged, mode, k, -1);
    }
    const DesiredState d = desired_at(t);
    const std::int64_t law_start = c.profile_plant ? now_ns(CLOCK_MONOTONIC) : 0;
    JointVector tau_cmd = controller_->compute(d, x);
    law_tick_ = k;  // theta^ now holds this tick's update (the final parameter sample's label)
    if (c.profile_plant) r.law.record(static_cast<double>(now_ns(CLOCK_MONOTONIC) - law_start));
    if (observer_) {
      // r(t_k) from the state now and the torque applied over the tick just
      // ended (r.final_torque: still tick k - 1's here).
      if (k == 0) observer_->reset(x);
      else observer_->update(x, r.final_torque);
      if (c.disturbance_feedforward) tau_cmd -= observer_->residual();  // cancel the estimated tau_ext
    }
    if (k == c.faults.nan_torque_tick) tau_cmd[0] = std::numeric_limits<double>::quiet_NaN();
    if (!all_finite(truth)) {
      fault_kind_ = kNanState;
    } else if (!tau_cmd.allFinite()) {
      fault_kind_ = kNanTorque;
    }
    if (fault_kind_ != kNoFault) {
      fault_tick_ = k;
      r.reason = StopReason::kFault;
      break;
    }
    const TorqueSaturation sat = saturate(tau_cmd, c.limits);
    // With a one-tick delay the arm gets last tick's torque (zero at tick 0).
    JointVector delayed;
    if (c.torque_delay_ticks == 1) {
      assign(delayed, delayed_torque_);
      assign(delayed_torque_, sat.applied);
    }
    const JointVector& applied = c.torque_delay_ticks == 1 ? delayed : sat.applied;
    FrictionModes modes_before;
    if (telemetry_) read_modes(*arm_, c.dof(), stick_slip_, modes_before);
    const std::int64_t plant_start = c.profile_plant ? now_ns(CLOCK_MONOTONIC) : 0;
    const StepResult step = arm_->write(applied, static_cast<double>(k + 1) * period);
    const double plant_ns = c.profile_plant ? static_cast<double>(now_ns(CLOCK_MONOTONIC) - plant_start) : 0.0;
    if (c.profile_plant) r.plant.record(plant_ns);
    for (const auto& w : c.faults.delays) {
      if (w.first >= 0 && k >= w.first && k < w.first + w.count) busy_wait_ns(w.us * 1e3);
    }

    // --- bookkeeping -----------------------------------------------------
    const JointVector e = d.q - truth.q;  // the true tracking error, not what the sensors say
    r.err_sq_sum += e.cwiseProduct(e);
    r.err_max = r.err_max.cwiseMax(e.cwiseAbs());
    assign(r.final_error, e);
    r.peak_torque = r.peak_torque.cwiseMax(applied.cwiseAbs());
    if (k > 0) r.torque_variation += (applied - r.final_torque).cwiseAbs();  // final_torque: tick k - 1's, still
    r.saturation_count += sat.saturated_joints;
    if (sat.saturated_joints) ++r.saturated_ticks;
    r.steps += step.stats.steps;
    r.rhs_evals += step.stats.rhs_evals;
    if (step.stats.steps > r.max_steps_tick) r.max_steps_tick = step.stats.steps;
    if (step.stats.rhs_evals > r.max_rhs_tick) r.max_rhs_tick = step.stats.rhs_evals;
    assign(r.final_torque, applied);
    if (observer_) {
      const JointVector& res = observer_->residual();
      r.observer.r_sq_sum += res.cwiseProduct(res);
      r.observer.r_max = r.observer.r_max.cwiseMax(res.cwiseAbs());
      assign(r.observer.r_final, res);
    }
    r.friction_events += step.stats.events;

    const std::int64_t done = now_ns(CLOCK_MONOTONIC);
    const double compute_ns = static_cast<double>(done - wake);
    r.compute.record(compute_ns);
    if (c.profile_plant) r.loop_own.record(compute_ns - plant_ns);
    if (own_deadlines) {
      r.wake_latency.record(latency_ns);
      if (done > deadline + period_ns) {
        ++r.overruns;
        ++consecutive_overruns;
        if (consecutive_overruns > r.max_consecutive_overruns) r.max_consecutive_overruns = consecutive_overruns;
      } else {
        consecutive_overruns = 0;
      }
    }

    if (telemetry_) {
      // Filled in place in the ring's slot. Offline mode is not real time: it
      // waits for the consumer and loses nothing; real time drops and counts.
      TickSample* slot = claim_sample(c.offline);
      if (slot) {
        TickSample& s = *slot;
        fill_motion(s, c.dof(), k, t, (wake / 1000) + epoch_offset_us, truth, x, modes_before, d, tau_cmd, applied, e);
        s.wake_latency_ns = latency_ns;
        s.compute_ns = compute_ns;
        s.overruns = r.overruns;
        s.dropped = r.telemetry_dropped;
        s.steps = static_cast<std::int32_t>(step.stats.steps);
        s.rhs_evals = static_cast<std::int32_t>(step.stats.rhs_evals);
        fill_estimates(s, c.dof(), sliding_lambda_, x, d, observer_.get());
        s.safe_stop = false;
        telemetry_->commit();
      } else {
        ++r.telemetry_dropped;
      }
    }
    if (adaptive_ && channels_.parameters && k % parameter_every_ == 0) {
      hand_parameters(k, t, (wake / 1000) + epoch_offset_us, false);
    }
    ticks_done_.store(k + 1, std::memory_order_release);  // after this tick's command pops (CommandServer)

    if (!step.ok) {
      fault_kind_ = kIntegrator;
      fault_flag_ = step.flag;
      fault_tick_ = k;
      r.reason = StopReason::kFault;
      ++k;
      break;
    }
    const LimitCheck lc = check_limits(arm_->state(), c.limits);
    if (lc.violation != LimitViolation::kNone) {
      fault_kind_ = kLimit;
      fault_limit_ = lc;
      fault_tick_ = k;
      r.reason = StopReason::kFault;
      ++k;
      break;
    }
    if (c.stop_after_consecutive_overruns > 0 && consecutive_overruns >= c.stop_after_consecutive_overruns) {
      r.reason = StopReason::kOverruns;
      ++k;
      break;
    }
  }
  r.ticks = k;
  if (channels_.commands_closed) channels_.commands_closed->store(true, std::memory_order_release);
  if (r.reason != StopReason::kCompleted) safe_stop(k, period, epoch_offset_us);
  const LoopMode final_mode = r.reason == StopReason::kFault || r.reason == StopReason::kOverruns
                                  ? LoopMode::kFault
                                  : r.reason == StopReason::kEmergencyStop ? LoopMode::kEmergencyStopped
                                                                           : LoopMode::kStopped;
  if (adaptive_ && channels_.parameters) {
    // The final theta^ (the summary's), before the run's end is told, labelled
    // with the last tick whose law ran (a fault breaks after it; -1: none ran).
    hand_parameters(law_tick_, law_tick_ < 0 ? 0.0 : static_cast<double>(law_tick_) * period,
                    now_ns(CLOCK_REALTIME) / 1000, true);
  }
  emit(LoopEvent::kRunEnded, final_mode, k, r.emergency_stop_seq);
  r.final_state = arm_->state();
  r.planning.following_at_end = planner_on_ && follow_plans_;
  r.sim_s = static_cast<double>(k) * period;
  r.wall_s = static_cast<double>(now_ns(CLOCK_MONOTONIC) - wall_start) * 1e-9;
  if (adaptive_) {  // fixed-capacity copies: no allocation
    r.adaptation.final = adaptive_->parameter_estimate();
    r.adaptation.projection_ticks = adaptive_->projection_count();
    r.adaptation.projected_constraints = adaptive_->projected_constraints();
  }
  finish_fault_text();
}

TickSample* ControlLoop::claim_sample(bool wait) noexcept {
  // Offline mode is not real time: it waits for the consumer and loses
  // nothing. Real time drops the sample and counts it.
  TickSample* slot = telemetry_->try_claim();
  while (!slot && wait) {
    std::this_thread::yield();
    slot = telemetry_->try_claim();
  }
  return slot;
}

void ControlLoop::hand_parameters(std::int64_t k, double t, std::int64_t utime, bool run_ended) noexcept {
  // Like the tick samples: offline waits for the consumer, real time drops
  // and counts. One slot is kept for the run's final sample, so that it
  // never waits nor is lost (a SCHED_FIFO loop thread yielding to a
  // consumer on its own core would wait in vain).
  SpscRing<ParameterSample>& ring = *channels_.parameters;
  const auto has_room = [&ring, run_ended] { return run_ended || ring.size() + 1 < ring.capacity(); };
  while (config_.offline && !has_room()) std::this_thread::yield();
  ParameterSample* slot = has_room() ? ring.try_claim() : nullptr;
  if (!slot) {
    ++result_.parameters_dropped;
    return;
  }
  ParameterSample& p = *slot;
  p.tick = k;
  p.t = t;
  p.utime = utime;
  p.run_ended = run_ended;
  const ParameterVector& theta = adaptive_->parameter_estimate();
  p.count = static_cast<std::int32_t>(theta.size());
  for (int i = 0; i < theta.size(); ++i) p.theta_hat[i] = theta[i];
  p.projection_ticks = adaptive_->projection_count();
  p.projected_constraints = adaptive_->projected_constraints();
  ring.commit();
}

void ControlLoop::safe_stop(std::int64_t k, double period, std::int64_t epoch_offset_us) noexcept {
  // The last act of the loop: tau = 0 from t_k on. The sample says so
  // (safe_stop), and the plant runs one period under it where its state is
  // still finite, so the reported final state is the one after the zero torque.
  LoopResult& r = result_;
  if (arm_->paces_loop()) {
    // A remote arm's safe stop is the robot's own: the loop stops answering
    // and the robot brakes on its watchdog (controller/hardware/README.md).
    // Nothing is written: a zero torque would drop the arm under gravity.
    // final_torque stays the last torque sent (the robot holds it until its timeout).
    return;
  }
  const double t = static_cast<double>(k) * period;
  // The state at t_k as the arm reads it (the sensors' one reading of this tick).
  const std::atomic<bool> no_stop{false};
  const hardware::ArmReading reading = arm_->read(k, no_stop);
  const PlantState x = *reading.truth;
  const PlantState measured = *reading.measured;
  const JointVector zero = JointVector::Zero(config_.dof());
  const bool finite = all_finite(x);
  const std::int64_t wake = now_ns(CLOCK_MONOTONIC);
  const DesiredState d = desired_at(t);
  StepStats stats;
  FrictionModes modes_before;
  read_modes(*arm_, config_.dof(), stick_slip_, modes_before);
  if (finite && fault_kind_ != kIntegrator) {
    const StepResult step = arm_->write(zero, static_cast<double>(k + 1) * period);
    stats = step.stats;
    if (!step.ok) {  // the final state is then the one at t_k (the fault text says so)
      safe_stop_failed_ = true;
      safe_stop_flag_ = step.flag;
    }
  }
  r.safe_stop = true;
  r.final_torque = zero;
  if (!telemetry_) return;
  // Off the real-time path now: wait (a little) for a slot rather than lose this sample.
  TickSample* slot = telemetry_->try_claim();
  for (int i = 0; !slot && i < 100000; ++i) {
    std::this_thread::yield();
    slot = telemetry_->try_claim();
  }
  if (!slot) {
    ++r.telemetry_dropped;
    return;
  }
  TickSample& s = *slot;
  fill_motion(s, config_.dof(), k, t, (wake / 1000) + epoch_offset_us, x, measured, modes_before, d, zero, zero,
              d.q - x.q);
  s.wake_latency_ns = 0.0;
  s.compute_ns = static_cast<double>(now_ns(CLOCK_MONOTONIC) - wake);
  s.overruns = r.overruns;
  s.dropped = r.telemetry_dropped;
  s.steps = static_cast<std::int32_t>(stats.steps);
  s.rhs_evals = static_cast<std::int32_t>(stats.rhs_evals);
  // s at this state; the observer's last estimate (it is not updated by the safe stop).
  fill_estimates(s, config_.dof(), sliding_lambda_, measured, d, observer_.get());
  s.safe_stop = true;
  telemetry_->commit();
}

void ControlLoop::finish_fault_text() {
  // Runs on the loop thread after the loop, where allocation no longer matters;
  // the strings are short and this happens once.
  std::ostringstream os;
  switch (fault_kind_) {
    case kIntegrator:
      os << "integrator failure at tick " << fault_tick_ << ": " << plant_flag_name(config_.integrator.method, fault_flag_)
         << " (flag " << fault_flag_ << ")";
      break;
    case kNanState: os << "non-finite plant state at tick " << fault_tick_; break;
    case kNanTorque: os << "non-finite commanded torque at tick " << fault_tick_; break;
    case kArmStopped: os << "the arm at tick " << fault_tick_ << ": " << arm_->stop_text(); break;
    case kPlannerSilent:
      os << "the planner did not answer the state of tick " << fault_tick_ << " within "
         << config_.faults.planner_answer_timeout_s << " s (offline)";
      break;
    case kLimit: {
      const int joint = fault_limit_.joint + 1;
      const LimitViolation v = fault_limit_.violation;
      os << "joint " << joint << " "
         << (v == LimitViolation::kVelocity ? "velocity above qd_max"
                                            : v == LimitViolation::kPositionLow ? "position below q_min"
                                                                                : "position above q_max")
         << " after tick " << fault_tick_;
      break;
    }
    default:
      if (result_.reason == StopReason::kEmergencyStop) {
        os << "emergency stop (command seq " << result_.emergency_stop_seq << ")";
      } else if (result_.reason == StopReason::kOverruns) {
        os << result_.max_consecutive_overruns << " consecutive overruns (limit "
           << config_.stop_after_consecutive_overruns << ")";
      }
      break;
  }
  if (safe_stop_failed_) {
    os << (os.tellp() > 0 ? "; " : "") << "the safe stop's period under zero torque failed: "
       << plant_flag_name(config_.integrator.method, safe_stop_flag_) << " (flag " << safe_stop_flag_
       << "), final state at the stop tick";
  }
  result_.fault = os.str();
}

}  // namespace rrr
