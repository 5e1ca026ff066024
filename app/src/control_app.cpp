#include "app/control_app.hpp"

namespace rrr {
namespace {

LoopChannels channels_for(bool telemetry, bool commands, SpscRing<TickSample>& samples, SpscRing<LoopEvent>& events,
                          SpscRing<LoopCommand>& cmds, std::atomic<std::int64_t>& estop) {
  LoopChannels c;
  if (telemetry) c.telemetry = &samples;
  c.events = &events;
  if (commands) {
    c.commands = &cmds;
    c.emergency_stop = &estop;
  }
  return c;
}

}  // namespace

ControlApp::ControlApp(const LoopConfig& config, lcm::LCM* lcm, std::FILE* trace, std::size_t telemetry_capacity)
    : config_(config),
      samples_(telemetry_capacity),
      events_(1 << 12),
      commands_(64),
      loop_(std::make_unique<ControlLoop>(
          config_, channels_for(trace || lcm, lcm != nullptr, samples_, events_, commands_, emergency_stop_))),
      publisher_(lcm, config_, samples_, events_, counters_, trace) {
  if (lcm) server_ = std::make_unique<CommandServer>(*lcm, config_, commands_, emergency_stop_, counters_, publisher_);
}

ControlApp::~ControlApp() {
  if (rt_.joinable()) wait();
}

void ControlApp::start(const std::atomic<bool>& stop) {
  publisher_.start();
  if (server_) server_->start();
  rt_ = std::thread([this, &stop] {
    if (!config_.batch) warnings_ = apply_realtime_settings(config_.realtime);
    loop_->run(stop);
    loop_done_.store(true, std::memory_order_release);
  });
}

const LoopResult& ControlApp::wait() {
  if (!waited_) {
    waited_ = true;
    if (rt_.joinable()) rt_.join();
    if (server_) server_->stop();
    publisher_.finish();
    publisher_.publish_final(loop_->result().fault);
  }
  return loop_->result();
}

}  // namespace rrr
