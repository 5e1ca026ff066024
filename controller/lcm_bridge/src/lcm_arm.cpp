#include "lcm_bridge/lcm_arm.hpp"

#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "lcm_wire.hpp"
#include "loop/monotonic_clock.hpp"
#include "loop/realtime_settings.hpp"
#include "rrr_msgs/robot_command_t.hpp"
#include "rrr_msgs/robot_state_t.hpp"

namespace rrr {

struct LcmArm::State {
  std::int64_t seq = -1;
  std::int64_t arrival_ns = 0;  ///< CLOCK_MONOTONIC at the receiver
  double q[kMaxJoints] = {}, qd[kMaxJoints] = {};
  std::int8_t mode = 0;
  char reason[128] = {};
};

struct LcmArm::Command {
  std::int64_t answers_seq = 0;
  std::int64_t arrival_ns = 0;  ///< of the state it answers
  std::int8_t kind = rrr_msgs::robot_command_t::TORQUE;
  double tau[kMaxJoints] = {};
};

namespace {

timespec at_ns(std::int64_t ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

std::int64_t ns_of(double s) { return std::llround(s * 1e9); }

}  // namespace

LcmArm::LcmArm(const LoopConfig& config, const std::string& url)
    : config_(config),
      url_(url),
      n_(config.dof()),
      period_ns_(ns_of(config.period_s())),
      state_timeout_ns_(ns_of(config.arm.state_timeout_s)),
      connect_timeout_ns_(ns_of(config.arm.connect_timeout_s)),
      newest_(std::make_unique<State>()) {
  lcm_ = std::make_unique<lcm::LCM>(url);
  if (!lcm_->good()) throw std::runtime_error("arm: cannot open LCM at '" + url + "'");
  states_ = std::make_unique<SpscRing<State>>(64);
  commands_ = std::make_unique<SpscRing<Command>>(64);
  if (sem_init(&state_ready_, 0, 0) != 0 || sem_init(&wake_publisher_, 0, 0) != 0) {
    throw std::runtime_error("arm: sem_init failed");
  }
  first_.q = JointVector::Zero(n_);
  first_.qd = JointVector::Zero(n_);
  state_ = first_;
  subscription_ = lcm_->subscribe(config_.lcm.robot_state_channel, &LcmArm::on_state, this);
  // Both threads are on the loop's critical path (state in, command out): at
  // its SCHED_FIFO priority, or a busy machine delays the answer past the
  // robot's command timeout. A refusal is the loop thread's to report.
  receiver_ = std::thread([this] {
    apply_link_thread_priority(config_.realtime);
    while (!stop_threads_.load(std::memory_order_acquire)) {
      if (lcm_->handleTimeout(20) < 0) {  // a socket error: never spin at SCHED_FIFO
        ++receive_errors_;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  });
  publisher_ = std::thread([this] {
    apply_link_thread_priority(config_.realtime);
    publish_loop();
  });
}

void LcmArm::connect() {
  const std::string& url = url_;
  // The robot's first state: its pose is where the loop starts.
  const std::atomic<bool> no_stop{false};
  if (take_newest(now_ns(CLOCK_MONOTONIC) + connect_timeout_ns_, no_stop) != hardware::ArmReading::kOk) {
    const std::int64_t malformed = finish().malformed;  // the receiver stopped: its count is final
    throw std::runtime_error("arm: no robot_state_t on " + config_.lcm.robot_state_channel + " at '" + url +
                             "' within arm.connect_timeout_ms = " +
                             std::to_string(std::llround(config_.arm.connect_timeout_s * 1e3)) + " ms" +
                             (malformed ? " (" + std::to_string(malformed) +
                                              " messages that did not decode as a " + std::to_string(n_) +
                                              "-joint state: is the robot another arm?)"
                                        : " (is rrr_robot running, on the same LCM URL?)"));
  }
  for (int i = 0; i < n_; ++i) {
    first_.q[i] = newest_->q[i];
    first_.qd[i] = newest_->qd[i];
  }
  state_ = first_;
}

LcmArm::~LcmArm() {
  finish();
  if (subscription_) lcm_->unsubscribe(subscription_);
  sem_destroy(&state_ready_);
  sem_destroy(&wake_publisher_);
}

void LcmArm::on_state(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  const std::int64_t arrival = now_ns(CLOCK_MONOTONIC);
  // The joint count first (fingerprint 8, utime 8, seq 8, then num_joints):
  // a forged count would make the decoder allocate it, or throw inside LCM.
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  const int size = static_cast<int>(rbuf->data_size);
  rrr_msgs::robot_state_t m;
  bool ok = size >= 28 && lcm_wire::be32(p + 24) == n_;
  try {
    ok = ok && m.decode(rbuf->data, 0, size) == size;
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) {
    ++link_.malformed;
    return;
  }
  if (m.seq == last_seq_) {
    ++link_.duplicates;
    return;
  }
  if (m.seq < last_seq_) {
    ++link_.stale;  // overtaken: a newer state was received already
    return;
  }
  if (last_seq_ >= 0) link_.gaps += m.seq - last_seq_ - 1;
  last_seq_ = m.seq;
  ++link_.states_received;
  link_.robot_accepted = m.accepted;
  link_.robot_late = m.late;
  link_.robot_missed = m.missed;
  link_.robot_rejected = m.malformed + m.wrong_joints + m.not_finite + m.over_limit + m.unknown_seq + m.duplicate +
                         m.out_of_order + m.stale + m.unknown_kind;
  link_.robot_timeouts = m.timeouts;
  link_.robot_late_trips = m.late_trips;
  State* s = states_->try_claim();
  if (!s) {
    // Before the loop's first read the ring fills while nobody reads: not a loss.
    if (loop_reading_.load(std::memory_order_acquire)) ++link_.overflow;
    return;
  }
  s->seq = m.seq;
  s->arrival_ns = arrival;
  for (int i = 0; i < n_; ++i) {
    s->q[i] = m.q[i];
    s->qd[i] = m.qd[i];
  }
  s->mode = m.mode;
  std::snprintf(s->reason, sizeof s->reason, "%s", m.reason.c_str());
  states_->commit();
  sem_post(&state_ready_);
}

void LcmArm::publish_loop() {
  rrr_msgs::robot_command_t m;
  m.num_joints = n_;
  m.tau.assign(static_cast<std::size_t>(n_), 0.0);
  Command c;
  while (true) {
    sem_wait(&wake_publisher_);
    while (commands_->try_pop(c)) {
      m.utime = now_ns(CLOCK_REALTIME) / 1000;
      m.answers_seq = c.answers_seq;
      m.kind = c.kind;
      for (int i = 0; i < n_; ++i) m.tau[static_cast<std::size_t>(i)] = c.tau[i];
      if (lcm_->publish(config_.lcm.robot_command_channel, &m) != 0) ++publish_failures_;
      if (c.kind == rrr_msgs::robot_command_t::TORQUE) {
        const std::int64_t latency = now_ns(CLOCK_MONOTONIC) - c.arrival_ns;
        latency_.record(static_cast<double>(latency));
        if (latency > period_ns_) ++late_;
      }
    }
    if (stop_threads_.load(std::memory_order_acquire) && commands_->size() == 0) return;
  }
}

hardware::ArmReading::Status LcmArm::take_newest(std::int64_t give_up, const std::atomic<bool>& stop) noexcept {
  while (true) {
    bool got = false;
    while (const State* s = states_->try_front()) {
      if (got) ++missed_;  // a newer one follows: this one is never answered
      *newest_ = *s;
      states_->release();
      got = true;
    }
    if (got) return hardware::ArmReading::kOk;
    if (stop.load(std::memory_order_relaxed)) return hardware::ArmReading::kStopped;
    const std::int64_t now = now_ns(CLOCK_MONOTONIC);
    if (now >= give_up) return hardware::ArmReading::kLost;
    // Wake at least every 10 ms to look at the stop flag.
    const timespec ts = at_ns(std::min(give_up, now + 10000000));
    sem_clockwait(&state_ready_, CLOCK_MONOTONIC, &ts);
  }
}

void LcmArm::send(std::int8_t kind, const JointVector* tau) noexcept {
  Command* c = commands_->try_claim();
  if (!c) {
    ++overflow_;
    return;
  }
  c->answers_seq = newest_->seq;
  c->arrival_ns = newest_->arrival_ns;
  c->kind = kind;
  for (int i = 0; i < n_; ++i) c->tau[i] = tau ? (*tau)[i] : 0.0;
  commands_->commit();
  sem_post(&wake_publisher_);
}

hardware::ArmReading::Status LcmArm::handshake(const std::atomic<bool>& stop) noexcept {
  // The robot starts braking and leaves it only on a RESET: one answers each
  // state until a state says OK.
  // What queued before the loop ran is old (a full ring drops the newest):
  // emptied first, so that the RESET answers a fresh state.
  loop_reading_.store(true, std::memory_order_release);
  while (states_->try_front()) states_->release();
  const std::int64_t give_up = now_ns(CLOCK_MONOTONIC) + connect_timeout_ns_;
  hardware::ArmReading::Status st = take_newest(give_up, stop);
  while (st == hardware::ArmReading::kOk && newest_->mode != rrr_msgs::robot_state_t::OK) {
    if (now_ns(CLOCK_MONOTONIC) >= give_up) break;  // states come, none OK: read() says why
    send(rrr_msgs::robot_command_t::RESET, nullptr);
    ++resets_;
    // The next state: a robot that stops sending for state_timeout is lost.
    st = take_newest(now_ns(CLOCK_MONOTONIC) + state_timeout_ns_, stop);
  }
  return st;
}

hardware::ArmReading LcmArm::reading(hardware::ArmReading::Status s) noexcept {
  hardware::ArmReading r;
  r.status = s;
  r.tick = newest_->seq - seq0_;
  r.truth = &state_;  // a remote arm's true state is its measurement
  r.measured = &state_;
  return r;
}

hardware::ArmReading LcmArm::read(std::int64_t /*k*/, const std::atomic<bool>& stop) noexcept {
  hardware::ArmReading::Status st;
  if (!connected_) {
    st = handshake(stop);
    if (st == hardware::ArmReading::kOk && newest_->mode == rrr_msgs::robot_state_t::OK) {
      connected_ = true;
      seq0_ = newest_->seq;
      missed_ = 0;  // states queued before the loop ran were not the loop's to answer
    } else {
      stop_in_handshake_ = true;
    }
  } else {
    st = take_newest(now_ns(CLOCK_MONOTONIC) + state_timeout_ns_, stop);
  }
  if (st == hardware::ArmReading::kOk && newest_->mode != rrr_msgs::robot_state_t::OK) {
    st = hardware::ArmReading::kRobotStopped;
  }
  if (st == hardware::ArmReading::kLost || st == hardware::ArmReading::kRobotStopped) {
    stop_was_lost_ = st == hardware::ArmReading::kLost;
    stop_mode_ = newest_->mode;
    std::memcpy(stop_reason_, newest_->reason, sizeof stop_reason_);
    return reading(st);
  }
  if (st == hardware::ArmReading::kOk) {
    for (int i = 0; i < n_; ++i) {
      state_.q[i] = newest_->q[i];
      state_.qd[i] = newest_->qd[i];
    }
  }
  return reading(st);
}

StepResult LcmArm::write(const JointVector& tau, double /*t_next*/) noexcept {
  send(rrr_msgs::robot_command_t::TORQUE, &tau);
  answered_.fetch_add(1, std::memory_order_relaxed);
  return StepResult{};
}

std::string LcmArm::stop_text() const {
  const std::string seq = " (last state seq " + std::to_string(newest_->seq) + ")";
  if (stop_in_handshake_ && !stop_was_lost_) {
    return "the robot did not leave braking after " + std::to_string(resets_) + " RESETs within arm.connect_timeout_ms: " +
           stop_reason_ + seq;
  }
  if (stop_was_lost_ && stop_in_handshake_) {
    return "lost at start-up: states stopped before the robot left braking (" + std::to_string(resets_) +
           " RESETs sent)" + seq;
  }
  if (stop_was_lost_) {
    return "lost: no robot_state_t within " +
           std::to_string(static_cast<long>(std::lround(config_.arm.state_timeout_s * 1e3))) + " ms" + seq;
  }
  return std::string("the robot stopped itself (") + (stop_mode_ == rrr_msgs::robot_state_t::FAULT ? "fault" : "braking") +
         "): " + stop_reason_ + seq;
}

const LinkFigures& LcmArm::finish() {
  if (!finished_) {
    finished_ = true;
    stop_threads_.store(true, std::memory_order_release);
    sem_post(&wake_publisher_);
    if (publisher_.joinable()) publisher_.join();
    if (receiver_.joinable()) receiver_.join();
    link_.answered = answered_.load();
    link_.missed = missed_;
    link_.overflow += overflow_;
    link_.resets_sent = resets_;
    link_.late = late_;
    link_.publish_failures = publish_failures_;
    link_.receive_errors = receive_errors_;
    link_.latency = latency_;
  }
  return link_;
}

nlohmann::json link_json(const LinkFigures& f) {
  auto us = [&f](double p) { return f.latency.count() ? std::round(f.latency.percentile_ns(p) / 10.0) / 100.0 : 0.0; };
  nlohmann::json j;
  j["latency_us"] = {{"p50", us(50)}, {"p99", us(99)}, {"max", f.latency.max_ns() / 1e3}, {"count", f.latency.count()}};
  j["states_received"] = f.states_received;
  j["answered"] = f.answered;
  j["gaps"] = f.gaps;
  j["duplicates"] = f.duplicates;
  j["stale"] = f.stale;
  j["missed"] = f.missed;
  j["late"] = f.late;
  j["malformed"] = f.malformed;
  j["overflow"] = f.overflow;
  j["resets_sent"] = f.resets_sent;
  j["publish_failures"] = f.publish_failures;
  j["receive_errors"] = f.receive_errors;
  j["robot"] = {{"accepted", f.robot_accepted}, {"late", f.robot_late},         {"missed", f.robot_missed},
                {"rejected", f.robot_rejected}, {"timeouts", f.robot_timeouts}, {"late_trips", f.robot_late_trips}};
  return j;
}

}  // namespace rrr
