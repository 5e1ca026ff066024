#include "lcm_bridge/telemetry_publisher.hpp"

#include <sys/time.h>

#include <algorithm>
#include <limits>

#include "lcm_bridge/message_mapping.hpp"
#include "loop/parameter_truth.hpp"
#include "rrr_msgs/status_t.hpp"

namespace rrr {
namespace {

std::int64_t wall_us() {
  timeval tv;
  gettimeofday(&tv, nullptr);
  return static_cast<std::int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
}

}  // namespace

TelemetryPublisher::TelemetryPublisher(lcm::LCM* lcm, const LoopConfig& config, SpscRing<TickSample>& samples,
                                       SpscRing<LoopEvent>& events, BridgeCounters& counters, TraceWriter* trace)
    : lcm_(lcm),
      config_(config),
      samples_(samples),
      events_(events),
      counters_(counters),
      trace_(trace),
      derive_(*config.plant_model(), config.plant_options),
      batch_size_(config.lcm.effective_batch_size(config.rate_hz, config.offline)),
      min_gap_(config.lcm.effective_max_messages_per_s(config.offline) > 0
                   ? std::chrono::duration<double>(1.0 / config.lcm.effective_max_messages_per_s(config.offline))
                   : std::chrono::duration<double>(0)) {
  batch_.samples.reserve(static_cast<std::size_t>(batch_size_));
  if (config.observer_gain.size() != 0) {  // the observer's model, for the true disturbance it estimates
    const std::optional<JointFriction> f = config.compensation_friction_model();
    derive_.set_observer_model(*config.controller_arm_model(), f ? &*f : nullptr);
  }
}

TelemetryPublisher::~TelemetryPublisher() { finish(); }

void TelemetryPublisher::publish_parameters_from(SpscRing<ParameterSample>& ring,
                                                 const LoopResult::Adaptation& adaptation) {
  if (!lcm_) return;  // nothing to publish to: the ring stays unused (the loop then drops and counts)
  parameters_ = &ring;
  const auto model = config_.controller_arm_model();
  const int p = model->parameter_count();
  const ParameterTruth truth = plant_parameter_truth(config_);
  rrr_msgs::parameter_estimate_t& m = parameter_msg_;
  m.num_parameters = p;
  m.names.clear();
  for (int k = 0; k < p; ++k) m.names.emplace_back(model->parameter_name(k));
  m.theta_start.assign(adaptation.initial.data(), adaptation.initial.data() + p);
  m.gamma.assign(adaptation.gamma.data(), adaptation.gamma.data() + p);
  m.truth_note = truth.not_comparable;
  m.theta_true.assign(static_cast<std::size_t>(p), std::numeric_limits<double>::quiet_NaN());
  if (truth.not_comparable.empty()) m.theta_true.assign(truth.theta.data(), truth.theta.data() + p);
  m.theta_hat.assign(static_cast<std::size_t>(p), 0.0);
}

void TelemetryPublisher::publish_parameters(const ParameterSample& p) {
  rrr_msgs::parameter_estimate_t& m = parameter_msg_;
  m.utime = p.utime;
  m.tick = p.tick;
  m.t = p.t;
  m.run_ended = p.run_ended;
  for (int k = 0; k < m.num_parameters && k < p.count; ++k) m.theta_hat[static_cast<std::size_t>(k)] = p.theta_hat[k];
  m.projection_ticks = p.projection_ticks;
  m.projected_constraints = p.projected_constraints;
  pace();  // one budget with the state messages (offline: receivers keep up)
  if (lcm_->publish(config_.lcm.parameter_channel, &m) != 0) counters_.publish_failures.fetch_add(1);
}

void TelemetryPublisher::drain_parameters() {
  if (!parameters_) return;
  ParameterSample p;
  while (parameters_->try_pop(p)) publish_parameters(p);
}

void TelemetryPublisher::start() { thread_ = std::thread([this] { run(); }); }

void TelemetryPublisher::finish() {
  done_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void TelemetryPublisher::pace() {
  if (min_gap_.count() <= 0) return;
  // Offline mode produces samples far faster than real time; spacing the
  // messages lets UDP receivers (lcm-logger) keep up. The loop waits on the
  // ring meanwhile, so nothing is lost.
  next_send_ = std::max(next_send_, std::chrono::steady_clock::now());
  std::this_thread::sleep_until(next_send_);
  next_send_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(min_gap_);
}

void TelemetryPublisher::publish_final(const LoopResult& result) {
  {
    std::lock_guard<std::mutex> lock(final_mutex_);
    fault_ = result.fault;
    events_dropped_ = result.events_dropped;
    telemetry_dropped_ = result.telemetry_dropped;
    parameters_dropped_ = result.parameters_dropped;
  }
  publish_status(-1, true, "");
}

void TelemetryPublisher::publish_status(std::int64_t command_seq, bool accepted, const std::string& reason,
                                        std::optional<std::int64_t> tick, bool applied,
                                        const std::string& answered_channel) {
  if (!lcm_) return;
  rrr_msgs::status_t st;
  st.utime = wall_us();
  st.tick = tick ? *tick : last_tick_.load();
  st.command_applied = applied;
  st.mode = static_cast<std::int8_t>(mode_.load());
  {
    std::lock_guard<std::mutex> lock(final_mutex_);
    st.fault = st.mode >= static_cast<std::int8_t>(LoopMode::kFault) ? fault_ : "";
    st.events_dropped = events_dropped_;
    st.telemetry_dropped = telemetry_dropped_;
    st.parameters_dropped = parameters_dropped_;
  }
  st.command_seq = command_seq;
  st.answered_channel = answered_channel;
  st.command_accepted = accepted;
  st.reason = reason;
  st.commands_accepted = counters_.accepted.load();
  st.commands_rejected = counters_.rejected.load();
  st.malformed_messages = counters_.malformed.load();
  st.commands_not_applied = counters_.not_applied.load();
  st.telemetry_published = counters_.published.load();
  st.telemetry_publish_failures = counters_.publish_failures.load();
  st.status_publish_failures = counters_.status_publish_failures.load();
  st.receive_errors = counters_.receive_errors.load();
  st.trace_write_errors = trace_ ? trace_->write_errors() : 0;
  st.trace_missing_rows = trace_ ? trace_->missing_rows() : 0;
  if (lcm_->publish(config_.lcm.status_channel, &st) != 0) counters_.status_publish_failures.fetch_add(1);
}

void TelemetryPublisher::publish_timing(const TickSample& s) {
  const rrr_msgs::loop_timing_t timing = to_timing_message(s, config_.period_s());
  if (lcm_->publish(config_.lcm.timing_channel, &timing) != 0) counters_.publish_failures.fetch_add(1);
}

void TelemetryPublisher::flush_batch() {
  if (batch_.samples.empty()) return;
  pace();
  batch_.utime = wall_us();
  batch_.count = static_cast<std::int32_t>(batch_.samples.size());
  if (lcm_->publish(config_.lcm.batch_channel, &batch_) != 0) counters_.publish_failures.fetch_add(1);
  batch_.samples.clear();
  publish_timing(last_batched_);  // one timing message per state message, a partial last batch too
}

void TelemetryPublisher::publish_sample(TickSample& s) {
  last_tick_.store(s.tick);
  // The safe-stop sample is always published, whatever the decimation.
  const bool publish = lcm_ && (s.tick % config_.lcm.publish_every == 0 || s.safe_stop);
  // qdd and the tool pose, here rather than on the loop's thread.
  if (publish || trace_) derive_.fill(s);
  if (trace_) trace_->write(s);
  if (!publish) return;
  // The drawing's points (frame origins at q_true and q, the tip at q_d),
  // only for what is published: not in the trace, not on the loop's thread.
  TickFrames frames;
  derive_.frames(s, frames);
  if (batch_size_ > 1) {
    batch_.samples.push_back(to_state_message(s, frames));
    last_batched_ = s;
    if (static_cast<long>(batch_.samples.size()) >= batch_size_) flush_batch();
  } else {
    pace();
    const rrr_msgs::arm_state_t state = to_state_message(s, frames);
    if (lcm_->publish(config_.lcm.state_channel, &state) != 0) counters_.publish_failures.fetch_add(1);
    publish_timing(s);
  }
  counters_.published.fetch_add(1);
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
    if (parameters_ && parameters_->size() != 0) {
      any = true;
      drain_parameters();
    }
    while (events_.try_pop(e)) {
      any = true;
      last_tick_.store(std::max<std::int64_t>(last_tick_.load(), e.tick));
      if (e.kind == LoopEvent::kRunEnded) {
        // The last samples (the safe stop among them) and the final theta^ go out before the final mode.
        while (samples_.try_pop(s)) publish_sample(s);
        if (lcm_ && batch_size_ > 1) flush_batch();
        drain_parameters();
      }
      mode_.store(static_cast<int>(e.mode));
      const std::string& from = e.planner_goal ? config_.lcm.planner_goal_channel : config_.lcm.command_channel;
      if (e.kind == LoopEvent::kCommandApplied) {  // a command's second answer: the tick that applied it
        publish_status(e.seq, true, "", e.tick, true, from);
      } else if (e.kind == LoopEvent::kCommandFailed) {
        counters_.not_applied.fetch_add(1);
        publish_status(e.seq, false, std::string("not applied: ") + e.reason, e.tick, false, from);
      } else {
        publish_status(-1, true, "");
      }
    }
    if (lcm_ && std::chrono::steady_clock::now() >= next_heartbeat) {
      next_heartbeat += std::chrono::seconds(1);
      publish_status(-1, true, "");
    }
    if (!any) {
      if (done_.load(std::memory_order_acquire) && samples_.size() == 0 && events_.size() == 0 &&
          (!parameters_ || parameters_->size() == 0)) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  if (lcm_ && batch_size_ > 1) flush_batch();
}

}  // namespace rrr
