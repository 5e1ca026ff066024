// rrr_robot's node (lcm_bridge/robot_node.hpp) over memq:// in real time: the
// robot on its servo clock, a controller written here answering its states
// (on LCM's handle thread, like a libfranka callback), and a third party
// sending bad commands. What is asserted is what the contract guarantees
// (controller/hardware/README.md); timing-dependent counts are bounded, not
// exact, and their bounds are in ticks of the robot's own clock.
#include <catch2/catch.hpp>

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "core/rrr_arm_model.hpp"
#include "lcm_bridge/robot_node.hpp"
#include "loop/loop_config.hpp"
#include "rrr_msgs/robot_command_t.hpp"
#include "rrr_msgs/robot_state_t.hpp"

using namespace rrr;

namespace {

LoopConfig robot_config(double duration_s) {
  LoopConfig c = load_loop_config(RRR_DEFAULT_CONFIG);
  c.duration_s = duration_s;
  c.lcm.url = "memq://";
  c.realtime.fifo_priority = 0;  // the test need not be granted SCHED_FIFO
  c.realtime.lock_memory = false;
  return c;
}

// A PD + gravity controller on the robot's states, holding q_goal. It answers
// every state until `answer_until` (a seq): a RESET while the robot is not
// OK, else a TORQUE.
class TestController {
 public:
  TestController(lcm::LCM& lcm, const LoopConfig& c, std::int64_t answer_until)
      : lcm_(lcm), arm_(RrrParameters{}), answer_until_(answer_until), channel_(c.lcm.robot_command_channel) {
    sub_ = lcm_.subscribe(c.lcm.robot_state_channel, &TestController::on_state, this);
  }
  ~TestController() { lcm_.unsubscribe(sub_); }

  JointVector goal = Vector3(0.4, -0.3, 0.2);
  std::mutex m;
  std::vector<rrr_msgs::robot_state_t> states;
  std::int64_t last_answered = -1;

 private:
  void on_state(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::robot_state_t* s) {
    std::lock_guard<std::mutex> lock(m);
    states.push_back(*s);
    if (s->seq > answer_until_) return;
    rrr_msgs::robot_command_t cmd;
    cmd.answers_seq = s->seq;
    cmd.num_joints = s->num_joints;
    if (s->mode != rrr_msgs::robot_state_t::OK) {
      cmd.kind = rrr_msgs::robot_command_t::RESET;  // at start-up, and after a brake (a stalled test machine)
    } else {
      cmd.kind = rrr_msgs::robot_command_t::TORQUE;
      JointVector q(3), qd(3);
      for (int i = 0; i < 3; ++i) {
        q[i] = s->q[i];
        qd[i] = s->qd[i];
      }
      const JointVector kp = Vector3(100.0, 60.0, 10.0), kd = Vector3(20.0, 10.0, 1.0);
      JointVector tau = arm_.gravity_terms(q) + kp.cwiseProduct(goal - q) - kd.cwiseProduct(qd);
      // Saturated here, within the robot's limits (20, 10, 2 N m): the robot drops a command over them.
      const JointVector limit = Vector3(20.0, 10.0, 2.0);
      tau = tau.cwiseMin(limit).cwiseMax(-limit);
      cmd.tau.assign(tau.data(), tau.data() + 3);
    }
    cmd.num_joints = static_cast<std::int32_t>(cmd.tau.size() ? cmd.tau.size() : 3);
    if (cmd.kind == rrr_msgs::robot_command_t::RESET) cmd.tau.assign(3, 0.0);
    last_answered = s->seq;
    lcm_.publish(channel_, &cmd);
  }

  lcm::LCM& lcm_;
  RrrArmModel arm_;
  std::int64_t answer_until_;
  std::string channel_;
  lcm::Subscription* sub_ = nullptr;
};

}  // namespace

TEST_CASE("a controller that answers every state keeps the robot on and moves the arm to its goal",
          "[memq][hardware]") {
  LoopConfig c = robot_config(1.5);
  c.servo.command_timeout_s = 50e-3;  // a loaded CI machine may stall a thread for ms: the watchdog is tested below
  c.servo.max_late = 99;
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  TestController ctl(lcm, c, std::numeric_limits<std::int64_t>::max());
  RobotNode robot(c, lcm);
  std::atomic<bool> stop{false};
  const RobotRunResult r = robot.run(stop);
  CHECK(r.stop_reason == "completed");
  CHECK(r.ticks == 1500);
  CHECK(r.final_mode == hardware::RobotMode::kOk);
  CHECK(r.counters.resets >= 1);  // one more for each state still braking when its answer left
  CHECK(r.counters.rejected() == 0);
  CHECK(r.counters.timeouts == 0);
  // Most answers are on time. At most one on-time answer per tick, and a
  // tick without one is counted missed: on time + missed <= ticks.
  const std::int64_t on_time = r.counters.accepted - r.counters.late;
  INFO("accepted " << r.counters.accepted << ", late " << r.counters.late << ", missed " << r.counters.missed);
  CHECK(on_time >= 1200);
  CHECK(on_time + r.counters.missed <= 1500);
  // Every accepted command's round trip is measured, from the state's
  // hand-off to the command's arrival: over 1 us, and for an on-time one
  // under a period plus the latest wake-up (it arrived before tick j+1 took it).
  CHECK(r.round_trip.count() == static_cast<std::uint64_t>(r.counters.accepted + r.counters.resets));
  INFO("round trip p1 " << r.round_trip.percentile_ns(1) << " ns, p50 " << r.round_trip.percentile_ns(50) << " ns, max "
                        << r.round_trip.max_ns() << " ns");
  CHECK(r.round_trip.percentile_ns(1) > 1e3);  // two thread hops: measured p1 20-23 us; a negative time would read as 10 ns
  if (r.counters.late == 0) CHECK(r.round_trip.max_ns() < 1e6 + r.wake_latency.max_ns());  // arrived before tick j+1 woke
  // PD + gravity with the exact g: the arm settles on the goal (time constant
  // about kd / kp = 0.2 s; 1.5 s is over 7 of them).
  for (int i = 0; i < 3; ++i) CHECK(r.final_state.q[i] == Approx(ctl.goal[i]).margin(2e-3));
  // Every state was published once, in order, with its own seq.
  std::lock_guard<std::mutex> lock(ctl.m);
  CHECK(r.states_dropped == 0);
  REQUIRE(!ctl.states.empty());
  for (std::size_t k = 1; k < ctl.states.size(); ++k) REQUIRE(ctl.states[k].seq == ctl.states[k - 1].seq + 1);
  CHECK(static_cast<int>(ctl.states.front().mode) == static_cast<int>(rrr_msgs::robot_state_t::BRAKING));
  CHECK(ctl.states.front().reason == "start-up: waiting for a reset");
}

TEST_CASE("a controller that falls silent meets the brake 4 to 6 ticks after its last answer, the arm at rest",
          "[memq][hardware]") {
  LoopConfig c = robot_config(2.0);
  lcm::LCM lcm("memq://");
  TestController ctl(lcm, c, 300);  // answers states 0 .. 300, then nothing
  RobotNode robot(c, lcm);
  std::atomic<bool> stop{false};
  const RobotRunResult r = robot.run(stop);
  REQUIRE(r.final_mode == hardware::RobotMode::kBraking);
  CHECK(r.final_reason == "watchdog: no valid command within servo.command_timeout_ms");
  // The last answer (to state A) is taken at tick A+1 (on time) .. A+3
  // (older is stale), and the brake comes N = 3 ticks after it. An earlier
  // brake (a stalled machine) was answered by a RESET; the last brake is the
  // one after A.
  const std::int64_t A = ctl.last_answered;
  CHECK(A == 300);
  INFO("brakings " << r.brakings << ", first at " << r.first_braking_tick);
  CHECK(r.counters.timeouts == r.brakings);
  CHECK(r.last_braking_tick >= A + 4);
  CHECK(r.last_braking_tick <= A + 6);
  // The damped hold g(q) - D qd brings the arm to rest where it was.
  for (int i = 0; i < 3; ++i) CHECK(std::abs(r.final_state.qd[i]) < 1e-3);
  CHECK(r.counters.faults == 0);
}

TEST_CASE("bad commands from a third party are each dropped and counted, and the robot keeps its clock",
          "[memq][hardware]") {
  LoopConfig c = robot_config(0.5);
  lcm::LCM lcm("memq://");
  const std::string channel = c.lcm.robot_command_channel;
  std::atomic<std::int64_t> newest{-1};
  struct Watch {
    std::atomic<std::int64_t>* newest;
    void on(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::robot_state_t* s) { newest->store(s->seq); }
  } watch{&newest};
  lcm::Subscription* sub = lcm.subscribe(c.lcm.robot_state_channel, &Watch::on, &watch);
  RobotNode robot(c, lcm);
  std::atomic<bool> stop{false};
  RobotRunResult r;
  std::thread run([&] { r = robot.run(stop); });
  while (newest.load() < 50) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const std::int64_t seq = newest.load();
  auto send = [&](std::int8_t kind, std::int64_t answers, std::vector<double> tau) {
    rrr_msgs::robot_command_t m;
    m.kind = kind;
    m.answers_seq = answers;
    m.num_joints = static_cast<std::int32_t>(tau.size());
    m.tau = tau;
    lcm.publish(channel, &m);
  };
  const std::int8_t T = rrr_msgs::robot_command_t::TORQUE;
  send(T, seq, {1.0, 1.0});                                                 // wrong joint count
  send(T, seq, std::vector<double>(8, 0.0));                                // 8 joints: one more than any arm here
  send(T, seq, std::vector<double>(100, 0.0));                              // 100: well-formed, so wrong_joints too
  send(T, seq, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});       // NaN
  send(T, seq, {25.0, 0.0, 0.0});                                           // over tau_max[0] = 20 N m
  send(T, seq - 40, {1.0, 0.0, 0.0});                                       // stale: 40 ticks old
  send(T, seq + 100000, {1.0, 0.0, 0.0});                                   // a state never published
  send(7, seq, {1.0, 0.0, 0.0});                                            // unknown kind
  const std::uint8_t garbage[] = {0xde, 0xad, 0xbe, 0xef, 1, 2, 3};
  lcm.publish(channel, garbage, sizeof garbage);                            // not a robot_command_t
  rrr_msgs::robot_command_t valid;
  valid.kind = T;
  valid.answers_seq = seq;
  valid.num_joints = 3;
  valid.tau = {0.0, 0.0, 0.0};
  std::vector<std::uint8_t> wire(valid.getEncodedSize());
  valid.encode(wire.data(), 0, static_cast<int>(wire.size()));
  lcm.publish(channel, wire.data(), static_cast<unsigned>(wire.size() - 3));  // truncated
  run.join();
  lcm.unsubscribe(sub);
  const hardware::RobotCounters& k = r.counters;
  CHECK(k.wrong_joints == 3);
  CHECK(k.not_finite == 1);
  CHECK(k.over_limit == 1);
  CHECK(k.stale == 1);
  CHECK(k.unknown_seq == 1);
  CHECK(k.unknown_kind == 1);
  CHECK(k.malformed == 2);
  CHECK(k.rejected() == 10);
  CHECK(k.accepted == 0);
  CHECK(r.ticks == 500);  // on its clock to the end
  CHECK(r.final_mode == hardware::RobotMode::kBraking);  // never reset: nothing applied
  CHECK(r.commands_overflow == 0);
}

TEST_CASE("a robot refuses the settings it cannot run, naming them", "[memq][hardware]") {
  lcm::LCM lcm("memq://");
  LoopConfig c = robot_config(0.1);
  c.offline = true;
  CHECK_THROWS_WITH(RobotNode(c, lcm), Catch::Contains("loop.offline"));
  c = robot_config(0.1);
  c.torque_delay_ticks = 1;
  CHECK_THROWS_WITH(RobotNode(c, lcm), Catch::Contains("controller.torque_delay_ticks"));
  c = robot_config(0.1);
  c.servo.command_timeout_s = 0.2e-3;  // under one 1 ms period
  CHECK_THROWS_WITH(RobotNode(c, lcm), Catch::Contains("servo.command_timeout_ms"));
  // The tool roll's inertia is I3 = 0.005 kg m^2: D T / M_33 = 10 x 1e-3 / 0.005 = 2.
  c = robot_config(0.1);
  c.servo.damping = Vector3(2.0, 1.0, 10.0);
  CHECK_THROWS_WITH(RobotNode(c, lcm), Catch::Contains("servo.damping[2]: D T / M_ii = 2.0"));
  c.servo.damping = Vector3(2.0, 1.0, 4.9);  // 0.98: still under 1
  CHECK_NOTHROW(RobotNode(c, lcm));
}
