// The controller's side of the wire (lcm_bridge/lcm_arm.hpp) over memq://,
// with the test playing the robot on the arm's own LCM instance: start-up,
// the RESET handshake, each state answered with its seq, exact counts of
// gaps, duplicates, stale and missed states, a lost or self-stopped robot,
// and no allocation in read() and write(). The expected counts are worked
// out by hand from the seqs each case publishes.
#include <catch2/catch.hpp>

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "lcm_bridge/lcm_arm.hpp"
#include "loop/loop_config.hpp"
#include "rrr_msgs/robot_command_t.hpp"
#include "rrr_msgs/robot_state_t.hpp"
#ifdef RRR_COUNT_ALLOCATIONS
#include "alloc_counter.hpp"
#endif

using namespace rrr;
using std::chrono::milliseconds;

namespace {

LoopConfig arm_config() {
  LoopConfig c = load_loop_config(RRR_DEFAULT_CONFIG);
  c.arm.kind = LoopConfig::Arm::kLcm;
  c.arm.connect_timeout_s = 0.5;
  c.lcm.url = "memq://";
  c.realtime.fifo_priority = 0;  // the test need not be granted SCHED_FIFO
  return c;
}

// The robot's side, played by the test on the arm's LCM. Its command
// callback runs on the arm's receiver thread.
class FakeRobot {
 public:
  explicit FakeRobot(LcmArm& arm) : lc_(arm.lcm()) {
    sub_ = lc_.subscribe("RRR_ROBOT_COMMAND", &FakeRobot::on_command, this);
  }
  ~FakeRobot() { lc_.unsubscribe(sub_); }
  void publish(std::int64_t seq, std::int8_t mode = rrr_msgs::robot_state_t::OK, const char* reason = "",
               int joints = 3, double q0 = 0.0) {
    rrr_msgs::robot_state_t s{};
    s.seq = seq;
    s.num_joints = joints;
    s.q.assign(joints, 0.0);
    s.q[0] = q0;
    s.qd.assign(joints, 0.0);
    s.tau.assign(joints, 0.0);
    s.mode = mode;
    s.reason = reason;
    s.command_seq = -1;
    lc_.publish("RRR_ROBOT_STATE", &s);
  }
  std::vector<rrr_msgs::robot_command_t> commands() {
    std::lock_guard<std::mutex> g(m_);
    return commands_;
  }

 private:
  void on_command(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::robot_command_t* c) {
    std::lock_guard<std::mutex> g(m_);
    commands_.push_back(*c);
  }
  lcm::LCM& lc_;
  lcm::Subscription* sub_;
  std::mutex m_;
  std::vector<rrr_msgs::robot_command_t> commands_;
};

void settle() { std::this_thread::sleep_for(milliseconds(30)); }  // the receiver's handle loop has taken them

// The loop's first read() empties what queued before it (old states) and
// waits for a fresh one: published 20 ms into the read.
hardware::ArmReading first_read(LcmArm& arm, FakeRobot& robot, std::int64_t seq, const std::atomic<bool>& stop) {
  std::thread t([&robot, seq] {
    std::this_thread::sleep_for(milliseconds(20));
    robot.publish(seq);
  });
  const hardware::ArmReading r = arm.read(0, stop);
  t.join();
  return r;
}

const std::atomic<bool> kNoStop{false};

}  // namespace

TEST_CASE("connect takes the robot's first state as the loop's initial state", "[memq]") {
  LcmArm arm(arm_config(), "memq://");
  FakeRobot robot(arm);
  std::thread t([&] {
    std::this_thread::sleep_for(milliseconds(50));
    robot.publish(7, rrr_msgs::robot_state_t::BRAKING, "start-up: waiting for a reset", 3, 0.25);
  });
  arm.connect();
  t.join();
  CHECK(arm.first_state().q[0] == 0.25);
  CHECK(arm.first_state().q.size() == 3);
}

TEST_CASE("connect without a robot, or to another arm, fails naming the channel and why", "[memq]") {
  {
    LcmArm arm(arm_config(), "memq://");
    try {
      arm.connect();
      FAIL("connected to nothing");
    } catch (const std::runtime_error& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find("no robot_state_t on RRR_ROBOT_STATE at 'memq://' within "
                                       "arm.connect_timeout_ms = 500 ms (is rrr_robot running") != std::string::npos);
    }
  }
  LcmArm arm(arm_config(), "memq://");
  FakeRobot robot(arm);
  robot.publish(1, rrr_msgs::robot_state_t::OK, "", 2);  // a 2-joint robot; the configuration's arm has 3
  robot.publish(2, rrr_msgs::robot_state_t::OK, "", 2);
  try {
    arm.connect();
    FAIL("connected to a 2-joint robot");
  } catch (const std::runtime_error& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("2 messages that did not decode as a 3-joint state") != std::string::npos);
  }
}

TEST_CASE("a braking robot gets a RESET answering each state until one says OK, and each state read is answered with its seq",
          "[memq]") {
  LcmArm arm(arm_config(), "memq://");
  FakeRobot robot(arm);
  robot.publish(10, rrr_msgs::robot_state_t::BRAKING, "start-up: waiting for a reset");
  arm.connect();
  // The robot: a state a millisecond, braking until a RESET has arrived.
  std::atomic<bool> done{false};
  std::atomic<std::int64_t> first_ok{-1};
  std::thread servo([&] {
    for (std::int64_t seq = 11; !done && seq < 2000; ++seq) {
      bool reset = false;
      for (const auto& c : robot.commands()) reset = reset || c.kind == rrr_msgs::robot_command_t::RESET;
      if (reset && first_ok < 0) first_ok = seq;
      robot.publish(seq, reset ? rrr_msgs::robot_state_t::OK : rrr_msgs::robot_state_t::BRAKING, reset ? "" : "braking");
      std::this_thread::sleep_for(milliseconds(1));
    }
  });
  std::vector<std::int64_t> ticks;
  for (std::int64_t k = 0; k < 5; ++k) {
    const hardware::ArmReading r = arm.read(k, kNoStop);
    REQUIRE(r.status == hardware::ArmReading::kOk);
    ticks.push_back(r.tick);
    JointVector tau = JointVector::Constant(3, 0.5 + static_cast<double>(k));
    arm.write(tau, 0.0);
  }
  settle();
  done = true;
  servo.join();
  const auto commands = robot.commands();
  int resets = 0;
  std::vector<const rrr_msgs::robot_command_t*> torques;
  for (const auto& c : commands) {
    if (c.kind == rrr_msgs::robot_command_t::RESET) {
      ++resets;
      CHECK(c.answers_seq < first_ok);  // each answers a braking state
    } else {
      torques.push_back(&c);
    }
  }
  CHECK(resets >= 1);
  REQUIRE(torques.size() == 5);
  CHECK(ticks[0] == 0);  // the first OK state is the loop's tick 0
  CHECK(torques[0]->answers_seq >= first_ok);
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(torques[i]->answers_seq - torques[0]->answers_seq == ticks[i]);  // tick = seq from tick 0
    CHECK(torques[i]->tau[0] == 0.5 + static_cast<double>(i));
    CHECK(torques[i]->num_joints == 3);
  }
  CHECK(arm.finish().resets_sent == resets);
}

TEST_CASE("gaps, duplicates and stale states are counted exactly, and only the newest state is answered", "[memq]") {
  LcmArm arm(arm_config(), "memq://");
  FakeRobot robot(arm);
  robot.publish(99);
  arm.connect();
  REQUIRE(first_read(arm, robot, 100, kNoStop).status == hardware::ArmReading::kOk);  // seq 100: tick 0
  arm.write(JointVector::Zero(3), 0.0);
  // 101, 101 again (a duplicate), 103 (102 missing so far), 102 (older than
  // 103: stale), 104. Queued: 101, 103, 104; the read takes 104, so 101 and
  // 103 are missed. Never received: 102 (it came, but after 103: it counts
  // as stale, and the jump 101 -> 103 counted it as a gap).
  for (std::int64_t seq : {101, 101, 103, 102, 104}) robot.publish(seq);
  settle();
  const hardware::ArmReading r = arm.read(1, kNoStop);
  REQUIRE(r.status == hardware::ArmReading::kOk);
  CHECK(r.tick == 4);  // seq 104 - 100
  arm.write(JointVector::Zero(3), 0.0);
  settle();
  const LinkFigures& f = arm.finish();
  CHECK(f.states_received == 5);  // 99 (at connect), 100, 101, 103, 104
  CHECK(f.duplicates == 1);
  CHECK(f.stale == 1);
  CHECK(f.gaps == 1);
  CHECK(f.missed == 2);
  CHECK(f.answered == 2);
  CHECK(f.latency.count() == 2);
  const auto commands = robot.commands();
  REQUIRE(commands.size() == 2);
  CHECK(commands[0].answers_seq == 100);
  CHECK(commands[1].answers_seq == 104);
}

TEST_CASE("no state within arm.state_timeout_ms is a lost arm, and a robot that brakes stops the loop with its reason",
          "[memq]") {
  LcmArm arm(arm_config(), "memq://");
  FakeRobot robot(arm);
  robot.publish(0);
  arm.connect();
  REQUIRE(first_read(arm, robot, 1, kNoStop).status == hardware::ArmReading::kOk);
  const auto t0 = std::chrono::steady_clock::now();
  const hardware::ArmReading lost = arm.read(1, kNoStop);
  const double waited_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  CHECK(lost.status == hardware::ArmReading::kLost);
  CHECK(waited_ms >= 10.0);  // the default 10 ms
  CHECK(waited_ms < 10.0 + 100.0);
  CHECK(arm.stop_text() == "lost: no robot_state_t within 10 ms (last state seq 1)");

  LcmArm arm2(arm_config(), "memq://");
  FakeRobot robot2(arm2);
  robot2.publish(0);
  arm2.connect();
  REQUIRE(first_read(arm2, robot2, 1, kNoStop).status == hardware::ArmReading::kOk);
  robot2.publish(2, rrr_msgs::robot_state_t::BRAKING, "watchdog: no valid command within servo.command_timeout_ms");
  CHECK(arm2.read(1, kNoStop).status == hardware::ArmReading::kRobotStopped);
  CHECK(arm2.stop_text() ==
        "the robot stopped itself (braking): watchdog: no valid command within servo.command_timeout_ms (last state seq 2)");
  std::atomic<bool> stop{true};
  CHECK(arm2.read(2, stop).status == hardware::ArmReading::kStopped);
}

#ifdef RRR_COUNT_ALLOCATIONS
TEST_CASE("read and write allocate nothing once the robot is connected", "[memq][alloc]") {
  LcmArm arm(arm_config(), "memq://");
  FakeRobot robot(arm);
  robot.publish(0);
  arm.connect();
  REQUIRE(first_read(arm, robot, 1, kNoStop).status == hardware::ArmReading::kOk);
  arm.write(JointVector::Zero(3), 0.0);
  std::atomic<bool> done{false};
  std::thread servo([&] {  // the robot's thread allocates (it is not armed)
    for (std::int64_t seq = 2; !done && seq < 5000; ++seq) {
      robot.publish(seq);
      std::this_thread::sleep_for(milliseconds(1));
    }
  });
  Vector3 tau(0.1, 0.2, 0.3);
  const JointVector tau_n = tau;
  long answered = 0;
  test::g_allocations = 0;
  test::arm_this_thread(true);
  for (std::int64_t k = 1; k <= 200; ++k) {
    if (arm.read(k, kNoStop).status != hardware::ArmReading::kOk) break;
    arm.write(tau_n, 0.0);
    ++answered;
  }
  test::arm_this_thread(false);
  const long allocations = test::g_allocations.load();
  done = true;
  servo.join();
  CHECK(answered == 200);
  CHECK(allocations == 0);
}
#endif

TEST_CASE("a robot that never leaves braking fails the start-up handshake with its reason and the RESETs sent", "[memq]") {
  LoopConfig c = arm_config();
  c.arm.connect_timeout_s = 0.1;
  LcmArm arm(c, "memq://");
  FakeRobot robot(arm);
  robot.publish(0, rrr_msgs::robot_state_t::FAULT, "joint 2 position above q_max");
  arm.connect();
  std::atomic<bool> done{false};
  std::thread servo([&] {  // a state a millisecond, always in FAULT
    for (std::int64_t seq = 1; !done && seq < 5000; ++seq) {
      robot.publish(seq, rrr_msgs::robot_state_t::FAULT, "joint 2 position above q_max");
      std::this_thread::sleep_for(milliseconds(1));
    }
  });
  const hardware::ArmReading r = arm.read(0, kNoStop);
  done = true;
  servo.join();
  CHECK(r.status == hardware::ArmReading::kRobotStopped);
  const std::string text = arm.stop_text();
  INFO(text);
  CHECK(text.find("the robot did not leave braking after ") == 0);
  CHECK(text.find("RESETs within arm.connect_timeout_ms: joint 2 position above q_max") != std::string::npos);
  CHECK(arm.finish().resets_sent >= 1);
}

TEST_CASE("a forged joint count or garbage on the state channel is counted malformed, not decoded", "[memq]") {
  LcmArm arm(arm_config(), "memq://");
  FakeRobot robot(arm);
  // A robot_state_t header claiming 2^30 joints: the decoder would allocate
  // 8 GiB per array (or throw inside LCM); it must never get that far.
  rrr_msgs::robot_state_t s{};
  s.num_joints = 3;
  s.q.assign(3, 0.0);
  s.qd.assign(3, 0.0);
  s.tau.assign(3, 0.0);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(s.getEncodedSize()));
  s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bytes[24] = 0x40;  // num_joints (big-endian at byte 24) = 0x40000003
  arm.lcm().publish("RRR_ROBOT_STATE", bytes.data(), static_cast<unsigned>(bytes.size()));
  const std::uint8_t garbage[16] = {1, 2, 3};
  arm.lcm().publish("RRR_ROBOT_STATE", garbage, sizeof garbage);
  robot.publish(5);
  arm.connect();  // the good state
  CHECK(arm.first_state().q.size() == 3);
  const LinkFigures& f = arm.finish();
  CHECK(f.malformed == 2);
  CHECK(f.states_received == 1);
}
