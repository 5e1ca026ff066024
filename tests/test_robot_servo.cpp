// The robot's side of the wire (hardware/robot_servo.hpp): validation, the
// zero-order hold, the watchdog and the damped hold, tick by tick, on the
// seed's RRR arm. The expected torques come from the seed's closed-form
// gravity K(q), not from the arm model the servo uses.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "core/plant.hpp"
#include "core/rrr_arm_model.hpp"
#include "hardware/robot_servo.hpp"
#ifdef RRR_COUNT_ALLOCATIONS
#include "alloc_counter.hpp"
#endif

using namespace rrr;
using namespace rrr::hardware;

namespace {

RobotServoConfig rrr_config() {
  RobotServoConfig c;
  c.damping = Vector3(2.0, 1.0, 0.1);
  return c;  // 1 kHz, 3 ms timeout, the RRR's default limits (20, 10, 2 N m)
}

RobotCommand torque(std::int64_t answers, double t1, double t2 = 0.0, double t3 = 0.0) {
  RobotCommand c;
  c.kind = RobotCommand::kTorque;
  c.answers_seq = answers;
  c.joints = 3;
  c.tau = Vector3(t1, t2, t3);
  return c;
}

RobotCommand reset(std::int64_t answers) {
  RobotCommand c;
  c.kind = RobotCommand::kReset;
  c.answers_seq = answers;
  c.joints = 3;
  return c;
}

const JointVector kAtRest = JointVector::Zero(3);

JointVector at(double q1, double q2, double q3) { return Vector3(q1, q2, q3); }

// The seed's K(q) with its erratum fixed (g in the second row): the upper arm's
// and the forearm's weight about the shoulder and the elbow, q1 and q2 absolute.
Vector3 seed_gravity(const RrrParameters& p, double q1, double q2) {
  return Vector3((p.m2 * p.L2 / 2 + p.m3 * p.L2) * p.g * std::cos(q1), p.m3 * p.L3 / 2 * p.g * std::cos(q2), 0.0);
}

}  // namespace

TEST_CASE("a fresh robot brakes until a reset, then holds each torque from the tick after its state",
          "[hardware]") {
  RobotServo servo(RrrArmModel(RrrParameters{}), rrr_config());
  const JointVector q = at(0.3, -0.5, 0.0);
  ServoOutput out = servo.tick(0, q, kAtRest);
  CHECK(out.mode == RobotMode::kBraking);
  CHECK(std::string(out.reason) == "start-up: waiting for a reset");
  CHECK(out.command_seq == -1);
  // A torque before the reset is valid but dropped.
  CHECK(servo.offer(torque(0, 1.0), 1) == CommandVerdict::kBraking);
  CHECK(servo.counters().while_braking == 1);
  out = servo.tick(1, q, kAtRest);
  CHECK(out.mode == RobotMode::kBraking);
  CHECK(servo.offer(reset(1), 2) == CommandVerdict::kAccepted);
  out = servo.tick(2, q, kAtRest);
  CHECK(out.mode == RobotMode::kOk);
  CHECK(std::string(out.reason).empty());
  CHECK(out.command_seq == -1);  // reset, no torque yet: still the damped hold
  CHECK(servo.offer(torque(2, 1.5, -0.5, 0.25), 3) == CommandVerdict::kAccepted);
  out = servo.tick(3, q, kAtRest);
  CHECK(out.mode == RobotMode::kOk);
  CHECK(out.tau[0] == 1.5);
  CHECK(out.tau[1] == -0.5);
  CHECK(out.tau[2] == 0.25);
  CHECK(out.command_seq == 2);
  CHECK(out.command_age_s == Approx(1e-3));
  // Two newer ones before the same tick: the newest wins.
  CHECK(servo.offer(torque(3, 2.0), 4) == CommandVerdict::kAccepted);
  out = servo.tick(4, q, kAtRest);
  CHECK(out.tau[0] == 2.0);
  CHECK(servo.counters().accepted == 2);
  CHECK(servo.counters().resets == 1);
  CHECK(servo.counters().missed == 0);
  CHECK(servo.counters().rejected() == 0);
}

TEST_CASE("each bad command is dropped, counted under its own name, and the held torque stays", "[hardware]") {
  RobotServo servo(RrrArmModel(RrrParameters{}), rrr_config());
  const JointVector q = at(0.0, 0.0, 0.0);
  for (std::int64_t j = 0; j < 6; ++j) servo.tick(j, q, kAtRest);  // states 0 .. 5 published
  REQUIRE(servo.offer(reset(5), 6) == CommandVerdict::kAccepted);
  servo.tick(6, q, kAtRest);
  REQUIRE(servo.offer(torque(6, 1.0), 7) == CommandVerdict::kAccepted);
  servo.tick(7, q, kAtRest);  // state 7 published; next tick is 8

  RobotCommand wrong = torque(7, 1.0);
  wrong.joints = 2;
  wrong.tau = JointVector::Constant(2, 1.0);
  CHECK(servo.offer(wrong, 8) == CommandVerdict::kWrongJointCount);
  CHECK(servo.offer(torque(7, std::numeric_limits<double>::quiet_NaN()), 8) == CommandVerdict::kNotFinite);
  CHECK(servo.offer(torque(7, std::numeric_limits<double>::infinity()), 8) == CommandVerdict::kNotFinite);
  CHECK(servo.offer(torque(7, 20.001), 8) == CommandVerdict::kOverLimit);          // tau_max[0] = 20 N m
  CHECK(servo.offer(torque(7, 0.0, 0.0, -2.001), 8) == CommandVerdict::kOverLimit);  // tau_max[2] = 2 N m
  CHECK(servo.offer(torque(8, 1.0), 8) == CommandVerdict::kUnknownSeq);  // state 8 not yet published
  CHECK(servo.offer(torque(-1, 1.0), 8) == CommandVerdict::kUnknownSeq);
  CHECK(servo.offer(torque(6, 5.0), 8) == CommandVerdict::kDuplicate);   // answers 6 again
  CHECK(servo.offer(torque(4, 5.0), 8) == CommandVerdict::kStale);       // 8 - 4 = 4 ticks > 3 ms
  RobotCommand odd = torque(7, 1.0);
  odd.kind = 9;
  CHECK(servo.offer(odd, 8) == CommandVerdict::kUnknownKind);
  servo.count_malformed();
  const ServoOutput& out = servo.tick(8, q, kAtRest);
  CHECK(out.tau[0] == 1.0);  // still the command that answered state 6
  CHECK(out.command_seq == 6);
  const RobotCounters& k = servo.counters();
  CHECK(k.wrong_joints == 1);
  CHECK(k.not_finite == 2);
  CHECK(k.over_limit == 2);
  CHECK(k.unknown_seq == 2);
  CHECK(k.duplicate == 1);
  CHECK(k.stale == 1);
  CHECK(k.unknown_kind == 1);
  CHECK(k.malformed == 1);
  CHECK(k.rejected() == 11);
  CHECK(k.missed == 1);  // tick 8 repeated the hold

  // Out of order: 7 accepted, then one answering 6 arrives (answered already by an older command, so older than 7).
  REQUIRE(servo.offer(torque(8, 3.0), 9) == CommandVerdict::kAccepted);
  CHECK(servo.offer(torque(7, 4.0), 9) == CommandVerdict::kOutOfOrder);
  CHECK(servo.tick(9, q, kAtRest).tau[0] == 3.0);
  CHECK(servo.counters().out_of_order == 1);
  // A torque exactly at its limit is valid.
  CHECK(servo.offer(torque(9, 20.0, -10.0, 2.0), 10) == CommandVerdict::kAccepted);
}

TEST_CASE("the watchdog rides out floor(timeout / T) - 1 silent ticks and brakes on the next", "[hardware]") {
  const RrrParameters p;
  RobotServo servo(RrrArmModel(p), rrr_config());
  const JointVector q = at(0.3, -0.5, 0.0);
  servo.tick(0, q, kAtRest);
  REQUIRE(servo.offer(reset(0), 1) == CommandVerdict::kAccepted);
  servo.tick(1, q, kAtRest);
  REQUIRE(servo.offer(torque(1, 4.0), 2) == CommandVerdict::kAccepted);
  CHECK(servo.tick(2, q, kAtRest).mode == RobotMode::kOk);  // the last command, taken at tick 2
  CHECK(servo.tick(3, q, kAtRest).tau[0] == 4.0);           // 1 ms without: held
  CHECK(servo.tick(4, q, kAtRest).tau[0] == 4.0);           // 2 ms: held
  CHECK(servo.counters().missed == 2);
  const ServoOutput& out = servo.tick(5, q, kAtRest);       // 3 ms: brake
  CHECK(out.mode == RobotMode::kBraking);
  CHECK(std::string(out.reason) == "watchdog: no valid command within servo.command_timeout_ms");
  CHECK(servo.counters().timeouts == 1);
  // Braking is the damped hold at rest: the seed's gravity K(q).
  const Vector3 K = seed_gravity(p, 0.3, -0.5);
  CHECK(out.tau[0] == Approx(K[0]).epsilon(1e-12));
  CHECK(out.tau[1] == Approx(K[1]).epsilon(1e-12));
  CHECK(out.tau[2] == Approx(0.0).margin(1e-12));
  // It stays braking: a valid torque is dropped, only a reset leaves.
  CHECK(servo.offer(torque(5, 1.0), 6) == CommandVerdict::kBraking);
  for (std::int64_t j = 6; j < 50; ++j) CHECK(servo.tick(j, q, kAtRest).mode == RobotMode::kBraking);
  CHECK(servo.counters().timeouts == 1);  // one event, not one per tick
  REQUIRE(servo.offer(reset(49), 50) == CommandVerdict::kAccepted);
  CHECK(servo.tick(50, q, kAtRest).mode == RobotMode::kOk);
}

TEST_CASE("a command every tick keeps the robot on, and the damped hold opposes the motion", "[hardware]") {
  const RrrParameters p;
  RobotServo servo(RrrArmModel(p), rrr_config());
  const JointVector q = at(1.0, 0.2, 0.0);
  servo.tick(0, q, kAtRest);
  servo.offer(reset(0), 1);
  for (std::int64_t j = 1; j < 2000; ++j) {
    if (j > 1) REQUIRE(servo.offer(torque(j - 1, 0.5), j) == CommandVerdict::kAccepted);
    REQUIRE(servo.tick(j, q, kAtRest).mode == RobotMode::kOk);
  }
  CHECK(servo.counters().missed == 0);
  CHECK(servo.counters().late == 0);
  CHECK(servo.counters().accepted == 1998);
  // Silence while moving: the brake is g(q) - D qd.
  const JointVector qd = Vector3(1.0, -2.0, 3.0);
  servo.tick(2000, q, qd);
  servo.tick(2001, q, qd);
  const ServoOutput& out = servo.tick(2002, q, qd);
  REQUIRE(out.mode == RobotMode::kBraking);
  const Vector3 K = seed_gravity(p, 1.0, 0.2);
  CHECK(out.tau[0] == Approx(K[0] - 2.0 * 1.0).epsilon(1e-12));
  CHECK(out.tau[1] == Approx(K[1] + 1.0 * 2.0).epsilon(1e-12));
  CHECK(out.tau[2] == Approx(-0.1 * 3.0).epsilon(1e-12));
}

TEST_CASE("the damped hold stays within the torque limits, and zero-torque braking is zero", "[hardware]") {
  RobotServoConfig c = rrr_config();
  c.damping = Vector3(100.0, 100.0, 100.0);
  RobotServo damped(RrrArmModel(RrrParameters{}), c);
  const JointVector qd = Vector3(1.0, -1.0, 1.0);
  const ServoOutput& out = damped.tick(0, at(0, 0, 0), qd);
  CHECK(out.tau[0] == -20.0);
  CHECK(out.tau[1] == 10.0);
  CHECK(out.tau[2] == -2.0);
  c.brake = BrakeKind::kZeroTorque;
  RobotServo zero(RrrArmModel(RrrParameters{}), c);
  CHECK(zero.tick(0, at(0.3, 0.1, 0), qd).tau.isZero(0.0));
}

TEST_CASE("too many late commands in the window trip the watchdog", "[hardware]") {
  RobotServoConfig c = rrr_config();
  c.late_window = 20;
  c.max_late = 3;
  c.command_timeout_s = 5e-3;
  RobotServo servo(RrrArmModel(RrrParameters{}), c);
  const JointVector q = at(0, 0, 0);
  servo.tick(0, q, kAtRest);
  servo.offer(reset(0), 1);
  servo.tick(1, q, kAtRest);
  std::int64_t j = 2;
  // Every 4th answer is one tick late: nothing arrives before tick 4k (the
  // hold repeats: missed), and before tick 4k + 1 both the late answer to
  // state 4k - 1 and the on-time one to state 4k. 3 late in 20 ticks are
  // allowed; the 4th (tick 17) brakes.
  int lates = 0;
  for (; j < 100 && servo.output().mode == RobotMode::kOk; ++j) {
    if (j % 4 == 1) {
      REQUIRE(servo.offer(torque(j - 2, 0.1), j) == CommandVerdict::kAccepted);
      ++lates;
    }
    if (j % 4 != 0) REQUIRE(servo.offer(torque(j - 1, 0.1), j) == CommandVerdict::kAccepted);
    servo.tick(j, q, kAtRest);
  }
  CHECK(j - 1 == 17);
  CHECK(lates == 4);
  CHECK(servo.output().mode == RobotMode::kBraking);
  CHECK(servo.counters().late == 4);
  CHECK(servo.counters().missed == 4);  // ticks 4, 8, 12, 16
  CHECK(servo.counters().late_trips == 1);
  CHECK(servo.counters().timeouts == 0);
}

TEST_CASE("a late command outside the window no longer counts", "[hardware]") {
  RobotServoConfig c = rrr_config();
  c.late_window = 20;
  c.max_late = 3;
  RobotServo servo(RrrArmModel(RrrParameters{}), c);
  const JointVector q = at(0, 0, 0);
  servo.tick(0, q, kAtRest);
  servo.offer(reset(0), 1);
  servo.tick(1, q, kAtRest);
  // One late answer every 7 ticks (as above): at most 3 in any 20 ticks, so
  // never over max_late, although 56 in all.
  for (std::int64_t j = 2; j < 400; ++j) {
    if (j % 7 == 1) REQUIRE(servo.offer(torque(j - 2, 0.1), j) == CommandVerdict::kAccepted);
    if (j % 7 != 0) REQUIRE(servo.offer(torque(j - 1, 0.1), j) == CommandVerdict::kAccepted);
    REQUIRE(servo.tick(j, q, kAtRest).mode == RobotMode::kOk);
  }
  CHECK(servo.counters().late == 56);
  CHECK(servo.counters().missed == 57);
}

TEST_CASE("a state outside its limits is a fault, and a reset is refused until it is back", "[hardware]") {
  RobotServo servo(RrrArmModel(RrrParameters{}), rrr_config());
  servo.tick(0, at(0, 0, 0), kAtRest);
  servo.offer(reset(0), 1);
  servo.tick(1, at(0, 0, 0), kAtRest);
  const JointVector fast = Vector3(0.0, 25.0, 0.0);  // qd_max = 20 rad/s
  const ServoOutput& out = servo.tick(2, at(0, 0, 0), fast);
  CHECK(out.mode == RobotMode::kFault);
  CHECK(std::string(out.reason) == "fault: a joint is over its velocity limit");
  CHECK(servo.offer(reset(2), 3) == CommandVerdict::kResetRefused);
  servo.tick(3, at(0, 0, 0), kAtRest);
  CHECK(servo.output().mode == RobotMode::kFault);
  CHECK(servo.offer(reset(3), 4) == CommandVerdict::kAccepted);
  CHECK(servo.tick(4, at(0, 0, 0), kAtRest).mode == RobotMode::kOk);
  CHECK(servo.counters().faults == 1);
  CHECK(servo.counters().resets_refused == 1);
  const JointVector nan = Vector3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  const ServoOutput& bad = servo.tick(5, nan, kAtRest);
  CHECK(bad.mode == RobotMode::kFault);
  CHECK(bad.tau.isZero(0.0));  // no gravity at a state it cannot read
}

TEST_CASE("the servo's settings are checked, naming the field", "[hardware]") {
  const RrrArmModel arm(RrrParameters{});
  RobotServoConfig c = rrr_config();
  c.command_timeout_s = 0.5e-3;
  CHECK_THROWS_WITH(RobotServo(arm, c), Catch::Contains("servo.command_timeout_ms"));
  c = rrr_config();
  c.damping = JointVector::Constant(2, 1.0);
  CHECK_THROWS_WITH(RobotServo(arm, c), Catch::Contains("servo.damping"));
  c = rrr_config();
  c.damping[1] = -1.0;
  CHECK_THROWS_WITH(RobotServo(arm, c), Catch::Contains("servo.damping[1]"));
  c = rrr_config();
  c.max_late = c.late_window;
  CHECK_THROWS_WITH(RobotServo(arm, c), Catch::Contains("servo.max_late"));
  c = rrr_config();
  c.period_s = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(RobotServo(arm, c), Catch::Contains("loop.rate_hz"));
}

#ifdef RRR_COUNT_ALLOCATIONS
TEST_CASE("offer and tick allocate nothing", "[hardware][alloc]") {
  RobotServo servo(RrrArmModel(RrrParameters{}), rrr_config());
  const JointVector q = at(0.3, 0.2, 0.0);
  RobotCommand r = reset(0);
  RobotCommand c = torque(0, 0.5);
  long n = 0;
  {
    test::AllocationScope scope;
    servo.tick(0, q, kAtRest);
    servo.offer(r, 1);
    for (std::int64_t j = 1; j < 1000; ++j) {
      c.answers_seq = j - 1;
      if (j > 1) servo.offer(c, j);
      servo.tick(j, q, kAtRest);
    }
    for (std::int64_t j = 1000; j < 1010; ++j) servo.tick(j, q, kAtRest);  // the watchdog trips
    n = scope.count();
  }
  CHECK(servo.counters().timeouts == 1);
  CHECK(n == 0);
}
#endif

TEST_CASE("a reset while on changes nothing and does not feed the watchdog", "[hardware]") {
  RobotServo servo(RrrArmModel(RrrParameters{}), rrr_config());
  const JointVector q = at(0, 0, 0);
  servo.tick(0, q, kAtRest);
  REQUIRE(servo.offer(reset(0), 1) == CommandVerdict::kAccepted);
  servo.tick(1, q, kAtRest);
  REQUIRE(servo.offer(torque(1, 3.0), 2) == CommandVerdict::kAccepted);  // the last torque, taken at tick 2
  servo.tick(2, q, kAtRest);
  // Only resets from now on: each accepted, none keeps the robot on.
  CHECK(servo.offer(reset(2), 3) == CommandVerdict::kAccepted);
  CHECK(servo.tick(3, q, kAtRest).tau[0] == 3.0);
  CHECK(servo.offer(reset(3), 4) == CommandVerdict::kAccepted);
  CHECK(servo.tick(4, q, kAtRest).tau[0] == 3.0);
  CHECK(servo.offer(reset(4), 5) == CommandVerdict::kAccepted);
  CHECK(servo.tick(5, q, kAtRest).mode == RobotMode::kBraking);  // 3 ticks after the last torque
  CHECK(servo.counters().resets == 4);
  // And a torque answering a state a reset answered is not a duplicate.
  REQUIRE(servo.offer(reset(5), 6) == CommandVerdict::kAccepted);
  servo.tick(6, q, kAtRest);
  CHECK(servo.offer(torque(6, 1.0), 7) == CommandVerdict::kAccepted);
}

TEST_CASE("a reset after a late trip starts the late window empty", "[hardware]") {
  RobotServoConfig c = rrr_config();
  c.late_window = 50;
  c.max_late = 2;
  RobotServo servo(RrrArmModel(RrrParameters{}), c);
  const JointVector q = at(0, 0, 0);
  servo.tick(0, q, kAtRest);
  servo.offer(reset(0), 1);
  servo.tick(1, q, kAtRest);
  // Every third answer one tick late (nothing before tick 3k, the late one
  // and the on-time one before 3k + 1): the third late one (tick 10) trips it.
  std::int64_t j = 2;
  for (; servo.output().mode == RobotMode::kOk && j < 40; ++j) {
    if (j % 3 == 1) REQUIRE(servo.offer(torque(j - 2, 0.1), j) == CommandVerdict::kAccepted);
    if (j % 3 != 0) REQUIRE(servo.offer(torque(j - 1, 0.1), j) == CommandVerdict::kAccepted);
    servo.tick(j, q, kAtRest);
  }
  REQUIRE(j - 1 == 10);
  REQUIRE(servo.counters().late_trips == 1);
  REQUIRE(servo.counters().late == 3);
  // Reset within the window, then answers on time: it stays on.
  REQUIRE(servo.offer(reset(j - 1), j) == CommandVerdict::kAccepted);
  servo.tick(j, q, kAtRest);
  for (std::int64_t i = j + 1; i < j + 60; ++i) {
    REQUIRE(servo.offer(torque(i - 1, 0.1), i) == CommandVerdict::kAccepted);
    REQUIRE(servo.tick(i, q, kAtRest).mode == RobotMode::kOk);
  }
  CHECK(servo.counters().late_trips == 1);
}

TEST_CASE("a command answering the oldest state within the timeout is late, one older is stale", "[hardware]") {
  const JointVector q = at(0, 0, 0);
  // N = 3 ticks: at tick j a command answering j - 3 is valid (late), j - 4 stale.
  RobotServo fresh(RrrArmModel(RrrParameters{}), rrr_config());
  fresh.tick(0, q, kAtRest);
  fresh.offer(reset(0), 1);
  fresh.tick(1, q, kAtRest);
  fresh.offer(torque(1, 0.5), 2);
  fresh.tick(2, q, kAtRest);
  fresh.offer(torque(2, 0.5), 3);
  fresh.tick(3, q, kAtRest);
  fresh.offer(torque(3, 0.5), 4);
  fresh.tick(4, q, kAtRest);
  CHECK(fresh.offer(torque(0, 0.5), 5) == CommandVerdict::kStale);   // 5 - 0 = 5 > 3
  CHECK(fresh.offer(torque(1, 0.5), 5) == CommandVerdict::kStale);   // 4 > 3
  CHECK(fresh.offer(torque(4, 0.5), 5) == CommandVerdict::kAccepted);
  fresh.tick(5, q, kAtRest);
  fresh.tick(6, q, kAtRest);
  CHECK(fresh.offer(torque(4, 0.7), 7) == CommandVerdict::kDuplicate);
  fresh.tick(7, q, kAtRest);
  CHECK(fresh.offer(torque(5, 0.7), 8) == CommandVerdict::kAccepted);  // 8 - 5 = 3: the oldest valid
  CHECK(fresh.counters().late == 1);
  // A command failing two rules counts under the first in the contract's order.
  CHECK(fresh.offer(torque(1, std::numeric_limits<double>::quiet_NaN()), 9) == CommandVerdict::kNotFinite);  // also stale
  RobotCommand both = torque(100, 50.0);  // over the limit and a state never published
  CHECK(fresh.offer(both, 9) == CommandVerdict::kOverLimit);
}

TEST_CASE("a timeout that is not a whole number of periods is refused", "[hardware]") {
  RobotServoConfig c = rrr_config();
  c.command_timeout_s = 2.5e-3;
  CHECK_THROWS_WITH(RobotServo(RrrArmModel(RrrParameters{}), c), Catch::Contains("whole number of servo periods"));
  c.command_timeout_s = 2e-3;
  CHECK_NOTHROW(RobotServo(RrrArmModel(RrrParameters{}), c));
}
