#include "lcm_bridge/robot_node.hpp"

#include <time.h>

#include <cmath>
#include <stdexcept>

#include "lcm_wire.hpp"
#include "loop/monotonic_clock.hpp"
#include "loop/realtime_settings.hpp"
#include "rrr_msgs/robot_command_t.hpp"
#include "rrr_msgs/robot_state_t.hpp"

namespace rrr {
namespace {

// robot_command_t on the wire: fingerprint 8, utime 8, answers_seq 8, kind 1,
// num_joints 4, then num_joints doubles.
constexpr int kHeaderBytes = 29;
constexpr int kMaxWireJoints = (1 << 26) / 8;  // 64 MiB: more than LCM carries in one message

}  // namespace

struct RobotNode::Received {
  hardware::RobotCommand cmd;
  bool malformed = false;
  std::int64_t arrival_ns = 0;  ///< CLOCK_MONOTONIC at the receiver
};

struct RobotNode::StateSample {
  std::int64_t seq = 0;
  std::int64_t utime = 0;
  int joints = 0;
  double q[kMaxJoints], qd[kMaxJoints], tau[kMaxJoints];
  std::int64_t command_seq = -1;
  std::int32_t command_age_us = -1;
  hardware::RobotMode mode = hardware::RobotMode::kBraking;
  const char* reason = "";
  hardware::RobotCounters counters;
};

RobotNode::RobotNode(const LoopConfig& config, lcm::LCM& lcm) : config_(config), lcm_(lcm) {
  if (config_.offline) throw std::invalid_argument("loop.offline: a robot runs on its own clock, in real time");
  if (config_.torque_delay_ticks != 0) {
    throw std::invalid_argument(
        "controller.torque_delay_ticks: must be 0 for a robot (the wire's own delay applies: a command acts from the tick after its state)");
  }
  const int n = config_.dof();
  const hardware::RobotServoConfig servo = config_.robot_servo_config();
  const std::unique_ptr<ArmModel> arm = config_.plant_model();
  servo_ = std::make_unique<hardware::RobotServo>(*arm, servo);
  if (servo.brake == hardware::BrakeKind::kDampedHold) {
    // The brake -D qd is held over a period: joint i alone decays by
    // (1 - D_i T / M_ii) a tick, which overshoots past 1 and diverges past 2.
    const JointVector q0 = config_.initial.q.size() == n ? config_.initial.q : JointVector::Zero(n);
    const JointMatrix M = arm->mass_matrix(q0);
    for (int i = 0; i < n; ++i) {
      const double ratio = servo.damping[i] * servo.period_s / M(i, i);
      if (!(ratio < 1.0)) {
        throw std::invalid_argument("servo.damping[" + std::to_string(i) + "]: D T / M_ii = " + std::to_string(ratio) +
                                    " at the initial pose; the held brake overshoots at 1 and diverges at 2: lower D "
                                    "or raise loop.rate_hz");
      }
    }
  }
  plant_ = make_plant(*config_.plant_model(), config_.integrator, 0.0, config_.initial, config_.plant_options);
  sensors_ = std::make_unique<JointSensors>(config_.sensing, n, config_.period_s());
  received_ = std::make_unique<SpscRing<Received>>(256);
  states_ = std::make_unique<SpscRing<StateSample>>(1024);
  if (sem_init(&wake_publisher_, 0, 0) != 0) throw std::runtime_error("rrr_robot: sem_init failed");
  subscription_ = lcm_.subscribe(config_.lcm.robot_command_channel, &RobotNode::on_command, this);
}

RobotNode::~RobotNode() {
  stop_threads_.store(true);
  sem_post(&wake_publisher_);
  if (receiver_.joinable()) receiver_.join();
  if (publisher_.joinable()) publisher_.join();
  if (subscription_) lcm_.unsubscribe(subscription_);
  sem_destroy(&wake_publisher_);
}

void RobotNode::on_command(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  Received r;
  r.arrival_ns = now_ns(CLOCK_MONOTONIC);
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  const int size = static_cast<int>(rbuf->data_size);
  // The header first, so that a huge joint count costs nothing.
  const std::int32_t joints = size >= kHeaderBytes ? lcm_wire::be32(p + 25) : -1;
  rrr_msgs::robot_command_t m;
  // A well-formed message of any joint count decodes (what it allocates is
  // its own size); the servo counts a count that is not the arm's.
  if (joints < 0 || joints > kMaxWireJoints || size != kHeaderBytes + 8 * joints || m.decode(rbuf->data, 0, size) != size) {
    r.malformed = true;
  } else {
    r.cmd.kind = m.kind;
    r.cmd.answers_seq = m.answers_seq;
    r.cmd.joints = m.num_joints;
    const int copied = m.num_joints <= kMaxJoints ? m.num_joints : 0;  // more: wrong_joints, tau not needed
    r.cmd.tau.resize(copied);
    for (int i = 0; i < copied; ++i) r.cmd.tau[i] = m.tau[i];
  }
  if (!received_->try_push(r)) commands_overflow_.fetch_add(1);
}

void RobotNode::publish_loop() {
  rrr_msgs::robot_state_t m;
  StateSample s;
  while (true) {
    sem_wait(&wake_publisher_);
    while (states_->try_pop(s)) {
      m.utime = s.utime;
      m.seq = s.seq;
      m.num_joints = s.joints;
      m.q.assign(s.q, s.q + s.joints);
      m.qd.assign(s.qd, s.qd + s.joints);
      m.tau.assign(s.tau, s.tau + s.joints);
      m.command_seq = s.command_seq;
      m.command_age_us = s.command_age_us;
      m.mode = static_cast<std::int8_t>(s.mode);
      m.reason = s.reason;
      const hardware::RobotCounters& k = s.counters;
      m.accepted = k.accepted;
      m.late = k.late;
      m.missed = k.missed;
      m.malformed = k.malformed;
      m.wrong_joints = k.wrong_joints;
      m.not_finite = k.not_finite;
      m.over_limit = k.over_limit;
      m.unknown_seq = k.unknown_seq;
      m.duplicate = k.duplicate;
      m.out_of_order = k.out_of_order;
      m.stale = k.stale;
      m.unknown_kind = k.unknown_kind;
      m.while_braking = k.while_braking;
      m.resets = k.resets;
      m.resets_refused = k.resets_refused;
      m.timeouts = k.timeouts;
      m.late_trips = k.late_trips;
      m.faults = k.faults;
      lcm_.publish(config_.lcm.robot_state_channel, &m);
    }
    if (stop_threads_.load(std::memory_order_acquire) && states_->size() == 0) return;
  }
}

RobotRunResult RobotNode::run(const std::atomic<bool>& stop) {
  RobotRunResult r;
  const int n = config_.dof();
  // The receiver and the publisher are on the servo's path to and from the
  // controller: at the servo's SCHED_FIFO priority (refusals: the servo's to report).
  receiver_ = std::thread([this] {
    apply_link_thread_priority(config_.realtime);
    while (!stop_threads_.load(std::memory_order_acquire)) {
      if (lcm_.handleTimeout(20) < 0) {
        receive_errors_.fetch_add(1);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  });
  publisher_ = std::thread([this] {
    apply_link_thread_priority(config_.realtime);
    publish_loop();
  });
  apply_realtime_settings(config_.realtime);

  const std::int64_t period_ns = std::llround(config_.period_s() * 1e9);
  const double period = config_.period_s();
  const std::int64_t n_ticks = config_.duration_s > 0 ? config_.ticks() : -1;  // 0: until stopped
  const double spin_ns = config_.realtime.spin_margin_us * 1e3;
  const std::int64_t start = now_ns(CLOCK_MONOTONIC) + period_ns;
  const std::int64_t epoch_offset_us = (now_ns(CLOCK_REALTIME) - now_ns(CLOCK_MONOTONIC)) / 1000;
  const bool ideal = config_.sensing.ideal();
  PlantState truth, measured;
  hardware::RobotMode previous = hardware::RobotMode::kBraking;
  // When each of the last kHandoffs states was handed to the publisher (ns), for the round trip.
  constexpr std::int64_t kHandoffs = 1024;
  std::int64_t handed_ns[kHandoffs] = {};
  r.stop_reason = "completed";
  int plant_flag = 0;
  std::int64_t j = 0;
  for (; n_ticks < 0 || j < n_ticks; ++j) {
    if (stop.load(std::memory_order_relaxed)) {
      r.stop_reason = "signal";
      break;
    }
    const std::int64_t deadline = start + j * period_ns;
    if (spin_ns > 0) {
      sleep_until_ns(deadline - static_cast<std::int64_t>(spin_ns));
      while (now_ns(CLOCK_MONOTONIC) < deadline) {
      }
    } else {
      sleep_until_ns(deadline);
    }
    const std::int64_t wake = now_ns(CLOCK_MONOTONIC);
    r.wake_latency.record(static_cast<double>(wake - deadline));

    // The commands that arrived since the last tick, in arrival order.
    Received c;
    while (received_->try_pop(c)) {
      if (c.malformed) {
        servo_->count_malformed();
      } else if (servo_->offer(c.cmd, j) == hardware::CommandVerdict::kAccepted && c.cmd.answers_seq > j - kHandoffs &&
                 handed_ns[c.cmd.answers_seq % kHandoffs] != 0) {  // 0: a state never published (a forged seq)
        r.round_trip.record(static_cast<double>(c.arrival_ns - handed_ns[c.cmd.answers_seq % kHandoffs]));
      }
    }
    truth = plant_->state();
    if (!ideal) measured = sensors_->measure(truth);
    const PlantState& x = ideal ? truth : measured;
    const hardware::ServoOutput& out = servo_->tick(j, x.q, x.qd);
    if (previous == hardware::RobotMode::kOk && out.mode != hardware::RobotMode::kOk) {
      if (r.first_braking_tick < 0) r.first_braking_tick = j;
      r.last_braking_tick = j;
      ++r.brakings;
    }
    previous = out.mode;

    if (StateSample* s = states_->try_claim()) {
      s->seq = j;
      s->utime = wake / 1000 + epoch_offset_us;
      s->joints = n;
      for (int i = 0; i < n; ++i) {
        s->q[i] = x.q[i];
        s->qd[i] = x.qd[i];
        s->tau[i] = out.tau[i];
      }
      s->command_seq = out.command_seq;
      s->command_age_us = out.command_age_s < 0 ? -1 : static_cast<std::int32_t>(std::lround(out.command_age_s * 1e6));
      s->mode = out.mode;
      s->reason = out.reason;
      s->counters = servo_->counters();
      handed_ns[j % kHandoffs] = now_ns(CLOCK_MONOTONIC);  // before the hand-off: no answer can precede it
      states_->commit();
      sem_post(&wake_publisher_);
    } else {
      ++r.states_dropped;
      handed_ns[j % kHandoffs] = 0;  // never published: nothing can answer it
    }

    const StepResult step = plant_->step_to(out.tau, static_cast<double>(j + 1) * period);
    const std::int64_t done = now_ns(CLOCK_MONOTONIC);
    r.compute.record(static_cast<double>(done - wake));
    if (done > deadline + period_ns) ++r.overruns;
    if (!step.ok) {
      plant_flag = step.flag;  // the message is formatted after the loop (it allocates)
      ++j;
      break;
    }
  }
  r.ticks = j;
  if (plant_flag != 0) r.stop_reason = "plant: the integrator failed (flag " + std::to_string(plant_flag) + ")";
  stop_threads_.store(true, std::memory_order_release);
  sem_post(&wake_publisher_);
  if (publisher_.joinable()) publisher_.join();
  if (receiver_.joinable()) receiver_.join();
  r.counters = servo_->counters();
  r.final_mode = servo_->output().mode;
  r.final_reason = servo_->output().reason;
  r.commands_overflow = commands_overflow_.load();
  r.receive_errors = receive_errors_.load();
  r.final_state = plant_->state();
  return r;
}

nlohmann::json robot_summary_json(const LoopConfig& config, const RobotRunResult& r) {
  const hardware::RobotCounters& k = r.counters;
  // Percentiles to the histogram's 2 % bins: three significant digits, no more.
  auto digits3 = [](double v) {
    if (!(v > 0)) return 0.0;
    const double scale = std::pow(10.0, 2 - std::floor(std::log10(v)));
    return std::round(v * scale) / scale;
  };
  auto us = [&](const DurationHistogram& h, double p) { return h.count() ? digits3(h.percentile_ns(p) / 1e3) : 0.0; };
  nlohmann::json j;
  j["robot"] = config.robot.name;
  j["rate_hz"] = config.rate_hz;
  j["ticks"] = r.ticks;
  j["stop_reason"] = r.stop_reason;
  j["final_mode"] = hardware::robot_mode_name(r.final_mode);
  j["final_reason"] = r.final_reason;
  j["first_braking_tick"] = r.first_braking_tick;
  j["last_braking_tick"] = r.last_braking_tick;
  j["brakings"] = r.brakings;
  j["overruns"] = r.overruns;
  j["wake_latency_us"] = {{"p50", us(r.wake_latency, 50)}, {"p99", us(r.wake_latency, 99)}, {"max", r.wake_latency.max_ns() / 1e3}};
  j["compute_us"] = {{"p50", us(r.compute, 50)}, {"p99", us(r.compute, 99)}, {"max", r.compute.max_ns() / 1e3}};
  j["round_trip_us"] = {{"p50", us(r.round_trip, 50)},
                        {"p99", us(r.round_trip, 99)},
                        {"max", r.round_trip.max_ns() / 1e3},
                        {"count", r.round_trip.count()}};
  j["states_dropped"] = r.states_dropped;
  j["commands_overflow"] = r.commands_overflow;
  j["lcm_receive_errors"] = r.receive_errors;
  j["commands"] = {{"accepted", k.accepted},         {"late", k.late},
                   {"missed", k.missed},             {"rejected", k.rejected()},
                   {"malformed", k.malformed},       {"wrong_joints", k.wrong_joints},
                   {"not_finite", k.not_finite},     {"over_limit", k.over_limit},
                   {"unknown_seq", k.unknown_seq},   {"duplicate", k.duplicate},
                   {"out_of_order", k.out_of_order}, {"stale", k.stale},
                   {"unknown_kind", k.unknown_kind}, {"while_braking", k.while_braking},
                   {"resets", k.resets},             {"resets_refused", k.resets_refused}};
  j["watchdog"] = {{"timeouts", k.timeouts}, {"late_trips", k.late_trips}, {"faults", k.faults}};
  std::vector<double> q(r.final_state.q.data(), r.final_state.q.data() + r.final_state.q.size());
  std::vector<double> qd(r.final_state.qd.data(), r.final_state.qd.data() + r.final_state.qd.size());
  j["final_q_rad"] = q;
  j["final_qd_rad_s"] = qd;
  return j;
}

}  // namespace rrr
