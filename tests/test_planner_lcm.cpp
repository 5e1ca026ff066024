// The planner's LCM inputs and telemetry (lcm_types planner_goal_t,
// obstacles_t, plan_t), through ControlApp on memq:// in real time, with the
// real NMPC: bad input is answered with the reason on RRR_STATUS (naming its
// channel); a new joint goal and a new sphere are taken at the next solve
// and the arm ends at the new goal; a trajectory command takes the arm and a
// tip goal (the RRR's IK) gives it back, the tip ending where it was asked,
// by the test's own drawing; each solve is published as plan_t, its tool
// path the drawing's tip at its predicted q. Label planner (CasADi: not
// under AddressSanitizer).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "lcm_bridge/control_app.hpp"
#include "read_csv.hpp"
#include "rrr_drawing.hpp"
#include "rrr_msgs/command_t.hpp"
#include "rrr_msgs/obstacles_t.hpp"
#include "rrr_msgs/plan_t.hpp"
#include "rrr_msgs/planner_goal_t.hpp"
#include "rrr_msgs/status_t.hpp"

using namespace rrr;

namespace {

struct Collector {
  std::mutex m;
  std::vector<rrr_msgs::status_t> statuses;
  std::vector<rrr_msgs::plan_t> plans;
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::status_t* s) {
    std::lock_guard<std::mutex> g(m);
    statuses.push_back(*s);
  }
  void on_plan(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::plan_t* p) {
    std::lock_guard<std::mutex> g(m);
    plans.push_back(*p);
  }
  // The answers to (channel, seq), in arrival order.
  std::vector<rrr_msgs::status_t> answers(const std::string& channel, std::int64_t seq) {
    std::lock_guard<std::mutex> g(m);
    std::vector<rrr_msgs::status_t> out;
    for (const auto& s : statuses) {
      if (s.answered_channel == channel && s.command_seq == seq) out.push_back(s);
    }
    return out;
  }
};

rrr_msgs::planner_goal_t joint_goal(std::int64_t seq, std::vector<double> q) {
  rrr_msgs::planner_goal_t g{};
  g.seq = seq;
  g.kind = rrr_msgs::planner_goal_t::JOINT;
  g.num_joints = static_cast<int>(q.size());
  g.q = q;
  return g;
}

rrr_msgs::obstacles_t spheres(std::int64_t seq, const std::vector<std::array<double, 4>>& s,
                              std::array<double, 3> velocity = {0.0, 0.0, 0.0}) {
  rrr_msgs::obstacles_t o{};
  o.seq = seq;
  o.num_obstacles = static_cast<int>(s.size());
  for (const auto& x : s) {
    o.center.push_back({x[0], x[1], x[2]});
    o.radius.push_back(x[3]);
    o.velocity.push_back({velocity[0], velocity[1], velocity[2]});
  }
  return o;
}

std::vector<std::vector<double>> trace_rows(const std::string& path) {
  std::ifstream in(path);
  std::stringstream all;
  all << in.rdbuf();
  std::istringstream lines(all.str());
  return test::read_csv_rows(lines);  // t, tick, q (n), ...
}

// The RRR's tip by the tests' drawing (seed geometry, q2 absolute): m.
std::array<double, 2> drawn_tip(double q1, double q2) {
  return {0.4 * std::cos(q1) + 0.35 * std::cos(q2), 0.4 * std::sin(q1) + 0.35 * std::sin(q2)};
}

LoopConfig planner_config(double duration_s) {
  LoopConfig c = load_loop_config(RRR_CONFIG_DIR "/rrr_planner.json");
  c.duration_s = duration_s;
  c.progress = false;
  c.offline = false;
  return c;
}

}  // namespace

TEST_CASE("planner goals and obstacles over LCM: bad input refused with the reason, a new goal and sphere taken, "
          "each solve published as plan_t",
          "[planner][lcm]") {
  lcm::LCM lcm("memq://");
  Collector col;
  lcm.subscribe("RRR_STATUS", &Collector::on_status, &col);
  lcm.subscribe("RRR_PLAN", &Collector::on_plan, &col);
  const LoopConfig c = planner_config(5.0);
  std::atomic<bool> stop{false};
  TraceWriter trace("planner_lcm.csv", 1, 3);
  ControlApp app(c, &lcm, &trace);
  app.start(stop);
  auto wait_ticks = [&](std::int64_t n) {
    while (app.ticks_done() < n && !app.done()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  wait_ticks(300);
  // Bad input, each answered with its reason.
  auto four = spheres(1, {{0.5, 0, 0, 0.1}, {0.6, 0, 0, 0.1}, {0.7, 0, 0, 0.1}, {0.8, 0, 0, 0.1}});
  lcm.publish("RRR_OBSTACLES", &four);
  auto nan_radius = spheres(2, {{0.5, 0.0, 0.0, std::nan("")}});
  lcm.publish("RRR_OBSTACLES", &nan_radius);
  auto outside = joint_goal(3, {0.0, 9.0, 0.0});
  lcm.publish("RRR_PLANNER_GOAL", &outside);
  auto wrong_size = joint_goal(4, {0.0, 1.0});
  lcm.publish("RRR_PLANNER_GOAL", &wrong_size);
  const std::uint8_t garbage[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  lcm.publish("RRR_PLANNER_GOAL", garbage, sizeof garbage);
  rrr_msgs::planner_goal_t far_tip{};
  far_tip.seq = 5;
  far_tip.kind = rrr_msgs::planner_goal_t::TIP;
  far_tip.position[0] = 2.0;  // beyond the 0.75 m reach
  lcm.publish("RRR_PLANNER_GOAL", &far_tip);
  // A goal whose forearm lies across the file's sphere (0.45, 0.45) r 0.08,
  // which does not move: the elbow at 45 degrees, the forearm along the same line.
  const double q_in = std::atan2(1.0, 1.0);
  REQUIRE(test::rrr_sampled_clearance(q_in, q_in, 0.45, 0.45, 0.08) < -0.1);  // by the drawing, inside
  auto inside = joint_goal(8, {q_in, q_in, 0.0});
  lcm.publish("RRR_PLANNER_GOAL", &inside);
  wait_ticks(1000);
  // A new sphere, rising at 2 cm/s, and a new goal, at t = 1 s: the guide is planned again.
  auto moved = spheres(6, {{-0.1, 0.55, 0.0, 0.08}}, {0.0, 0.02, 0.0});
  lcm.publish("RRR_OBSTACLES", &moved);
  auto goal = joint_goal(7, {0.3, 0.4, -0.5});
  lcm.publish("RRR_PLANNER_GOAL", &goal);
  const LoopResult& r = app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }
  REQUIRE(trace.close());
  const PlannerReport& p = *app.planner_report();

  auto refused_with = [&](const std::string& channel, std::int64_t seq, const std::string& words) {
    const auto a = col.answers(channel, seq);
    REQUIRE(a.size() == 1);
    CHECK_FALSE(a[0].command_accepted);
    INFO(a[0].reason);
    CHECK(a[0].reason.find(words) != std::string::npos);
  };
  refused_with("RRR_OBSTACLES", 1, "num_obstacles 4 outside 0..3");
  refused_with("RRR_OBSTACLES", 2, "radius must be finite");
  refused_with("RRR_PLANNER_GOAL", 3, "q[1] = 9.000000 rad outside the joint limits");
  refused_with("RRR_PLANNER_GOAL", 4, "num_joints 2, but the arm has 3 joints");
  refused_with("RRR_PLANNER_GOAL", 5, "TIP: ");
  refused_with("RRR_PLANNER_GOAL", 8, "from obstacle 1 (negative: inside it), which does not move");
  CHECK(app.counters().malformed == 1);
  // Accepted: the sphere once, the goal on arrival and when applied.
  const auto sphere_answers = col.answers("RRR_OBSTACLES", 6);
  REQUIRE(sphere_answers.size() == 1);
  CHECK(sphere_answers[0].command_accepted);
  const auto goal_answers = col.answers("RRR_PLANNER_GOAL", 7);
  REQUIRE(goal_answers.size() == 2);  // on arrival and when applied, in either order
  CHECK(goal_answers[0].command_accepted);
  CHECK(goal_answers[1].command_accepted);
  CHECK(goal_answers[0].command_applied != goal_answers[1].command_applied);

  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.planning.goals_applied == 1);
  CHECK(p.goals_taken == 1);
  CHECK(p.obstacle_sets_taken == 1);
  CHECK(p.guide_plans >= 2);  // the first solve's, then the new goal's and sphere's (one solve or two)
  CHECK(r.planning.following_at_end);
  const double err = (r.final_state.q - Eigen::Vector3d(0.3, 0.4, -0.5)).cwiseAbs().maxCoeff();
  INFO("final error " << err << " rad");
  CHECK(err < 1e-3);

  // plan_t: one per solve, the horizon and the drawing's tip along it.
  std::lock_guard<std::mutex> g(col.m);
  CHECK(static_cast<long>(col.plans.size()) == p.plans_published);
  CHECK(p.plans_published == p.solves);
  REQUIRE(col.plans.size() >= 60);
  bool saw_new_goal = false, saw_new_sphere = false;
  // The sphere's centre is the one sent at the tick after its acceptance
  // answer's (the first the loop could see it), moved on at 2 cm/s.
  const double t_given = static_cast<double>(sphere_answers[0].tick + 1) * 1e-3;
  double t_new_sphere = 1e9;  // the first solve with it
  for (const auto& m : col.plans) {
    REQUIRE(m.num_joints == 3);
    if (!m.accepted) {
      CHECK(m.num_nodes == 0);
      continue;
    }
    REQUIRE(m.num_nodes == 21);
    for (int k = 0; k < m.num_nodes; ++k) {
      const auto tip = drawn_tip(m.q[k][0], m.q[k][1]);
      REQUIRE(std::abs(m.tool_path[k][0] - tip[0]) < 1e-9);
      REQUIRE(std::abs(m.tool_path[k][1] - tip[1]) < 1e-9);
      REQUIRE(std::abs(m.tool_path[k][2]) < 1e-12);
    }
    if (m.goal[0] == 0.3 && m.goal[1] == 0.4 && m.goal[2] == -0.5) saw_new_goal = true;
    if (m.num_obstacles == 1 && m.obstacle_center[0][0] == -0.1) {
      saw_new_sphere = true;
      t_new_sphere = std::min(t_new_sphere, m.t0);
      INFO("t0 " << m.t0 << " s, given at " << t_given << " s");
      CHECK(std::abs(m.obstacle_center[0][1] - (0.55 + 0.02 * (m.t0 - t_given))) < 1e-12);
    }
    CHECK(m.solve_ms > 0);
    CHECK(m.min_clearance_m > 0.0);
  }
  CHECK(saw_new_goal);
  CHECK(saw_new_sphere);
  // The first plan answered the first state: node 0 at t0 = 0 is the initial q.
  CHECK(col.plans.front().t0 == 0.0);
  CHECK(std::abs(col.plans.front().q[0][0] - (-0.3)) < 1e-9);
  // The executed motion, every 1 ms tick, by the tests' drawing of the arm:
  // clear of the file's sphere until the planner took the new set, and of
  // the new (moving) one after. Bound: half the planner's 0.02 m margin.
  double before = 1e9, after = 1e9;
  for (const auto& row : trace_rows("planner_lcm.csv")) {
    const double t = row[0];
    if (t < t_new_sphere) {
      before = std::min(before, test::rrr_sampled_clearance(row[2], row[3], 0.45, 0.45, 0.08));
    } else {
      after = std::min(after, test::rrr_sampled_clearance(row[2], row[3], -0.1, 0.55 + 0.02 * (t - t_given), 0.08));
    }
  }
  INFO("smallest clearance: " << before << " m before the new sphere, " << after << " m after");
  CHECK(before > 0.01);
  CHECK(after > 0.01);
}

TEST_CASE("a trajectory command takes the arm from the planner and a tip goal gives it back, the tip ending where asked",
          "[planner][lcm]") {
  lcm::LCM lcm("memq://");
  Collector col;
  lcm.subscribe("RRR_STATUS", &Collector::on_status, &col);
  const LoopConfig c = planner_config(6.0);
  std::atomic<bool> stop{false};
  ControlApp app(c, &lcm, nullptr);
  app.start(stop);
  auto wait_ticks = [&](std::int64_t n) {
    while (app.ticks_done() < n && !app.done()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  wait_ticks(500);
  rrr_msgs::command_t traj{};
  traj.seq = 1;
  traj.kind = rrr_msgs::command_t::TRAJECTORY;
  traj.num_waypoints = 1;
  traj.num_joints = 3;
  traj.q = {{0.0, 1.0, 0.0}};
  traj.duration = {1.0};
  lcm.publish("RRR_COMMAND", &traj);
  wait_ticks(2000);
  // The tip at (0.1, 0.6) m, elbow up, q3 = 0.2 rad; clear of the sphere at (0.45, 0.45).
  rrr_msgs::planner_goal_t tip{};
  tip.seq = 2;
  tip.kind = rrr_msgs::planner_goal_t::TIP;
  tip.position[0] = 0.1;
  tip.position[1] = 0.6;
  tip.tool_roll = 0.2;
  tip.elbow_up = true;
  lcm.publish("RRR_PLANNER_GOAL", &tip);
  const LoopResult& r = app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }
  INFO(planner_summary_json(c, r, *app.planner_report()).dump());
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.planning.released_tick >= 500);
  CHECK(r.planning.goals_applied == 1);
  CHECK(r.planning.following_at_end);
  CHECK(app.planner_report()->cold_starts >= 1);  // the first solve after the trajectory had the arm
  const auto answers = col.answers("RRR_PLANNER_GOAL", 2);
  REQUIRE(answers.size() == 2);
  CHECK(answers[1].command_applied);
  const auto drawn = drawn_tip(r.final_state.q[0], r.final_state.q[1]);
  INFO("tip " << drawn[0] << ", " << drawn[1] << " m; q3 " << r.final_state.q[2]);
  CHECK(std::hypot(drawn[0] - 0.1, drawn[1] - 0.6) < 1e-3);
  CHECK(std::abs(r.final_state.q[2] - 0.2) < 1e-3);
}

TEST_CASE("a sphere that comes onto the arm stops it where it is: the plan it follows would hit it", "[planner][lcm]") {
  lcm::LCM lcm("memq://");
  Collector col;
  lcm.subscribe("RRR_STATUS", &Collector::on_status, &col);
  const LoopConfig c = planner_config(3.0);
  std::atomic<bool> stop{false};
  TraceWriter trace("planner_hold.csv", 1, 3);
  ControlApp app(c, &lcm, &trace);
  app.start(stop);
  while (app.ticks_done() < 800 && !app.done()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  // A sphere on the shoulder: every link capsule of the arm starts there, so
  // no plan can keep clear of it, and the plan being followed hits it.
  auto on_shoulder = spheres(1, {{0.0, 0.0, 0.0, 0.1}});
  lcm.publish("RRR_OBSTACLES", &on_shoulder);
  const LoopResult& r = app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }
  // Taken (spheres are the world, not a request), and the answer says the
  // goal in force has no room left: the drawing's arm at the goal overlaps it.
  REQUIRE(test::rrr_sampled_clearance(1.2, 1.9, 0.0, 0.0, 0.1) < 0.0);
  const auto answers = col.answers("RRR_OBSTACLES", 1);
  REQUIRE(answers.size() == 1);
  CHECK(answers[0].command_accepted);
  INFO(answers[0].reason);
  CHECK(answers[0].reason.find("taken, but the goal puts the arm") == 0);
  CHECK(answers[0].reason.find("the arm will stop short of its goal") != std::string::npos);
  REQUIRE(trace.close());
  const PlannerReport& p = *app.planner_report();
  INFO(planner_summary_json(c, r, p).dump());
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(p.obstacle_sets_taken == 1);
  CHECK(p.collision_holds >= 1);
  CHECK(r.planning.collision_holds >= 1);
  CHECK(r.planning.plans_followed >= 10);  // the first 0.8 s (16 solves)
  // Stopped short of the goal, at rest, q_d unchanged from the hold on: by
  // t = 1 s (the sphere came at 0.8 s, the solve at 0.85 s took it), where
  // the plan it followed (to 1.8 s) still moved.
  const double err = (r.final_state.q - Eigen::Vector3d(1.2, 1.9, 0.5)).cwiseAbs().maxCoeff();
  CHECK(err > 0.1);
  CHECK(r.final_state.qd.cwiseAbs().maxCoeff() < 1e-2);
  const auto rows = trace_rows("planner_hold.csv");
  REQUIRE(rows.size() == 3000);
  const auto& last = rows.back();
  const auto& at_1s = rows[1000];
  for (int j = 0; j < 3; ++j) {
    CHECK(last[2 + 9 + j] == at_1s[2 + 9 + j]);  // q_des: columns t, tick, q, qd, tau, then q_des
  }
}

TEST_CASE("with the planner off, planner goals and obstacles are refused with that reason, on their channels",
          "[planner][lcm]") {
  lcm::LCM lcm("memq://");
  Collector col;
  lcm.subscribe("RRR_STATUS", &Collector::on_status, &col);
  LoopConfig c = load_loop_config(RRR_CONFIG_DIR "/default.json");
  c.duration_s = 0.5;
  c.progress = false;
  c.offline = false;
  REQUIRE_FALSE(c.planner.enabled);
  std::atomic<bool> stop{false};
  ControlApp app(c, &lcm, nullptr);
  app.start(stop);
  while (app.ticks_done() < 100 && !app.done()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  auto goal = joint_goal(11, {0.3, 0.4, -0.5});
  lcm.publish("RRR_PLANNER_GOAL", &goal);
  auto one = spheres(12, {{0.5, 0.0, 0.0, 0.1}});
  lcm.publish("RRR_OBSTACLES", &one);
  app.wait();
  while (lcm.handleTimeout(50) > 0) {
  }
  for (const auto& [channel, seq] : {std::pair<std::string, std::int64_t>{"RRR_PLANNER_GOAL", 11}, {"RRR_OBSTACLES", 12}}) {
    const auto a = col.answers(channel, seq);
    INFO(channel);
    REQUIRE(a.size() == 1);
    CHECK_FALSE(a[0].command_accepted);
    CHECK(a[0].reason == "the planner is off (planner.enabled false)");
  }
  CHECK(app.counters().rejected == 2);
}
