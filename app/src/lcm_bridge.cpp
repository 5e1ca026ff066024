#include "app/lcm_bridge.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <sys/time.h>

namespace rrr {
namespace {

std::int64_t wall_us() {
  timeval tv;
  gettimeofday(&tv, nullptr);
  return static_cast<std::int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
}

void copy3(double* dst, const double* src) { std::memcpy(dst, src, 3 * sizeof(double)); }

// Big-endian reads for the command header (LCM's wire format).
std::int64_t be64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<std::int64_t>(v);
}
std::int32_t be32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | p[i];
  return static_cast<std::int32_t>(v);
}

}  // namespace

rrr_msgs::arm_state_t to_state_message(const TickSample& s) {
  rrr_msgs::arm_state_t m;
  m.utime = s.utime;
  m.tick = s.tick;
  m.t = s.t;
  copy3(m.q, s.q);
  copy3(m.qd, s.qd);
  copy3(m.qdd, s.qdd);
  copy3(m.tau_cmd, s.tau_cmd);
  copy3(m.tau, s.tau);
  copy3(m.q_des, s.q_d);
  copy3(m.qd_des, s.qd_d);
  copy3(m.qdd_des, s.qdd_d);
  m.tip[0] = s.tip[0];
  m.tip[1] = s.tip[1];
  copy3(m.error, s.error);
  return m;
}

rrr_msgs::loop_timing_t to_timing_message(const TickSample& s, double period_s) {
  rrr_msgs::loop_timing_t m;
  m.utime = s.utime;
  m.tick = s.tick;
  m.period_us = period_s * 1e6;
  m.wake_latency_us = s.wake_latency_ns * 1e-3;
  m.compute_us = s.compute_ns * 1e-3;
  m.overruns = s.overruns;
  m.telemetry_dropped = s.dropped;
  m.integrator_steps = s.steps;
  m.rhs_evals = s.rhs_evals;
  return m;
}

CommandVerdict decode_command(const void* data, int size, const JointLimits& limits, LoopCommand& out,
                              bool& emergency, std::int64_t& seq, std::string& reason) noexcept {
  emergency = false;
  seq = -1;
  try {
    // Header: fingerprint (8), utime (8), seq (8), kind (1), num_waypoints (4).
    constexpr int kHeader = 8 + 8 + 8 + 1 + 4;
    const auto* p = static_cast<const std::uint8_t*>(data);
    if (!data || size < kHeader) {
      reason = "malformed: " + std::to_string(size) + " bytes is shorter than a command header";
      return CommandVerdict::kMalformed;
    }
    if (be64(p) != rrr_msgs::command_t::getHash()) {
      reason = "malformed: fingerprint is not rrr_msgs.command_t";
      return CommandVerdict::kMalformed;
    }
    const std::int32_t n = be32(p + 25);
    if (n < 0 || n > QuinticTrajectory::kMaxWaypoints) {
      seq = be64(p + 16);
      reason = "num_waypoints " + std::to_string(n) + " outside 0.." + std::to_string(QuinticTrajectory::kMaxWaypoints);
      return CommandVerdict::kRejected;
    }
    rrr_msgs::command_t msg;
    const int used = msg.decode(data, 0, size);
    if (used < 0) {
      reason = "malformed: truncated or inconsistent command_t (" + std::to_string(size) + " bytes)";
      return CommandVerdict::kMalformed;
    }
    seq = msg.seq;
    switch (msg.kind) {
      case rrr_msgs::command_t::EMERGENCY_STOP:
        emergency = true;  // always accepted, whatever else the message holds
        return CommandVerdict::kAccepted;
      case rrr_msgs::command_t::HOLD:
        out.kind = LoopCommand::kHold;
        break;
      case rrr_msgs::command_t::STOP:
        out.kind = LoopCommand::kStop;
        break;
      case rrr_msgs::command_t::TRAJECTORY:
        out.kind = LoopCommand::kTrajectory;
        break;
      default:
        reason = "unknown command kind " + std::to_string(static_cast<int>(msg.kind));
        return CommandVerdict::kRejected;
    }
    out.seq = msg.seq;
    out.num_waypoints = 0;
    if (out.kind == LoopCommand::kTrajectory) {
      if (msg.num_waypoints < 1) {
        reason = "trajectory needs at least one waypoint";
        return CommandVerdict::kRejected;
      }
      for (int i = 0; i < msg.num_waypoints; ++i) {
        const double duration = msg.duration[i];
        if (!std::isfinite(duration) || !(duration > 0) || duration > 1e6) {
          reason = "waypoint " + std::to_string(i) + ": duration must be finite and in (0, 1e6] s";
          return CommandVerdict::kRejected;
        }
        for (int j = 0; j < 3; ++j) {
          const double q = msg.q[i][j];
          if (!std::isfinite(q)) {
            reason = "waypoint " + std::to_string(i) + ": q[" + std::to_string(j) + "] is not finite";
            return CommandVerdict::kRejected;
          }
          if (q < limits.q_min[j] || q > limits.q_max[j]) {
            reason = "waypoint " + std::to_string(i) + ": q[" + std::to_string(j) + "] = " + std::to_string(q) +
                     " rad outside the joint limits [" + std::to_string(limits.q_min[j]) + ", " +
                     std::to_string(limits.q_max[j]) + "]";
            return CommandVerdict::kRejected;
          }
        }
        out.waypoints[i].q = Vector3(msg.q[i][0], msg.q[i][1], msg.q[i][2]);
        out.waypoints[i].duration = duration;
      }
      out.num_waypoints = msg.num_waypoints;
    } else if (msg.num_waypoints != 0) {
      reason = "only TRAJECTORY commands carry waypoints";
      return CommandVerdict::kRejected;
    }
    return CommandVerdict::kAccepted;
  } catch (...) {
    reason = "malformed: could not be decoded";
    return CommandVerdict::kMalformed;
  }
}

// --- TelemetryPublisher -------------------------------------------------------

TelemetryPublisher::TelemetryPublisher(lcm::LCM* lcm, const LoopConfig& config, SpscRing<TickSample>& samples,
                                       SpscRing<LoopEvent>& events, const CommandCounters& counters,
                                       std::FILE* trace)
    : lcm_(lcm),
      config_(config),
      samples_(samples),
      events_(events),
      counters_(counters),
      trace_(trace),
      batch_size_(config.lcm.effective_batch_size(config.rate_hz, config.batch)),
      min_gap_(config.lcm.effective_max_messages_per_s(config.batch) > 0
                   ? std::chrono::duration<double>(1.0 / config.lcm.effective_max_messages_per_s(config.batch))
                   : std::chrono::duration<double>(0)) {
  batch_.samples.reserve(static_cast<std::size_t>(batch_size_));
}

void TelemetryPublisher::pace() {
  if (min_gap_.count() <= 0) return;
  // Batch mode produces samples far faster than real time; spacing the
  // messages lets UDP receivers (lcm-logger) keep up. The loop waits on the
  // ring meanwhile, so nothing is lost.
  next_send_ = std::max(next_send_, std::chrono::steady_clock::now());
  std::this_thread::sleep_until(next_send_);
  next_send_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(min_gap_);
}

TelemetryPublisher::~TelemetryPublisher() { finish(); }

void TelemetryPublisher::start() { thread_ = std::thread([this] { run(); }); }

void TelemetryPublisher::finish() {
  done_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void TelemetryPublisher::publish_status(std::int64_t command_seq, bool accepted, const std::string& reason) {
  if (!lcm_) return;
  rrr_msgs::status_t st;
  st.utime = wall_us();
  st.tick = last_tick_.load();
  st.mode = static_cast<std::int8_t>(mode_.load());
  st.fault = mode_.load() >= LoopEvent::kFaultMode ? fault_ : "";
  st.command_seq = command_seq;
  st.command_accepted = accepted;
  st.reason = reason;
  st.commands_accepted = counters_.accepted.load();
  st.commands_rejected = counters_.rejected.load();
  st.malformed_messages = counters_.malformed.load();
  lcm_->publish(config_.lcm.status_channel, &st);
}

void TelemetryPublisher::flush_batch() {
  if (batch_.samples.empty()) return;
  pace();
  batch_.utime = wall_us();
  batch_.count = static_cast<std::int32_t>(batch_.samples.size());
  if (lcm_->publish(config_.lcm.batch_channel, &batch_) != 0) failures_.fetch_add(1);
  batch_.samples.clear();
}

void TelemetryPublisher::publish_sample(const TickSample& s) {
  last_tick_.store(s.tick);
  if (trace_ && s.tick % config_.trace_every == 0) {
    std::fprintf(trace_, "%.9f,%lld", s.t, static_cast<long long>(s.tick));
    for (const double* a : {s.q, s.qd, s.tau, s.q_d})
      for (int i = 0; i < 3; ++i) std::fprintf(trace_, ",%.17g", a[i]);
    std::fputc('\n', trace_);
  }
  if (!lcm_ || s.tick % config_.lcm.publish_every != 0) return;
  if (batch_size_ > 1) {
    batch_.samples.push_back(to_state_message(s));
    if (static_cast<long>(batch_.samples.size()) >= batch_size_) {
      flush_batch();
      const rrr_msgs::loop_timing_t timing = to_timing_message(s, config_.period_s());
      if (lcm_->publish(config_.lcm.timing_channel, &timing) != 0) failures_.fetch_add(1);
    }
  } else {
    pace();
    const rrr_msgs::arm_state_t state = to_state_message(s);
    if (lcm_->publish(config_.lcm.state_channel, &state) != 0) failures_.fetch_add(1);
    const rrr_msgs::loop_timing_t timing = to_timing_message(s, config_.period_s());
    if (lcm_->publish(config_.lcm.timing_channel, &timing) != 0) failures_.fetch_add(1);
  }
  published_.fetch_add(1);
}

void TelemetryPublisher::run() {
  auto next_heartbeat = std::chrono::steady_clock::now();
  TickSample s;
  LoopEvent e;
  for (;;) {
    bool any = false;
    while (samples_.try_pop(s)) {
      any = true;
      publish_sample(s);
    }
    while (events_.try_pop(e)) {
      any = true;
      last_tick_.store(std::max<std::int64_t>(last_tick_.load(), e.tick));
      if (e.kind == LoopEvent::kStopped) {
        if (lcm_ && batch_size_ > 1) flush_batch();
      }
      mode_.store(e.mode);
      publish_status(e.kind == LoopEvent::kCommandApplied ? e.seq : -1, true, "");
    }
    if (lcm_ && std::chrono::steady_clock::now() >= next_heartbeat) {
      next_heartbeat += std::chrono::seconds(1);
      publish_status(-1, true, "");
    }
    if (!any) {
      if (done_.load(std::memory_order_acquire) && samples_.size() == 0 && events_.size() == 0) break;
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  if (lcm_ && batch_size_ > 1) flush_batch();
}

// --- CommandServer ------------------------------------------------------------

CommandServer::CommandServer(lcm::LCM& lcm, const LoopConfig& config, SpscRing<LoopCommand>& commands,
                             std::atomic<std::int64_t>& emergency_stop, CommandCounters& counters,
                             TelemetryPublisher& status)
    : lcm_(lcm), config_(config), commands_(commands), emergency_stop_(emergency_stop), counters_(counters),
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
    while (!stop_.load(std::memory_order_acquire)) lcm_.handleTimeout(50);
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
  if (v == CommandVerdict::kAccepted && emergency) {
    std::int64_t expected = -1;
    emergency_stop_.compare_exchange_strong(expected, seq < 0 ? 0 : seq);
    counters_.accepted.fetch_add(1);
    status_.publish_status(seq, true, "");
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
  status_.publish_status(seq, true, "");
}

}  // namespace rrr
