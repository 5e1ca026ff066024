// No heap allocation inside the loop after start-up: malloc, posix_memalign,
// aligned_alloc and every operator new are replaced by counting versions
// (tools/common/alloc_counter.hpp). The real-time case runs the whole app over
// memq:// (publisher, command server and event channels live, commands sent
// during the run) and counts on the loop thread only.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <new>
#include <thread>

#include "alloc_counter.hpp"
#include "lcm_bridge/control_app.hpp"
#include "loop_fixtures.hpp"
#include "planner_stub.hpp"
#include "rrr_msgs/command_t.hpp"

using namespace rrr;

TEST_CASE("the counter sees every allocation function (the test can fail)", "[alloc]") {
  void* p = nullptr;
  void* a = nullptr;
  void* b = nullptr;
  int* q = nullptr;
  struct alignas(64) Wide {
    double x[8];
  };
  Wide* w = nullptr;
  long n = 0;
  {
    test::AllocationScope scope;
    p = std::malloc(16);
    q = new int(3);
    REQUIRE(posix_memalign(&a, 64, 128) == 0);
    b = aligned_alloc(64, 128);
    w = new Wide;  // aligned operator new
    n = scope.count();
  }
  std::free(p);
  std::free(a);
  std::free(b);
  delete q;
  delete w;
  CHECK(n == 5);
  // Thread-only arming counts this thread and not another.
  std::atomic<int> go{0};
  std::thread other([&go] {
    while (go.load() == 0) std::this_thread::yield();
    std::free(std::malloc(8));  // not counted
    go.store(2);
  });
  test::g_allocations = 0;
  test::arm_this_thread(true);
  void* mine = std::malloc(8);  // counted
  go.store(1);
  while (go.load() != 2) std::this_thread::yield();
  test::arm_this_thread(false);
  other.join();
  std::free(mine);
  CHECK(test::g_allocations.load() == 1);
}

namespace {
// Quantized, noisy encoders with a filtered difference for qd, and a tick of delay.
void with_real_sensors_and_delay(LoopConfig& c) {
  c.sensing.counts_per_rev = 4096;
  c.sensing.noise_std = 1e-5;
  c.sensing.velocity = VelocitySource::kBackwardDifference;
  c.sensing.velocity_cutoff_hz = 200;
  c.torque_delay_ticks = 1;
}

// Heap allocations made while the loop runs all its ticks (start-up is done).
long allocations_of_run(ControlLoop& loop) {
  std::atomic<bool> stop{false};
  test::AllocationScope scope;
  loop.run(stop);
  return scope.count();
}
}  // namespace

TEMPLATE_TEST_CASE_SIG("no heap allocation per tick offline, every integrator, both robots, every law", "[alloc]",
                       ((int M), M), 0, 1, 2) {
  const bool puma = GENERATE(false, true);
  const ControllerType law =
      GENERATE(ControllerType::kComputedTorque, ControllerType::kPdGravity, ControllerType::kSlidingMode,
               ControllerType::kAdaptive);
  LoopConfig c = puma ? test::puma_config() : test::default_config();
  c.integrator.method = static_cast<IntegratorMethod>(M);
  c.controller = law;
  if (law == ControllerType::kSlidingMode) {
    // k and phi have no default: the tested gains (test_sliding_mode_loop, the shipped configs' comments).
    c.sliding_mode.lambda = JointVector::Constant(c.dof(), 20.0);
    if (puma) {
      c.sliding_mode.k.resize(6);
      c.sliding_mode.k << 12.0, 15.0, 6.0, 1.0, 3.0, 0.5;  // N m
      c.sliding_mode.phi = c.sliding_mode.k.cwiseProduct(
          c.controller_arm_model()->mass_matrix(c.initial.q).inverse().diagonal()) * (c.period_s() / 0.5);  // rad/s
    } else {
      c.sliding_mode.k = Vector3(1.5, 0.5, 0.1);        // N m
      c.sliding_mode.phi = Vector3(0.033, 0.05, 0.04);  // rad/s
    }
  }
  if (law == ControllerType::kAdaptive) {
    // K_D = 20 M^_ii at the start (a 20 1/s bandwidth in s), Gamma_k = 100 theta_k(0)^2 (test_adaptive_loop).
    c.adaptive.lambda = JointVector::Constant(c.dof(), 20.0);
    c.adaptive.damping = 20.0 * c.controller_arm_model()->mass_matrix(c.initial.q).diagonal();
    c.adaptive.gamma_relative = 100.0;
  }
  if (puma && law != ControllerType::kSlidingMode) {
    // The PUMA's runs carry the friction feed-forward (its sourced table, at
    // the measured velocity), the RRR's do not. Not under sliding mode, whose
    // chattering check below is the law's alone: the feed-forward on this
    // frictionless plant adds its own 2 c steps at each reversal of qd.
    LoopConfig::FrictionCompensationSettings fc;
    fc.model = puma560_friction(FrictionModel::kSmooth).resized(6);
    fc.velocity = CompensationVelocity::kMeasured;
    c.friction_compensation = fc;
  }
  // The momentum observer on every run, fed forward on the PUMA's (but
  // under the adaptive law, which refuses the feed-forward).
  c.observer_gain = JointVector::Constant(c.dof(), 200.0);
  c.disturbance_feedforward = puma && law != ControllerType::kAdaptive;
  c.duration_s = 3.0;
  SpscRing<TickSample> ring(1 << 13);  // larger than the run: offline mode never waits
  ControlLoop loop(c, &ring);
  std::atomic<bool> stop{false};
  // Start-up is done: everything from here to the end of the ticks must not allocate.
  // (The fault text is built after the loop; with no fault it is empty, no allocation.)
  long n = 0;
  {
    test::AllocationScope scope;
    loop.run(stop);
    n = scope.count();
  }
  INFO(c.robot.name << ", " << integrator_method_name(c.integrator.method) << ", " << controller_type_name(law)
                    << (c.friction_compensation ? " + friction feed-forward" : "") << " + observer"
                    << (c.disturbance_feedforward ? " fed forward" : "") << ": "
                           << loop.result().ticks << " ticks");
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(n == 0);
  if (law == ControllerType::kSlidingMode) {
    // The tested gains do not chatter: the torque's total variation
    // sum_k sum_i |tau_i,k - tau_i,k-1|, N m, stays small.
    double tv = 0.0;
    TickSample t, prev;
    bool first = true;
    while (ring.try_pop(t)) {
      if (!first) {
        for (int i = 0; i < c.dof(); ++i) tv += std::abs(t.tau[i] - prev.tau[i]);
      }
      prev = t, first = false;
    }
    WARN(c.robot.name << ", " << integrator_method_name(c.integrator.method) << ", sliding mode: torque total variation "
                      << tv << " N m over " << c.duration_s << " s");
    // Measured: 3.23 N m (RRR), 52.7 N m (PUMA), every integrator; bound 2x.
    CHECK(tv < (puma ? 105.0 : 6.5));
  }
}

TEST_CASE("no heap allocation per tick where the adaptive law's pseudo-inertia projection acts (the shipped payload "
          "configuration)",
          "[alloc]") {
  // puma560_adaptive_payload.json: link 6's estimate is projected on most
  // ticks (an eigen-decomposition of its 4 x 4 pseudo-inertia), which the
  // gamma_relative runs above never reach.
  // With theta^'s telemetry: a ParameterSample every 10 ticks and one after the last.
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.duration_s = 3.0;
  SpscRing<TickSample> ring(1 << 13);
  SpscRing<ParameterSample> parameters(1 << 10);  // larger than the run: offline mode never waits
  LoopChannels channels;
  channels.telemetry = &ring;
  channels.parameters = &parameters;
  ControlLoop loop(c, channels);
  std::atomic<bool> stop{false};
  long n = 0;
  {
    test::AllocationScope scope;
    loop.run(stop);
    n = scope.count();
  }
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  INFO(loop.result().adaptation.projection_ticks << " projection ticks of " << loop.result().ticks);
  CHECK(loop.result().adaptation.projection_ticks > 1000);  // the path is exercised
  CHECK(parameters.size() == 301);                         // ticks 0, 10, ..., 2990 and the last, 2999
  CHECK(n == 0);
}

TEMPLATE_TEST_CASE_SIG("no heap allocation per tick with stick-slip friction, sensors, delay and flexible joints",
                       "[alloc]", ((int M), M), 0, 1, 2) {
  const bool puma = GENERATE(false, true);
  const bool flexible = GENERATE(false, true);
  LoopConfig c = puma ? test::puma_config() : test::default_config();
  c.integrator.method = static_cast<IntegratorMethod>(M);
  c.integrator.rk4_substeps = flexible ? 20 : 1;
  c.integrator.max_steps_per_tick = 20000;  // Adams on the stiff flexible PUMA needs thousands
  c.duration_s = 2.0;
  const int n = c.dof();
  // Friction large enough to stick at the holds: events inside ticks.
  c.plant_options.friction = puma ? puma560_friction(FrictionModel::kStickSlip) : JointFriction{};
  if (!puma) {
    c.plant_options.friction.model = FrictionModel::kStickSlip;
    c.plant_options.friction.viscous = JointVector::Constant(n, 0.05);
    c.plant_options.friction.coulomb_positive = c.plant_options.friction.coulomb_negative = JointVector::Constant(n, 0.2);
  }
  c.plant_options.flexible = flexible;
  if (flexible && puma) {
    c.plant_options.joints.stiffness.resize(6);
    c.plant_options.joints.stiffness << 1e5, 2e5, 1e5, 1e4, 1e4, 1e4;
    c.plant_options.joints.damping.resize(6);
    c.plant_options.joints.damping << 50, 100, 50, 2, 2, 2;
    c.plant_options.joints.motor_inertia = puma560_reflected_motor_inertia();
    c.motor_velocity_gain = c.plant_options.joints.damping;
  } else if (flexible) {
    c.plant_options.joints.stiffness = JointVector::Constant(n, 2e4);
    c.plant_options.joints.damping = JointVector::Constant(n, 2.0);
    c.plant_options.joints.motor_inertia = JointVector::Constant(n, 0.02);
    c.motor_velocity_gain = JointVector::Constant(n, 1.0);
  }
  with_real_sensors_and_delay(c);
  SpscRing<TickSample> ring(1 << 13);
  ControlLoop loop(c, &ring);
  const long allocations = allocations_of_run(loop);
  INFO(c.robot.name << (flexible ? " flexible, " : ", ") << integrator_method_name(c.integrator.method) << ": "
                           << loop.result().ticks << " ticks, " << loop.result().friction_events << " friction events, "
                           << loop.result().fault);
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(loop.result().friction_events > 0);
  CHECK(allocations == 0);
}

TEMPLATE_TEST_CASE_SIG("no heap allocation per tick for a 7-joint arm, every integrator, stick-slip friction and sensors",
                       "[alloc]", ((int M), M), 0, 1, 2) {
  // A 7-joint chain built in code (loop_fixtures.hpp): JointVector at its
  // largest, every integrator, stick-slip events inside ticks.
  const bool flexible = GENERATE(false, true);
  LoopConfig c = test::seven_joint_config();
  c.integrator.method = static_cast<IntegratorMethod>(M);
  c.integrator.rk4_substeps = flexible ? 20 : 1;
  c.integrator.max_steps_per_tick = 20000;
  c.duration_s = 3.0;
  const int n = c.dof();
  REQUIRE(n == 7);
  // Given explicitly (the arm has no sourced friction): large enough to stick at the holds.
  c.plant_options.friction.model = FrictionModel::kStickSlip;
  c.plant_options.friction.viscous = JointVector::Constant(n, 0.05);
  c.plant_options.friction.coulomb_positive = c.plant_options.friction.coulomb_negative = JointVector::Constant(n, 0.3);
  c.plant_options.flexible = flexible;
  if (flexible) {
    // No Jm in the description: B is given for the plant and the controller alike.
    c.plant_options.joints.stiffness = JointVector::Constant(n, 2e4);
    c.plant_options.joints.damping = JointVector::Constant(n, 2.0);
    c.plant_options.joints.motor_inertia = JointVector::Constant(n, 0.05);
    c.controller_motor_inertia = c.plant_options.joints.motor_inertia;
    c.motor_velocity_gain = JointVector::Constant(n, 1.0);
  }
  with_real_sensors_and_delay(c);
  SpscRing<TickSample> ring(1 << 13);
  ControlLoop loop(c, &ring);
  const long allocations = allocations_of_run(loop);
  INFO(c.robot.name << (flexible ? " flexible, " : ", ") << integrator_method_name(c.integrator.method) << ": "
                    << loop.result().ticks << " ticks, " << loop.result().friction_events << " friction events, "
                    << loop.result().fault);
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(loop.result().ticks == 3000);
  CHECK(loop.result().friction_events > 0);
  CHECK(allocations == 0);
}

namespace {

// ControlApp's around-run hook: counts the loop thread's allocations while
// the loop runs, into `during_run`.
std::function<void(bool)> count_loop_thread_allocations(long& during_run) {
  return [&during_run](bool before) {
    if (before) {
      test::g_allocations = 0;
      test::arm_this_thread(true);
    } else {
      test::arm_this_thread(false);
      during_run = test::g_allocations.load();
    }
  };
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("no heap allocation on the loop thread in real time, with memq telemetry and commands",
                       "[alloc][memq]", ((int M), M), 0, 1, 2) {
  LoopConfig c = test::default_config();
  c.offline = false;
  c.integrator.method = static_cast<IntegratorMethod>(M);
  c.duration_s = 1.5;
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  ControlApp app(c, &lcm, nullptr);
  std::atomic<bool> stop{false};
  long during_run = -1;
  app.start(stop, {}, count_loop_thread_allocations(during_run));
  // Commands during the run: a trajectory and a hold, through the command
  // thread, the ring and the loop (apply_command on the loop thread).
  while (app.ticks_done() < 300) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  rrr_msgs::command_t cmd{};
  cmd.seq = 1;
  cmd.kind = rrr_msgs::command_t::TRAJECTORY;
  cmd.num_waypoints = 2;
  cmd.num_joints = 3;
  cmd.q = {{0.3, -0.2, 0.5}, {-0.1, 0.4, 0.0}};
  cmd.duration = {0.3, 0.3};
  lcm.publish("RRR_COMMAND", &cmd);
  while (app.ticks_done() < 900) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  rrr_msgs::command_t hold{};
  hold.seq = 2;
  hold.kind = rrr_msgs::command_t::HOLD;
  lcm.publish("RRR_COMMAND", &hold);
  const LoopResult& r = app.wait();
  INFO(integrator_method_name(c.integrator.method) << ": " << r.ticks << " ticks, " << r.commands_applied
                                                   << " commands applied");
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.commands_applied == 2);
  CHECK(app.counters().published.load() == r.ticks);
  CHECK(during_run == 0);
}

TEST_CASE("no heap allocation on the loop thread in real time under the adaptive law, theta^ published over memq",
          "[alloc][memq]") {
  // The payload configuration in real time: the parameter ring's real-time
  // branch (a full ring drops and counts, never waits) runs every 10 ticks.
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.offline = false;
  c.duration_s = 1.0;
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  std::atomic<long> parameter_messages{0};
  struct Counter {
    std::atomic<long>* n;
    void on(const lcm::ReceiveBuffer*, const std::string&) { n->fetch_add(1); }
  } counter{&parameter_messages};
  lcm.subscribe("RRR_PARAMETERS", &Counter::on, &counter);
  ControlApp app(c, &lcm, nullptr);
  std::atomic<bool> stop{false};
  long during_run = -1;
  app.start(stop, {}, count_loop_thread_allocations(during_run));
  const LoopResult& r = app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }
  REQUIRE(r.reason == StopReason::kCompleted);
  INFO(r.ticks << " ticks, " << r.overruns << " overruns, " << r.parameters_dropped << " parameter samples dropped");
  CHECK(parameter_messages.load() + r.parameters_dropped == 101);  // every 10 ticks and the last: sent or counted
  CHECK(r.parameters_dropped == 0);  // a 1024-sample ring drained every 0.1 ms
  CHECK(during_run == 0);
}

TEST_CASE("no heap allocation on the loop thread while it hands states to a planner and follows its plans", "[alloc]") {
  // The planner protocol (states out, plans in, hand-over blends, refusals)
  // against the CasADi-free stand-in (planner_stub.hpp), offline so that
  // every state is answered; only the loop's thread is counted.
  LoopConfig c = loop_config_for(rrr_description());
  c.offline = true;
  c.progress = false;
  c.duration_s = 1.0;
  c.planner.enabled = true;
  c.planner.goal_q = Vector3(1.0, 0.5, 0.0);
  validate_loop_config(c);
  SpscRing<TickSample> ring(1 << 11);
  SpscRing<planner::MeasuredState> states(4);
  SpscRing<planner::PlanMessage> plans(4);
  SpscRing<LoopCommand> commands(8);
  LoopChannels channels;
  channels.telemetry = &ring;
  channels.planner_states = &states;
  channels.plans = &plans;
  channels.commands = &commands;
  ControlLoop loop(c, channels);
  test::PlannerStub stub(states, plans, 0.2, [](int i) {
    return i % 3 == 2 ? test::PlannerStub::Answer::kRefuse : test::PlannerStub::Answer::kPlan;
  });
  // A hold takes the arm and a planner goal gives it back, at tick 0 (the
  // loop's side of planner_goal_t: the follower reset, the goal handed on).
  LoopCommand hold, goal;
  hold.kind = LoopCommand::kHold;
  goal.kind = LoopCommand::kPlannerGoal;
  goal.num_waypoints = 1;
  goal.waypoints[0].q = Vector3(0.8, 0.4, 0.1);
  REQUIRE(commands.try_push(hold));
  REQUIRE(commands.try_push(goal));
  std::atomic<bool> stop{false};
  test::g_allocations = 0;
  test::arm_this_thread(true);
  loop.run(stop);
  test::arm_this_thread(false);
  const long n = test::g_allocations.load();
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(loop.result().planning.plans_followed == 14);  // 20 answers, every third refused
  CHECK(loop.result().planning.goals_applied == 1);
  CHECK(loop.result().planning.released_tick == 0);
  CHECK(n == 0);
}
