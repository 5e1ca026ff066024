#include "lcm_bridge/control_app.hpp"

namespace rrr {
namespace {

LoopChannels channels_for(bool telemetry, bool commands, SpscRing<TickSample>& samples, SpscRing<LoopEvent>& events,
                          SpscRing<LoopCommand>& cmds, std::atomic<std::int64_t>& estop, std::atomic<bool>& closed,
                          SpscRing<ParameterSample>* parameters, bool planner,
                          SpscRing<planner::MeasuredState>& states, SpscRing<planner::PlanMessage>& plans) {
  LoopChannels c;
  if (planner) {
    c.planner_states = &states;
    c.plans = &plans;
  }
  if (telemetry) c.telemetry = &samples;
  c.parameters = parameters;
  c.events = &events;
  c.commands_closed = &closed;
  if (commands) {
    c.commands = &cmds;
    c.emergency_stop = &estop;
  }
  return c;
}

}  // namespace

ControlApp::ControlApp(const LoopConfig& config, lcm::LCM* lcm, TraceWriter* trace, std::size_t telemetry_capacity)
    : config_(config),
      samples_(telemetry_capacity),
      events_(1 << 12),
      parameters_(1 << 10),
      commands_(64),
      planner_states_(4),
      plans_(4),
      // Built before the loop: a setting the planner refuses stops start-up here.
      planner_(config_.planner.enabled ? std::make_unique<PlannerWorker>(config_, planner_states_, plans_, lcm) : nullptr),
      trace_(trace),
      loop_(std::make_unique<ControlLoop>(
          config_, channels_for(trace || lcm, lcm != nullptr, samples_, events_, commands_, emergency_stop_,
                                commands_closed_, lcm ? &parameters_ : nullptr, config_.planner.enabled,
                                planner_states_, plans_),
          connect_arm())),
      publisher_(lcm, config_, samples_, events_, counters_, trace) {
  // theta^'s telemetry, with what does not change in a run: the names, theta^(0), Gamma and the plant's truth.
  if (lcm && loop_->result().adaptation.active) publisher_.publish_parameters_from(parameters_, loop_->result().adaptation);
  if (lcm) {
    server_ = std::make_unique<CommandServer>(*lcm, config_, commands_, emergency_stop_, commands_closed_, counters_,
                                              publisher_, *loop_, planner_.get());
  }
}

std::unique_ptr<hardware::ArmInterface> ControlApp::connect_arm() {
  if (config_.arm.kind != LoopConfig::Arm::kLcm) return nullptr;
  if (config_.lcm.url.empty()) throw std::invalid_argument("arm.kind: \"lcm\" needs an LCM URL (--lcm-url or LCM_DEFAULT_URL)");
  auto arm = std::make_unique<LcmArm>(config_, config_.lcm.url);
  arm->connect();
  // The loop starts where the robot is (its trajectory too).
  config_.initial.q = arm->first_state().q;
  config_.initial.qd = arm->first_state().qd;
  lcm_arm_ = arm.get();
  return arm;
}

ControlApp::~ControlApp() {
  if (rt_.joinable()) wait();
}

void ControlApp::start(const std::atomic<bool>& stop, std::function<void(const std::string&)> warn,
                       std::function<void(bool)> around_run) {
  publisher_.start();
  if (server_) server_->start();
  if (planner_) planner_->start();
  rt_ = std::thread([this, &stop, warn = std::move(warn), around_run = std::move(around_run)] {
    if (!config_.offline) grant_ = apply_realtime_settings(config_.realtime, warn);
    if (around_run) around_run(true);
    loop_->run(stop);
    if (around_run) around_run(false);
    loop_done_.store(true, std::memory_order_release);
  });
}

const LoopResult& ControlApp::wait() {
  if (!waited_) {
    waited_ = true;
    if (rt_.joinable()) rt_.join();
    if (lcm_arm_) link_ = lcm_arm_->finish();
    if (planner_) planner_->stop();
    if (server_) server_->stop();
    // Commands queued before the loop closed its inbox but never applied.
    LoopCommand cmd;
    while (commands_.try_pop(cmd)) {
      counters_.not_applied.fetch_add(1);
      publisher_.publish_status(cmd.seq, false,
                                std::string("not applied: the loop stopped (") + stop_reason_name(loop_->result().reason) +
                                    ") before applying it",
                                std::nullopt, false,
                                cmd.kind == LoopCommand::kPlannerGoal ? config_.lcm.planner_goal_channel
                                                                      : config_.lcm.command_channel);
    }
    publisher_.finish();
    publisher_.publish_final(loop_->result());
  }
  return loop_->result();
}

}  // namespace rrr
