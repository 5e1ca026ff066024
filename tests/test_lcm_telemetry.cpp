// In-process LCM (memq://): every published sample arrives in order; a full
// ring drops and counts without blocking the loop; commands change the
// motion, bad ones are answered with a reason, an emergency stop stops; the
// adaptive law's theta^ arrives every 10 ms, the last one the summary's.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "lcm_bridge/control_app.hpp"
#include "rrr_msgs/command_t.hpp"
#include "rrr_msgs/status_t.hpp"
#include "rrr_msgs/arm_state_batch_t.hpp"
#include "rrr_msgs/loop_timing_t.hpp"
#include "rrr_msgs/parameter_estimate_t.hpp"
#include "loop/summary.hpp"
#include "loop_fixtures.hpp"

using namespace rrr;

namespace {

// Collects what the app publishes; handled on the command server's thread,
// which is the only one that calls handle() on the memq instance.
struct Collector {
  std::mutex m;
  std::vector<rrr_msgs::arm_state_t> states;
  std::vector<rrr_msgs::status_t> statuses;
  std::vector<rrr_msgs::parameter_estimate_t> parameters;
  // Arrival order of parameter ('p', 'P' for the run_ended one) and status ('s', 'S' once STOPPED or later) messages.
  std::string order;
  void on_state(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::arm_state_t* s) {
    std::lock_guard<std::mutex> g(m);
    states.push_back(*s);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::status_t* s) {
    std::lock_guard<std::mutex> g(m);
    statuses.push_back(*s);
    order += s->mode >= rrr_msgs::status_t::STOPPED ? 'S' : 's';
  }
  void on_parameters(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::parameter_estimate_t* p) {
    std::lock_guard<std::mutex> g(m);
    parameters.push_back(*p);
    order += p->run_ended ? 'P' : 'p';
  }
};

// Runs the app on memq with `c` and collects what arrives on the parameter
// channel into `col`; `r`: the run's result.
void run_collecting_parameters(const LoopConfig& c, Collector& col, LoopResult& r) {
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  lcm.subscribe("RRR_PARAMETERS", &Collector::on_parameters, &col);
  lcm.subscribe("RRR_STATUS", &Collector::on_status, &col);
  std::atomic<bool> stop{false};
  ControlApp app(c, &lcm, nullptr);
  app.start(stop);
  r = app.wait();
  while (lcm.handleTimeout(50) > 0) {  // the last messages, after the server thread stopped
  }
}

LoopConfig realtime_config(double duration) {
  LoopConfig c = test::default_config();
  c.offline = false;
  c.duration_s = duration;
  return c;
}

rrr_msgs::command_t command(std::int64_t seq, std::int8_t kind, std::vector<std::vector<double>> q = {},
                            std::vector<double> d = {}) {
  rrr_msgs::command_t c;
  c.utime = 0;
  c.seq = seq;
  c.kind = kind;
  c.num_waypoints = static_cast<std::int32_t>(q.size());
  c.num_joints = 3;
  c.q = std::move(q);
  c.duration = std::move(d);
  return c;
}

}  // namespace

TEST_CASE("every published sample arrives, in order, over memq", "[lcm][telemetry]") {
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  Collector col;
  lcm.subscribe("RRR_STATE", &Collector::on_state, &col);
  const LoopConfig c = realtime_config(1.0);
  std::atomic<bool> stop{false};
  ControlApp app(c, &lcm, nullptr);
  app.start(stop);
  const LoopResult& r = app.wait();
  // Let the last messages be dispatched: the server thread has stopped, so handle here.
  while (lcm.handleTimeout(50) > 0) {
  }
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.telemetry_dropped == 0);
  REQUIRE(static_cast<std::int64_t>(col.states.size()) == r.ticks);
  for (std::size_t k = 0; k < col.states.size(); ++k) {
    CHECK(col.states[k].tick == static_cast<std::int64_t>(k));
    if (k) CHECK(col.states[k].utime > col.states[k - 1].utime);
  }
}

TEST_CASE("a full ring drops and counts samples without blocking the loop", "[lcm][telemetry]") {
  // A stalled consumer: a ring of 4 samples that nobody drains.
  LoopConfig c = realtime_config(0.5);
  SpscRing<TickSample> ring(4);
  ControlLoop loop(c, &ring);
  std::atomic<bool> stop{false};
  const auto t0 = std::chrono::steady_clock::now();
  loop.run(stop);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const LoopResult& r = loop.result();
  CHECK(r.reason == StopReason::kCompleted);
  CHECK(r.ticks == 500);
  CHECK(r.telemetry_dropped == 500 - 4);
  CHECK(wall < 5.0);  // never waited for the consumer (a blocking ring would hang here)
}

TEST_CASE("a full parameter ring drops and counts theta^ samples in real time, and keeps a slot for the final one",
          "[lcm][telemetry][adaptive]") {
  // A stalled consumer: a ring of 4 samples that nobody drains, 0.1 s of the
  // adaptive payload run in real time: theta^ at ticks 0, 10, ..., 90 and the final.
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.offline = false;
  c.duration_s = 0.1;
  SpscRing<ParameterSample> ring(4);
  LoopChannels ch;
  ch.parameters = &ring;
  ControlLoop loop(c, ch);
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult& r = loop.result();
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(r.ticks == 100);
  // Three periodic samples fit (ticks 0, 10, 20), the fourth slot is the
  // final one's: 10 periodic - 3 = 7 dropped and counted.
  CHECK(r.parameters_dropped == 7);
  REQUIRE(ring.size() == 4);
  ParameterSample p;
  std::vector<std::int64_t> ticks;
  bool last_is_final = false;
  while (ring.try_pop(p)) {
    ticks.push_back(p.tick);
    last_is_final = p.run_ended;
  }
  CHECK(ticks == std::vector<std::int64_t>{0, 10, 20, 99});
  CHECK(last_is_final);
  for (int k = 0; k < p.count; ++k) CHECK(p.theta_hat[k] == r.adaptation.final[k]);
}

TEST_CASE("the final theta^ sample names the last tick whose law ran: the fault's tick, or -1 when none ran",
          "[lcm][telemetry][adaptive]") {
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.duration_s = 0.1;
  const auto final_sample = [](const LoopConfig& cfg, bool stop_at_once, LoopResult& r) {
    SpscRing<ParameterSample> ring(1 << 10);
    LoopChannels ch;
    ch.parameters = &ring;
    ControlLoop loop(cfg, ch);
    std::atomic<bool> stop{stop_at_once};
    loop.run(stop);
    r = loop.result();
    ParameterSample p, last;
    while (ring.try_pop(p)) last = p;
    return last;
  };
  LoopResult r;
  // A NaN torque at tick 25: the law ran at tick 25 (its update is in theta^), then the fault.
  LoopConfig nan = c;
  nan.faults.nan_torque_tick = 25;
  const ParameterSample at_fault = final_sample(nan, false, r);
  REQUIRE(r.reason == StopReason::kFault);
  CHECK(at_fault.run_ended);
  CHECK(at_fault.tick == 25);
  CHECK(at_fault.t == Approx(0.025).margin(1e-12));
  // Stopped before tick 0: theta^ is the start, tick -1 at t = 0.
  const ParameterSample none = final_sample(c, true, r);
  REQUIRE(r.ticks == 0);
  CHECK(none.run_ended);
  CHECK(none.tick == -1);
  CHECK(none.t == 0.0);
  for (int k = 0; k < none.count; ++k) CHECK(none.theta_hat[k] == r.adaptation.initial[k]);
}

TEST_CASE("commands over LCM: applied, rejected with reasons, emergency stop", "[lcm][command]") {
  lcm::LCM lcm("memq://");
  Collector col;
  lcm.subscribe("RRR_STATE", &Collector::on_state, &col);
  lcm.subscribe("RRR_STATUS", &Collector::on_status, &col);
  const LoopConfig c = realtime_config(5.0);
  std::atomic<bool> stop{false};
  ControlApp app(c, &lcm, nullptr);
  app.start(stop);
  auto wait_ticks = [&](std::int64_t n) {
    while (app.ticks_done() < n && !app.done()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  wait_ticks(300);
  // 1. a valid trajectory: q goes to (-0.4, 0.6, -1) within 0.5 s
  auto traj = command(1, rrr_msgs::command_t::TRAJECTORY, {{-0.4, 0.6, -1.0}}, {0.5});
  lcm.publish("RRR_COMMAND", &traj);
  // 2. invalid ones
  auto nan_goal = command(2, rrr_msgs::command_t::TRAJECTORY, {{std::nan(""), 0, 0}}, {1.0});
  auto out_of_limits = command(3, rrr_msgs::command_t::TRAJECTORY, {{0, 9.0, 0}}, {1.0});
  auto zero_duration = command(4, rrr_msgs::command_t::TRAJECTORY, {{0, 0, 0}}, {0.0});
  auto unknown = command(5, 17);
  lcm.publish("RRR_COMMAND", &nan_goal);
  lcm.publish("RRR_COMMAND", &out_of_limits);
  lcm.publish("RRR_COMMAND", &zero_duration);
  lcm.publish("RRR_COMMAND", &unknown);
  const std::uint8_t garbage[7] = {1, 2, 3, 4, 5, 6, 7};
  lcm.publish("RRR_COMMAND", garbage, sizeof garbage);
  wait_ticks(1200);
  // 3. emergency stop
  auto estop = command(6, rrr_msgs::command_t::EMERGENCY_STOP);
  lcm.publish("RRR_COMMAND", &estop);
  const LoopResult& r = app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }

  CHECK(r.reason == StopReason::kEmergencyStop);
  CHECK(r.ticks < 2000);  // stopped long before the 5 s
  CHECK(r.final_torque.isZero());
  CHECK(r.fault == "emergency stop (command seq 6)");
  CHECK(app.counters().accepted == 2);
  CHECK(app.counters().rejected == 4);
  CHECK(app.counters().malformed == 1);
  CHECK(r.commands_applied == 1);

  std::lock_guard<std::mutex> g(col.m);
  // The trajectory took effect: by the end the arm is near the commanded goal.
  REQUIRE_FALSE(col.states.empty());
  const auto& last = col.states.back();
  CHECK(std::abs(last.q_des[0] - (-0.4)) < 1e-9);
  CHECK(std::abs(last.q[1] - 0.6) < 1e-3);
  auto answer = [&](std::int64_t seq) -> const rrr_msgs::status_t* {
    for (const auto& s : col.statuses)
      if (s.command_seq == seq) return &s;
    return nullptr;
  };
  for (const auto& [seq, why] : std::vector<std::pair<int, std::string>>{
           {2, "is not finite"}, {3, "outside the joint limits"}, {4, "duration must be finite"}, {5, "unknown command kind 17"}}) {
    const auto* s = answer(seq);
    REQUIRE(s != nullptr);
    CHECK_FALSE(s->command_accepted);
    CHECK(s->reason.find(why) != std::string::npos);
  }
  REQUIRE(answer(1) != nullptr);
  CHECK(answer(1)->command_accepted);
  // The trajectory is answered twice: on acceptance, with the last tick the
  // loop had finished before it was queued; once applied (command_applied),
  // at the tick that applied it, where the new trajectory starts from the
  // measured q (ideal sensors: q_des = q exactly there, and not the tick
  // before, still on the old trajectory). The other commands once each.
  std::vector<const rrr_msgs::status_t*> accepted, applied;
  for (const auto& st : col.statuses) {
    if (st.command_seq != 1) {
      if (st.command_seq >= 2) CHECK_FALSE(st.command_applied);
      continue;
    }
    (st.command_applied ? applied : accepted).push_back(&st);
  }
  REQUIRE(accepted.size() == 1);
  REQUIRE(applied.size() == 1);
  CHECK(accepted[0]->command_accepted);
  CHECK(applied[0]->command_accepted);
  const std::int64_t applied_at = applied[0]->tick;
  CHECK(accepted[0]->tick < applied_at);
  auto state_at = [&](std::int64_t tick) -> const rrr_msgs::arm_state_t* {
    for (const auto& st : col.states)
      if (st.tick == tick) return &st;
    return nullptr;
  };
  const auto* at = state_at(applied_at);
  const auto* before = state_at(applied_at - 1);
  REQUIRE(at != nullptr);
  REQUIRE(before != nullptr);
  CHECK(at->q_des == at->q);
  CHECK(before->q_des != before->q);
  REQUIRE(answer(6) != nullptr);
  CHECK(answer(6)->command_accepted);
  CHECK(static_cast<int>(col.statuses.back().mode) == int{rrr_msgs::status_t::EMERGENCY_STOPPED});
  CHECK(col.statuses.back().fault == "emergency stop (command seq 6)");
  // (The loop's timing under commands is measured by the load test and the
  // benchmarks, not asserted here: a shared machine is too noisy for that.)
}

TEST_CASE("commands that come after the loop stopped are answered as not applied, with the reason",
          "[lcm][command]") {
  lcm::LCM lcm("memq://");
  Collector col;
  lcm.subscribe("RRR_STATUS", &Collector::on_status, &col);
  const LoopConfig c = realtime_config(5.0);
  std::atomic<bool> stop{false};
  ControlApp app(c, &lcm, nullptr);
  app.start(stop);
  while (app.ticks_done() < 100) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  auto stop_cmd = command(1, rrr_msgs::command_t::STOP);
  lcm.publish("RRR_COMMAND", &stop_cmd);
  while (!app.done()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  // The loop has ended; the command server still listens until wait().
  auto late_hold = command(2, rrr_msgs::command_t::HOLD);
  auto late_traj = command(3, rrr_msgs::command_t::TRAJECTORY, {{0.1, 0.1, 0.1}}, {1.0});
  lcm.publish("RRR_COMMAND", &late_hold);
  lcm.publish("RRR_COMMAND", &late_traj);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const LoopResult& r = app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }
  CHECK(r.reason == StopReason::kStopCommand);
  CHECK(r.safe_stop);
  CHECK(app.counters().not_applied.load() == 2);
  std::lock_guard<std::mutex> g(col.m);
  for (std::int64_t seq : {2, 3}) {
    INFO("command " << seq);
    const rrr_msgs::status_t* answer = nullptr;
    for (const auto& s : col.statuses)
      if (s.command_seq == seq) answer = &s;
    REQUIRE(answer != nullptr);
    CHECK_FALSE(answer->command_accepted);
    CHECK(answer->reason.find("not applied") != std::string::npos);
  }
  CHECK(col.statuses.back().commands_not_applied == 2);
}

TEST_CASE("batched telemetry: every tick arrives, and a final partial batch gets its timing message",
          "[lcm][telemetry]") {
  lcm::LCM lcm("memq://");
  std::mutex m;
  std::vector<std::int64_t> ticks;
  long batches = 0, timings = 0;
  std::int64_t last_timing_tick = -1;
  struct Sink {
    std::mutex* m;
    std::vector<std::int64_t>* ticks;
    long *batches, *timings;
    std::int64_t* last_timing_tick;
    void on_batch(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::arm_state_batch_t* b) {
      std::lock_guard<std::mutex> g(*m);
      ++*batches;
      for (const auto& s : b->samples) ticks->push_back(s.tick);
    }
    void on_timing(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::loop_timing_t* t) {
      std::lock_guard<std::mutex> g(*m);
      ++*timings;
      *last_timing_tick = t->tick;
    }
  } sink{&m, &ticks, &batches, &timings, &last_timing_tick};
  lcm.subscribe("RRR_STATE_BATCH", &Sink::on_batch, &sink);
  lcm.subscribe("RRR_TIMING", &Sink::on_timing, &sink);
  LoopConfig c = test::default_config();  // offline
  c.duration_s = 0.1;                     // 100 ticks in batches of 7: 14 full, one of 2
  c.lcm.batch_size = 7;
  c.lcm.max_messages_per_s = 1e6;
  std::atomic<bool> stop{false};
  ControlApp app(c, &lcm, nullptr);
  app.start(stop);
  const LoopResult& r = app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }
  std::lock_guard<std::mutex> g(m);
  REQUIRE(r.ticks == 100);
  CHECK(batches == 15);
  CHECK(timings == 15);
  CHECK(last_timing_tick == 99);
  REQUIRE(ticks.size() == 100);
  for (std::size_t k = 0; k < ticks.size(); ++k) CHECK(ticks[k] == static_cast<std::int64_t>(k));
}

TEST_CASE("loop events lost to a full event ring are counted and reported", "[lcm][telemetry]") {
  // Nobody drains a 2-slot event ring; the demo changes mode at the end of
  // its trajectory, and an applied command adds more, so events overflow.
  LoopConfig c = test::default_config();
  c.duration_s = 9.0;  // past the demo's end (8.5 s): RUNNING -> HOLDING
  SpscRing<LoopEvent> events(2);
  LoopChannels ch;
  ch.events = &events;
  ControlLoop loop(c, ch);
  std::atomic<bool> stop{false};
  loop.run(stop);
  // Emitted: RUNNING at start, HOLDING at 8.5 s, the run's end: 3 into 2 slots.
  CHECK(events.size() == 2);
  CHECK(loop.result().events_dropped == 1);
  const nlohmann::json s = summary_json(c, loop.result());
  CHECK(s["events_dropped"] == 1);
}

TEST_CASE("every state message carries the arm's frame origins at its q_true, batched or not", "[lcm][telemetry]") {
  // What the viewers draw: the message's frame_origins equal the model's
  // frame_origins at the message's own q_true (an independent copy of the
  // plant model here), the last one is the message's tool position, and the
  // first sample (the PUMA at rest at q = 0) is the DH table's geometry typed
  // by hand (test_tick_derivation.cpp derives it): base, o1 = 0,
  // o2 = (0, 0.2435, 0), o3 = (0.4318, 0.1501, 0), o4..o6 = tool = (0.4115, 0.1501, 0.4331).
  const std::vector<std::array<double, 3>> zero_pose = {{0, 0, 0},      {0, 0, 0},
                                                        {0, 0.2435, 0}, {0.4318, 0.1501, 0},
                                                        {0.4115, 0.1501, 0.4331}, {0.4115, 0.1501, 0.4331},
                                                        {0.4115, 0.1501, 0.4331}, {0.4115, 0.1501, 0.4331}};
  for (long batch : {1L, 5L}) {
    INFO("batch_size " << batch);
    lcm::LCM lcm("memq://");
    std::mutex m;
    std::vector<rrr_msgs::arm_state_t> states;
    struct Sink {
      std::mutex* m;
      std::vector<rrr_msgs::arm_state_t>* states;
      void on_state(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::arm_state_t* s) {
        std::lock_guard<std::mutex> g(*m);
        states->push_back(*s);
      }
      void on_batch(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::arm_state_batch_t* b) {
        std::lock_guard<std::mutex> g(*m);
        states->insert(states->end(), b->samples.begin(), b->samples.end());
      }
    } sink{&m, &states};
    lcm.subscribe("RRR_STATE", &Sink::on_state, &sink);
    lcm.subscribe("RRR_STATE_BATCH", &Sink::on_batch, &sink);
    LoopConfig c = test::puma_config();  // offline
    c.duration_s = 0.6;                  // the first waypoint's motion: every joint moves
    c.lcm.batch_size = batch;
    c.lcm.max_messages_per_s = 1e6;
    std::atomic<bool> stop{false};
    ControlApp app(c, &lcm, nullptr);
    app.start(stop);
    const LoopResult& r = app.wait();
    while (lcm.handleTimeout(50) > 0) {
    }
    std::lock_guard<std::mutex> g(m);
    REQUIRE(static_cast<std::int64_t>(states.size()) == r.ticks);
    const auto model = c.plant_model()->clone();
    double worst_model = 0.0, worst_tip = 0.0, worst_des = 0.0;
    for (const auto& s : states) {
      REQUIRE(s.num_frames == 8);
      REQUIRE(s.frame_origins.size() == 8u);
      CHECK(s.num_frames_measured == 0);  // ideal sensors: q is q_true
      JointVector q(6), q_des(6);
      for (int i = 0; i < 6; ++i) q[i] = s.q_true[i], q_des[i] = s.q_des[i];
      const FrameOrigins f = model->frame_origins(q);
      for (int k = 0; k < 8; ++k)
        for (int j = 0; j < 3; ++j) worst_model = std::max(worst_model, std::abs(s.frame_origins[k][j] - f.p[k][j]));
      const Eigen::Vector3d des = model->tip_pose(q_des).position;
      for (int j = 0; j < 3; ++j) {
        worst_tip = std::max(worst_tip, std::abs(s.frame_origins[7][j] - s.tip_position[j]));
        worst_des = std::max(worst_des, std::abs(s.tip_position_des[j] - des[j]));
      }
    }
    CHECK(worst_model == 0.0);  // the same computation on the same q_true
    CHECK(worst_tip < 1e-15);
    CHECK(worst_des == 0.0);
    double worst_typed = 0.0;
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 3; ++j) worst_typed = std::max(worst_typed, std::abs(states[0].frame_origins[k][j] - zero_pose[k][j]));
    CHECK(worst_typed < 1e-12);
    // The arm moved: the last sample's frames are not the zero pose's.
    CHECK(std::abs(states.back().frame_origins[7][0] - zero_pose[7][0]) > 1e-3);
  }
}

TEST_CASE("the adaptive law's theta^ arrives every 10 ms with its names, gains and the plant's truth, the last one "
          "the summary's final estimate",
          "[lcm][telemetry][adaptive]") {
  // puma560_adaptive_payload.json: the plant's link 6 carries 4 kg that the
  // controller's model lacks; only link 6's ten parameters adapt.
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.duration_s = 1.0;  // offline (shipped_config's mode): nothing is dropped
  Collector col;
  LoopResult r;
  run_collecting_parameters(c, col, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(r.ticks == 1000);
  // Ticks 0, 10, ..., 990 at 1 kHz, then one after the last tick, 999.
  REQUIRE(col.parameters.size() == 101);
  for (std::size_t i = 0; i < 100; ++i) {
    CHECK(col.parameters[i].tick == static_cast<std::int64_t>(10 * i));
    CHECK(col.parameters[i].t == Approx(0.01 * static_cast<double>(i)).margin(1e-12));
    CHECK_FALSE(col.parameters[i].run_ended);
  }
  const rrr_msgs::parameter_estimate_t& last = col.parameters.back();
  CHECK(last.tick == 999);
  CHECK(last.run_ended);
  // The final estimate comes before the status that says the run ended, and once.
  INFO(col.order);
  CHECK(col.order.find('P') != std::string::npos);
  CHECK(col.order.find('P') < col.order.find('S'));
  CHECK(std::count(col.order.begin(), col.order.end(), 'P') == 1);
  // The PUMA's chain: 10 rigid-body parameters per link, then G^2 Jm and B per joint.
  REQUIRE(last.num_parameters == 72);
  CHECK(last.names[50] == "m_6 [kg]");
  CHECK(last.names[59] == "Izz_6 [kg m^2]");
  CHECK(last.names[71] == "B_6 [N m s/rad]");
  // The final estimate is the summary's, bit for bit, and so are the projection counts.
  for (int k = 0; k < 72; ++k) CHECK(last.theta_hat[static_cast<std::size_t>(k)] == r.adaptation.final[k]);
  CHECK(last.projection_ticks == r.adaptation.projection_ticks);
  CHECK(last.projected_constraints == r.adaptation.projected_constraints);
  CHECK(last.projection_ticks > 0);
  // Gamma as the file names it; the others 0 (not adapted).
  CHECK(last.gamma[50] == 5000.0);
  CHECK(last.gamma[59] == 0.5);
  CHECK(last.gamma[0] == 0.0);
  // The truth: Armstrong's link 6 (0.09 kg) with the 4 kg payload; the estimate starts at 0.09 kg.
  CHECK(last.truth_note.empty());
  CHECK(last.theta_true[50] == Approx(4.09).margin(1e-12));
  CHECK(last.theta_start[50] == Approx(0.09).margin(1e-12));
  // The estimate moves towards it as the messages go: measured m^_6 4.05 kg at 0.5 s, 4.14 kg at 1 s.
  CHECK(std::abs(col.parameters[50].theta_hat[50] - 4.09) < 0.2);
  CHECK(std::abs(col.parameters[0].theta_hat[50] - 0.09) < 0.05);  // after tick 0: one step of 1 ms
  // Projection counts never decrease.
  for (std::size_t i = 1; i < col.parameters.size(); ++i) {
    CHECK(col.parameters[i].projection_ticks >= col.parameters[i - 1].projection_ticks);
  }
}

TEST_CASE("in real time too the final theta^ comes once, before the status that says the run ended",
          "[lcm][telemetry][adaptive]") {
  // Offline, the publisher's pacing leaves it far behind the loop; in real
  // time it drains as the loop goes, and the end is a race the publisher
  // must order: the final sample, then the run's end.
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.offline = false;
  c.duration_s = 0.3;
  Collector col;
  LoopResult r;
  run_collecting_parameters(c, col, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  INFO(col.order);
  CHECK(r.parameters_dropped == 0);
  CHECK(col.parameters.size() == 31);
  CHECK(std::count(col.order.begin(), col.order.end(), 'P') == 1);
  CHECK(col.order.find('P') < col.order.find('S'));
}

TEST_CASE("theta^'s truth is NaN, with the reason, where the plant is outside the controller's parameter set",
          "[lcm][telemetry][adaptive]") {
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.duration_s = 0.05;
  c.plant_options.friction = puma560_friction(FrictionModel::kSmooth).resized(6);  // in the plant only
  Collector col;
  LoopResult r;
  run_collecting_parameters(c, col, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(col.parameters.size() == 6);  // ticks 0, 10, 20, 30, 40, and 49 at the end
  for (const auto& p : col.parameters) {
    CHECK(p.truth_note == "plant friction is not in the plant's model parameters");
    for (double v : p.theta_true) CHECK(std::isnan(v));
  }
}

TEST_CASE("no parameter messages for a law without an estimate", "[lcm][telemetry]") {
  LoopConfig c = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  c.controller = ControllerType::kComputedTorque;
  c.duration_s = 0.05;
  Collector col;
  LoopResult r;
  run_collecting_parameters(c, col, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.ticks == 50);
  CHECK(col.parameters.empty());
}
