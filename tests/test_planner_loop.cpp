// The loop's side of the planner protocol (ControlLoop with the planner
// channels, loop/loop_channels.hpp), against a stand-in planner whose plans
// are in closed form (planner_stub.hpp): what the loop follows, when it
// waits (offline only), what it keeps on a refusal, what it never enters,
// and that a command takes the arm from the planner.
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>
#include <string>
#include <cmath>
#include <vector>

#include "loop/control_loop.hpp"
#include "planner_stub.hpp"

using namespace rrr;
using Answer = rrr::test::PlannerStub::Answer;

namespace {

constexpr double kV = 0.2;  // rad/s, the stub's joint-1 velocity

LoopConfig planner_config(bool offline, double duration) {
  LoopConfig c = loop_config_for(rrr_description());
  c.offline = offline;
  c.progress = false;
  c.duration_s = duration;
  c.initial.q << 0.1, -0.2, 0.3;
  c.planner.enabled = true;
  c.planner.rate_hz = 20;  // a state every 50 ticks at 1 kHz
  c.planner.goal_q = Vector3(1.0, 0.5, 0.0);
  validate_loop_config(c);
  return c;
}

struct Rings {
  SpscRing<TickSample> telemetry{1 << 12};  // larger than the runs: offline never waits for a consumer
  SpscRing<planner::MeasuredState> states{4};
  SpscRing<planner::PlanMessage> plans{4};
  SpscRing<LoopCommand> commands{8};
  LoopChannels channels() {
    LoopChannels c;
    c.telemetry = &telemetry;
    c.planner_states = &states;
    c.plans = &plans;
    c.commands = &commands;
    return c;
  }
  std::vector<TickSample> samples() {
    std::vector<TickSample> out;
    TickSample s;
    while (telemetry.try_pop(s)) out.push_back(s);
    return out;
  }
};

// A planner goal (planner_goal_t as the command server queues it), rad.
LoopCommand planner_goal(std::int64_t seq, const Vector3& q) {
  LoopCommand c;
  c.kind = LoopCommand::kPlannerGoal;
  c.seq = seq;
  c.num_waypoints = 1;
  c.waypoints[0].q = q;
  return c;
}

// A one-waypoint trajectory command: q (rad) in `duration` s.
LoopCommand trajectory_to(std::int64_t seq, const Vector3& q, double duration) {
  LoopCommand c;
  c.kind = LoopCommand::kTrajectory;
  c.seq = seq;
  c.num_waypoints = 1;
  c.waypoints[0].q = q;
  c.waypoints[0].duration = duration;
  return c;
}

}  // namespace

TEST_CASE("offline, the loop hands over a state every planner period and follows each plan from the tick it answers",
          "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.5);
  ControlLoop loop(c, r.channels());
  test::PlannerStub stub(r.states, r.plans, kV, [](int) { return Answer::kPlan; });
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(p.active);
  CHECK(p.states_handed == 10);  // ticks 0, 50, ..., 450
  CHECK(p.states_dropped == 0);
  CHECK(p.answers == 10);
  CHECK(p.plans_followed == 10);
  CHECK(p.first_plan_t == 0.0);  // offline: the answer is part of the tick it answers
  const std::vector<TickSample> s = r.samples();
  REQUIRE(s.size() == 500);
  // Tick 0: the first plan starts at the initial state, at rest: a blend from
  // holding (qd 0) into v over 50 ms, so qd_d starts at 0 and ends at v.
  CHECK(s[0].q_d[0] == Approx(0.1).margin(1e-15));
  CHECK(s[0].qd_d[0] == Approx(0.0).margin(1e-12));
  CHECK(s[49].qd_d[0] == Approx(kV).margin(0.01));
  // Every later plan starts at the measured state, which tracks the
  // followed one: qd_d stays v (within the tracking error's share).
  for (int k = 60; k < 500; k += 10) CHECK(s[k].qd_d[0] == Approx(kV).margin(0.02));
  // Joints 2 and 3 are held at their start.
  for (const TickSample& t : s) {
    CHECK(t.q_d[1] == Approx(-0.2).margin(1e-4));
    CHECK(t.q_d[2] == Approx(0.3).margin(1e-4));
  }
}

TEST_CASE("a refused solve keeps the plan being followed: the loop follows the first plan's closed form", "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.5);
  ControlLoop loop(c, r.channels());
  // The first solve gives a plan; every later one is refused.
  test::PlannerStub stub(r.states, r.plans, kV, [](int i) { return i == 0 ? Answer::kPlan : Answer::kRefuse; });
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(p.answers == 10);
  CHECK(p.plans_followed == 1);
  const std::vector<TickSample> s = r.samples();
  // After the 50 ms blend: the first plan exactly, q_1 = 0.1 + v t.
  for (int k = 50; k < 500; k += 25) {
    CHECK(s[k].q_d[0] == Approx(0.1 + kV * k * 1e-3).margin(1e-12));
    CHECK(s[k].qd_d[0] == Approx(kV).margin(1e-12));
  }
}

TEST_CASE("a plan that ended before it arrived is counted and not entered", "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.2);
  ControlLoop loop(c, r.channels());
  test::PlannerStub stub(r.states, r.plans, kV, [](int) { return Answer::kStalePlan; });
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  CHECK(p.answers == 4);
  CHECK(p.stale_plans == 4);
  CHECK(p.plans_followed == 0);
  for (const TickSample& t : r.samples()) CHECK(t.q_d[0] == 0.1);  // still holding the start
}

TEST_CASE("in real time the loop never waits for the planner: a silent planner leaves it on time, holding", "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(false, 0.3);
  ControlLoop loop(c, r.channels());
  // No planner at all: nothing takes the states, so the ring (4 slots) fills.
  std::atomic<bool> stop{false};
  const auto t0 = std::chrono::steady_clock::now();
  loop.run(stop);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const LoopResult& res = loop.result();
  REQUIRE(res.reason == StopReason::kCompleted);
  CHECK(res.ticks == 300);
  CHECK(res.planning.states_handed == 4);   // ticks 0, 50, 100, 150: the ring's 4 slots
  CHECK(res.planning.states_dropped == 2);  // ticks 200, 250
  CHECK(res.planning.answers == 0);
  // 0.3 s of ticks plus start-up; an offline-style wait would never end.
  // Bound: 3x the run (the 2-core machine under the suite's load).
  CHECK(wall < 0.9);
  CHECK((res.final_state.q - c.initial.q).cwiseAbs().maxCoeff() < 1e-6);  // held its start
}

TEST_CASE("a hold command takes the arm from the planner", "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.3);
  ControlLoop loop(c, r.channels());
  test::PlannerStub stub(r.states, r.plans, kV, [](int) { return Answer::kPlan; });
  LoopCommand hold;
  hold.kind = LoopCommand::kHold;
  hold.seq = 7;
  REQUIRE(r.commands.try_push(hold));  // applied at tick 0, before the first state is handed over
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  CHECK(p.released_tick == 0);
  CHECK(p.states_handed == 0);
  CHECK(p.plans_followed == 0);
  CHECK(loop.result().commands_applied == 1);
}

TEST_CASE("a planner goal gives the arm back after a trajectory command, and the planner is told the new goal",
          "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.3);
  ControlLoop loop(c, r.channels());
  test::PlannerStub stub(r.states, r.plans, kV, [](int) { return Answer::kPlan; });
  const LoopCommand traj = trajectory_to(1, Vector3(0.5, 0.0, 0.0), 1.0);
  const LoopCommand goal = planner_goal(2, Vector3(0.7, 0.6, -0.2));
  REQUIRE(r.commands.try_push(traj));  // both applied at tick 0, in order
  REQUIRE(r.commands.try_push(goal));
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  CHECK(p.released_tick == 0);
  CHECK(p.goals_applied == 1);
  CHECK(p.following_at_end);
  CHECK(p.goal_q == Vector3(0.7, 0.6, -0.2));
  CHECK(p.states_handed == 6);  // ticks 0, 50, ..., 250
  CHECK(p.plans_followed == 6);
  CHECK(stub.last_goal_generation() == 1);
  CHECK(stub.last_goal(0) == 0.7);
  CHECK(stub.last_goal(2) == -0.2);
  CHECK(stub.resumed_states() == 1);  // the first state after the trajectory had the arm: a cold start
  CHECK(loop.result().commands_applied == 2);
  // The arm follows the stub's plans (joint 1 at kV from each state), not the
  // trajectory's quintic (0.1 to 0.5 rad in 1 s: 0.09-0.42 rad/s at these
  // ticks): at the last tick of each 50 ms blend qd_d is within 2e-3 rad/s
  // of kV (measured at most 4.8e-4: each plan starts at the measured state,
  // which lags q_d).
  const std::vector<TickSample> s = r.samples();
  REQUIRE(s.size() == 300);
  for (int k : {99, 149, 199, 249}) {
    INFO("tick " << k << ": qd_d " << s[k].qd_d[0] << " rad/s");
    CHECK(std::abs(s[k].qd_d[0] - kV) < 2e-3);
  }
}

TEST_CASE("a planner goal that comes while a trajectory moves the arm takes it over continuously in q_d and qd_d",
          "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(false, 1.5);  // real time: the goal is sent while the loop runs
  ControlLoop loop(c, r.channels());
  test::PlannerStub stub(r.states, r.plans, kV, [](int) { return Answer::kPlan; });
  // A 1 s quintic from (0.1, -0.2, 0.3): 1.9 rad/s peak on joint 1.
  const LoopCommand traj = trajectory_to(1, Vector3(1.1, 0.8, -0.7), 1.0);
  REQUIRE(r.commands.try_push(traj));
  std::atomic<bool> stop{false};
  std::thread run([&] { loop.run(stop); });
  while (loop.ticks_done() < 400) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const LoopCommand goal = planner_goal(2, Vector3(0.7, 0.6, -0.2));
  REQUIRE(r.commands.try_push(goal));  // the only producer now: the trajectory was taken at tick 0
  run.join();
  const LoopResult::Planning& p = loop.result().planning;
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(p.goals_applied == 1);
  CHECK(p.following_at_end);
  CHECK(p.plans_followed >= 10);
  CHECK(stub.resumed_states() == 1);
  // q_d and qd_d continuous at every tick, the hand-over from the moving
  // trajectory included. Between two ticks q_d moves by its speed (at most
  // 1.9 rad/s: 1.9 mrad) and qd_d by the blend's acceleration, up to
  // 6 |dq| / T^2 + 4 |dqd| / T over T = 50 ms, with dqd the trajectory's
  // speed less the plan's (up to 1.7 rad/s): 0.14 rad/s measured. Bounds
  // 5 mrad and 0.3 rad/s per tick; qd_d stepping to 0 at the hand-over (the
  // trajectory moves joint 1 at about 1.7 rad/s at t = 0.4 s) fails them.
  const std::vector<TickSample> s = r.samples();
  REQUIRE(s.size() == 1500);
  double dq = 0, dqd = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    for (int j = 0; j < 3; ++j) {
      dq = std::max(dq, std::abs(s[k].q_d[j] - s[k - 1].q_d[j]));
      dqd = std::max(dqd, std::abs(s[k].qd_d[j] - s[k - 1].qd_d[j]));
    }
  }
  INFO("largest step per tick: q_d " << dq << " rad, qd_d " << dqd << " rad/s");
  CHECK(dq < 5e-3);
  CHECK(dqd < 0.3);
  CHECK(std::abs(s.back().qd_d[0] - kV) < 2e-3);  // the stub's plans (measured 2.6e-5)
}

TEST_CASE("a hold command after a planner goal, before the planner took the arm, keeps it held", "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.3);
  ControlLoop loop(c, r.channels());
  test::PlannerStub stub(r.states, r.plans, kV, [](int) { return Answer::kPlan; });
  const LoopCommand traj = trajectory_to(-1, Vector3(0.5, 0.0, 0.0), 1.0);
  const LoopCommand goal = planner_goal(-1, Vector3(0.7, 0.6, -0.2));
  LoopCommand hold;
  hold.kind = LoopCommand::kHold;
  for (const LoopCommand& cmd : {traj, goal, hold}) REQUIRE(r.commands.try_push(cmd));  // all at tick 0
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  CHECK(p.goals_applied == 1);
  CHECK(p.plans_followed == 0);
  CHECK_FALSE(p.following_at_end);
  CHECK((loop.result().final_state.q - c.initial.q).cwiseAbs().maxCoeff() < 1e-6);  // held
}

TEST_CASE("a refusal that says the followed plan would hit new spheres stops the arm where it is", "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.4);
  ControlLoop loop(c, r.channels());
  // Plans for the first three states (ticks 0, 50, 100), then "hold now".
  test::PlannerStub stub(r.states, r.plans, kV, [](int i) { return i < 3 ? Answer::kPlan : Answer::kRefuseHold; });
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  CHECK(p.plans_followed == 3);
  CHECK(p.collision_holds == 5);  // ticks 150, 200, ..., 350
  const std::vector<TickSample> s = r.samples();
  REQUIRE(s.size() == 400);
  // From tick 150 q_d stands where the last plan had it (moving at kV until then).
  CHECK(std::abs(s[149].qd_d[0] - kV) < 2e-3);
  for (int k = 150; k < 400; ++k) {
    REQUIRE(s[k].q_d[0] == s[150].q_d[0]);
    REQUIRE(s[k].qd_d[0] == 0.0);
  }
  CHECK(std::abs(s[150].q_d[0] - s[149].q_d[0]) < 1e-3);  // held where it was asked to be, no jump in q_d
}

TEST_CASE("plans solved for a goal already replaced are counted and not followed", "[loop]") {
  Rings r;
  const LoopConfig c = planner_config(true, 0.3);
  ControlLoop loop(c, r.channels());
  test::PlannerStub stub(r.states, r.plans, kV, [](int) { return Answer::kOldGoal; });
  const LoopCommand goal = planner_goal(2, Vector3(0.7, 0.6, -0.2));
  REQUIRE(r.commands.try_push(goal));
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  CHECK(p.answers == 6);
  CHECK(p.old_goal_plans == 6);
  CHECK(p.plans_followed == 0);
  // Holding the initial q throughout: no plan entered.
  const std::vector<TickSample> s = r.samples();
  REQUIRE(s.size() == 300);
  CHECK(s[299].q_d[0] == 0.1);
  CHECK(s[299].qd_d[0] == 0.0);
}

TEST_CASE("planner.enabled without the planner channels is refused at construction", "[loop]") {
  const LoopConfig c = planner_config(true, 0.1);
  CHECK_THROWS_WITH(ControlLoop(c, LoopChannels{}), Catch::Contains("no planner channels"));
}

TEST_CASE("the planner's configuration is read strictly, and each bad value is named", "[loop]") {
  const std::string ok = R"({"robot": "rrr", "planner": {"enabled": true, "goal_q": [1.2, 1.9, 0.5],
      "obstacles": [{"center": [0.45, 0.45, 0], "radius": 0.08, "velocity": [0.1, 0, 0]}],
      "obstacle_mode": "penalty", "solve_mode": "full", "link_radius": [0.04, 0.06], "rate_hz": 10}})";
  const LoopConfig c = parse_loop_config(ok, "ok");
  CHECK(c.planner.enabled);
  CHECK(c.planner.rate_hz == 10.0);
  REQUIRE(c.planner.obstacles.size() == 1);
  CHECK(c.planner.obstacles[0].velocity.x() == 0.1);
  CHECK(c.planner.settings.obstacle_mode == planner::ObstacleMode::kPenalty);
  CHECK(c.planner.settings.solve_mode == planner::SolveMode::kFullConvergence);
  CHECK(c.planner.settings.link_radius == std::vector<double>{0.04, 0.06});
  for (const std::string& n : c.notes) CHECK(n.find("no trajectory") == std::string::npos);  // the planner moves it
  auto planner_error = [](const std::string& planner_json, const std::string& extra = "") {
    const std::string text = R"({"robot": "rrr", )" + extra + R"("planner": )" + planner_json + "}";
    try {
      (void)parse_loop_config(text, "bad");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  using Catch::Contains;
  CHECK_THAT(planner_error(R"({"enabled": true})"), Contains("planner.goal_q: required"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 9, 0]})"), Contains("planner.goal_q[1]"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "rate_hz": 300})"),
             Contains("planner.rate_hz: loop.rate_hz / planner.rate_hz must be a whole number"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "rate_hz": 2000})"),
             Contains("planner.rate_hz: must be in (0, loop.rate_hz]"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "obstacle_mode": "soft"})"),
             Contains("planner.obstacle_mode: must be \"constraint\" or \"penalty\""));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "obstacles": [{"center": [0, 0, 0], "radius": 0}]})"),
             Contains("planner.obstacles[0].radius"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "obstacles": [{"radius": 0.1}]})"),
             Contains("planner.obstacles[0]: needs \"center\""));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "horizon": 0})"), Contains("planner.horizon"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "torque_share": 1.5})"),
             Contains("planner.torque_share: must be in (0, 1]"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0], "colour": 1})"), Contains("planner.colour: unknown key"));
  CHECK_THAT(planner_error(R"({"enabled": true, "goal_q": [1, 1, 0]})", R"("trajectory": [{"q": [0.1, 0, 0], "duration": 1}], )"),
             Contains("remove \"trajectory\""));
  // Off (the default), the section's values are still checked but nothing is required.
  CHECK(planner_error(R"({"enabled": false})") == "(accepted)");
}

TEST_CASE("in shadow mode (planner.follow false) the planner is answered and counted, and the arm moves exactly as "
          "without it",
          "[loop]") {
  LoopConfig c = planner_config(true, 0.5);
  c.trajectory = {Waypoint{Vector3(0.4, 0.1, 0.2), 0.4}};
  c.planner.follow = false;
  validate_loop_config(c);
  Rings shadow;
  ControlLoop loop(c, shadow.channels());
  {
    test::PlannerStub stub(shadow.states, shadow.plans, kV, [](int) { return Answer::kPlan; });
    std::atomic<bool> stop{false};
    loop.run(stop);
  }
  LoopConfig plain = c;
  plain.planner.enabled = false;
  SpscRing<TickSample> ring(1 << 12);
  ControlLoop without(plain, &ring);
  std::atomic<bool> stop{false};
  without.run(stop);
  const LoopResult::Planning& p = loop.result().planning;
  CHECK(p.answers == 10);
  CHECK(p.plans_shadowed == 10);
  CHECK(p.plans_followed == 0);
  CHECK(loop.result().final_state.q == without.result().final_state.q);  // bit for bit
  const std::vector<TickSample> s = shadow.samples();
  TickSample t;
  for (const TickSample& a : s) {
    REQUIRE(ring.try_pop(t));
    CHECK(a.q_d[0] == t.q_d[0]);
  }
}

TEST_CASE("offline, a planner that stops answering ends the run in a fault that says so, not a hang", "[loop]") {
  Rings r;
  LoopConfig c = planner_config(true, 1.0);
  c.faults.planner_answer_timeout_s = 0.2;
  ControlLoop loop(c, r.channels());
  // Answers the first two states, then falls silent.
  test::PlannerStub stub(r.states, r.plans, kV, [](int i) { return i < 2 ? Answer::kPlan : Answer::kSilent; });
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult& res = loop.result();
  CHECK(res.reason == StopReason::kFault);
  CHECK(res.ticks == 100);  // the third state, tick 100, was never answered
  CHECK_THAT(res.fault, Catch::Contains("the planner did not answer the state of tick 100 within 0.2 s"));
  CHECK(res.safe_stop);
  CHECK(res.planning.plans_followed == 2);
}
