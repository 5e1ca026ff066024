// LCM messages: encode/decode round trip of every type, fingerprint mismatch
// detection, and the command decoder/validator on good and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "lcm_bridge/command_decoder.hpp"
#include "lcm_bridge/message_mapping.hpp"
#include "lcm_encode.hpp"
#include "rrr_msgs/arm_state_batch_t.hpp"
#include "rrr_msgs/command_t.hpp"
#include "rrr_msgs/parameter_estimate_t.hpp"
#include "rrr_msgs/status_t.hpp"

using namespace rrr;

namespace {

using test::encode;

template <typename M>
M round_trip(const M& m) {
  const auto buf = encode(m);
  M out;
  REQUIRE(out.decode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  return out;
}

rrr_msgs::command_t trajectory_command(int n) {
  rrr_msgs::command_t c;
  c.utime = 1;
  c.seq = 42;
  c.kind = rrr_msgs::command_t::TRAJECTORY;
  c.num_waypoints = n;
  c.num_joints = 3;
  c.q.assign(n, std::vector<double>{0.1, -0.2, 0.3});
  c.duration.assign(n, 1.5);
  return c;
}

CommandVerdict decode(const std::vector<std::uint8_t>& buf, LoopCommand& out, bool& estop, std::string& reason) {
  std::int64_t seq = -1;
  return decode_command(buf.data(), static_cast<int>(buf.size()), JointLimits{}, out, estop, seq, reason);
}

}  // namespace

TEST_CASE("every field of every message type survives mapping and an encode/decode round trip", "[lcm]") {
  // Every field gets a value of its own, different per joint, so a field
  // mapped from the wrong source or joint, or dropped, shows.
  // Six joints (the PUMA's), so an array cut to 3 or a wrong count shows.
  TickSample s;
  s.tick = 7;
  s.t = 0.007;
  s.utime = 123456789;
  s.joints = 6;
  for (int i = 0; i < 6; ++i) {
    s.q[i] = 0.1 + i;
    s.qd[i] = 0.2 + 10 * i;
    s.qdd[i] = 0.3 + 100 * i;
    s.q_d[i] = 0.4 + 1000 * i;
    s.qd_d[i] = 0.5 + 1e4 * i;
    s.qdd_d[i] = 0.6 + 1e5 * i;
    s.tau_cmd[i] = 0.7 + 1e6 * i;
    s.tau[i] = 0.8 + 1e7 * i;
    s.error[i] = 0.9 + 1e8 * i;
    s.q_true[i] = 0.15 + 2 * i;
    s.qd_true[i] = 0.25 + 20 * i;
    s.theta[i] = 0.35 + 3 * i;
    s.thetad[i] = 0.45 + 30 * i;
    s.sliding[i] = 0.55 + 40 * i;
    s.disturbance[i] = 0.65 + 50 * i;
    s.disturbance_true[i] = 0.75 + 60 * i;
  }
  s.motors = 6;
  s.sliding_joints = 6;
  s.observer_joints = 6;
  for (int i = 0; i < 3; ++i) s.tip_position[i] = 0.4 - 0.3 * i;
  for (int i = 0; i < 4; ++i) s.tip_orientation[i] = 0.1 + 0.2 * i;
  s.wake_latency_ns = 51234;
  s.compute_ns = 9876;
  s.overruns = 11;
  s.dropped = 12;
  s.steps = 13;
  s.rhs_evals = 14;
  s.safe_stop = true;
  // The drawing's points: 8 at q_true and 5 at q (any counts map through), each coordinate distinct.
  TickFrames frames;
  frames.at_true.count = 8;
  frames.measured.count = 5;
  for (int k = 0; k < kMaxFrameOrigins; ++k) {
    frames.at_true.p[k] = Eigen::Vector3d(1 + k, 10 + k, 100 + k);
    frames.measured.p[k] = Eigen::Vector3d(-1 - k, -10 - k, -100 - k);
  }
  for (int i = 0; i < 3; ++i) frames.tip_position_des[i] = 0.7 + 0.01 * i;
  const auto m = round_trip(to_state_message(s, frames));
  REQUIRE(m.num_frames == 8);
  REQUIRE(m.num_frames_measured == 5);
  REQUIRE(m.frame_origins.size() == 8);
  REQUIRE(m.frame_origins_measured.size() == 5);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 3; ++j) CHECK(m.frame_origins[k][j] == frames.at_true.p[k][j]);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 3; ++j) CHECK(m.frame_origins_measured[k][j] == frames.measured.p[k][j]);
  for (int i = 0; i < 3; ++i) CHECK(m.tip_position_des[i] == frames.tip_position_des[i]);
  // Without frames (the one-argument form): none, and no desired tip.
  const auto bare = round_trip(to_state_message(s));
  CHECK(bare.num_frames == 0);
  CHECK(bare.num_frames_measured == 0);
  CHECK(std::isnan(bare.tip_position_des[0]));
  CHECK(m.utime == 123456789);
  CHECK(m.tick == 7);
  CHECK(m.t == 0.007);
  REQUIRE(m.num_joints == 6);
  REQUIRE(m.num_motors == 6);
  REQUIRE(m.num_sliding == 6);
  REQUIRE(m.num_disturbance == 6);
  for (const auto* v : {&m.q, &m.qd, &m.q_true, &m.qd_true, &m.qdd, &m.q_des, &m.qd_des, &m.qdd_des, &m.tau_cmd,
                        &m.tau, &m.error, &m.theta, &m.thetad, &m.sliding, &m.disturbance, &m.disturbance_true}) {
    CHECK(v->size() == 6);
  }
  for (int i = 0; i < 6; ++i) {
    INFO("joint " << i);
    CHECK(m.q[i] == s.q[i]);
    CHECK(m.qd[i] == s.qd[i]);
    CHECK(m.qdd[i] == s.qdd[i]);
    CHECK(m.q_des[i] == s.q_d[i]);
    CHECK(m.qd_des[i] == s.qd_d[i]);
    CHECK(m.qdd_des[i] == s.qdd_d[i]);
    CHECK(m.tau_cmd[i] == s.tau_cmd[i]);
    CHECK(m.tau[i] == s.tau[i]);
    CHECK(m.error[i] == s.error[i]);
    CHECK(m.q_true[i] == s.q_true[i]);
    CHECK(m.qd_true[i] == s.qd_true[i]);
    CHECK(m.sliding[i] == s.sliding[i]);
    CHECK(m.disturbance[i] == s.disturbance[i]);
    CHECK(m.disturbance_true[i] == s.disturbance_true[i]);
    CHECK(m.theta[i] == s.theta[i]);
    CHECK(m.thetad[i] == s.thetad[i]);
  }
  for (int i = 0; i < 3; ++i) CHECK(m.tip_position[i] == s.tip_position[i]);
  for (int i = 0; i < 4; ++i) CHECK(m.tip_orientation[i] == s.tip_orientation[i]);
  CHECK(m.safe_stop);

  const auto timing = round_trip(to_timing_message(s, 1e-3));
  CHECK(timing.utime == 123456789);
  CHECK(timing.tick == 7);
  CHECK(timing.period_us == 1000.0);
  CHECK(timing.wake_latency_us == Approx(51.234).epsilon(1e-15));
  CHECK(timing.compute_us == Approx(9.876).epsilon(1e-15));
  CHECK(timing.overruns == 11);
  CHECK(timing.telemetry_dropped == 12);
  CHECK(timing.integrator_steps == 13);
  CHECK(timing.rhs_evals == 14);

  rrr_msgs::arm_state_batch_t batch;
  batch.utime = 5;
  batch.count = 3;
  for (int k = 0; k < 3; ++k) {
    TickSample sk = s;
    sk.tick = 7 + k;
    sk.q[1] = -1.0 * k;
    batch.samples.push_back(to_state_message(sk));
  }
  const auto batch2 = round_trip(batch);
  CHECK(batch2.utime == 5);
  REQUIRE(batch2.count == 3);
  for (int k = 0; k < 3; ++k) {
    CHECK(batch2.samples[k].tick == 7 + k);
    CHECK(batch2.samples[k].q[1] == -1.0 * k);
    CHECK(batch2.samples[k].q[2] == s.q[2]);
  }

  auto cmd_in = trajectory_command(2);
  CHECK(round_trip(cmd_in).num_joints == 3);
  cmd_in.q[1] = {0.7, -0.8, 0.9};
  cmd_in.duration[1] = 2.5;
  const auto cmd = round_trip(cmd_in);
  CHECK(cmd.utime == 1);
  CHECK(cmd.seq == 42);
  CHECK(int{cmd.kind} == int{rrr_msgs::command_t::TRAJECTORY});
  REQUIRE(cmd.num_waypoints == 2);
  CHECK(cmd.q[0] == std::vector<double>{0.1, -0.2, 0.3});
  CHECK(cmd.q[1] == std::vector<double>{0.7, -0.8, 0.9});
  CHECK(cmd.duration == std::vector<double>{1.5, 2.5});

  rrr_msgs::status_t st{};
  st.utime = 21;
  st.tick = 22;
  st.mode = rrr_msgs::status_t::FAULT;
  st.fault = "joint 2 velocity above qd_max";
  st.command_seq = 23;
  st.command_accepted = true;
  st.reason = "why";
  st.commands_accepted = 24;
  st.commands_rejected = 25;
  st.malformed_messages = 26;
  st.commands_not_applied = 27;
  st.telemetry_dropped = 28;
  st.events_dropped = 29;
  st.parameters_dropped = 36;
  st.telemetry_published = 35;
  st.telemetry_publish_failures = 30;
  st.status_publish_failures = 31;
  st.receive_errors = 32;
  st.trace_write_errors = 33;
  st.trace_missing_rows = 34;
  const auto st2 = round_trip(st);
  CHECK(st2.utime == 21);
  CHECK(st2.tick == 22);
  CHECK(int{st2.mode} == int{rrr_msgs::status_t::FAULT});
  CHECK(st2.fault == st.fault);
  CHECK(st2.command_seq == 23);
  CHECK(st2.command_accepted);
  CHECK(st2.reason == "why");
  CHECK(st2.commands_accepted == 24);
  CHECK(st2.commands_rejected == 25);
  CHECK(st2.malformed_messages == 26);
  CHECK(st2.commands_not_applied == 27);
  CHECK(st2.telemetry_dropped == 28);
  CHECK(st2.events_dropped == 29);
  CHECK(st2.parameters_dropped == 36);
  CHECK(st2.telemetry_published == 35);
  CHECK(st2.telemetry_publish_failures == 30);
  CHECK(st2.status_publish_failures == 31);
  CHECK(st2.receive_errors == 32);
  CHECK(st2.trace_write_errors == 33);
  CHECK(st2.trace_missing_rows == 34);
}

TEST_CASE("every field of the parameter estimate survives an encode/decode round trip, NaN truth included", "[lcm]") {
  rrr_msgs::parameter_estimate_t m;
  m.utime = 41;
  m.tick = 42;
  m.t = 0.042;
  m.run_ended = true;
  m.num_parameters = 3;
  m.names = {"m_1 [kg]", "mr_x_1 [kg m]", "Ixx_1 [kg m^2]"};
  m.theta_hat = {1.5, -0.25, 0.125};
  m.theta_start = {1.0, 0.0, 0.1};
  m.theta_true = {2.0, std::nan(""), 0.2};
  m.truth_note = "a note";
  m.gamma = {5000.0, 100.0, 0.0};
  m.projection_ticks = 43;
  m.projected_constraints = 44;
  const auto r = round_trip(m);
  CHECK(r.utime == 41);
  CHECK(r.tick == 42);
  CHECK(r.t == 0.042);
  CHECK(r.run_ended);
  CHECK(r.num_parameters == 3);
  CHECK(r.names == m.names);
  CHECK(r.theta_hat == m.theta_hat);
  CHECK(r.theta_start == m.theta_start);
  CHECK(r.theta_true[0] == 2.0);
  CHECK(std::isnan(r.theta_true[1]));
  CHECK(r.theta_true[2] == 0.2);
  CHECK(r.truth_note == "a note");
  CHECK(r.gamma == m.gamma);
  CHECK(r.projection_ticks == 43);
  CHECK(r.projected_constraints == 44);
  // A state message's bytes are not a parameter estimate.
  const auto buf = encode(to_state_message(TickSample{}));
  rrr_msgs::parameter_estimate_t p;
  CHECK(p.decode(buf.data(), 0, static_cast<int>(buf.size())) < 0);
}

TEST_CASE("decoding bytes of one type as another fails on the fingerprint", "[lcm]") {
  const auto buf = encode(to_state_message(TickSample{}));
  rrr_msgs::command_t c;
  CHECK(c.decode(buf.data(), 0, static_cast<int>(buf.size())) < 0);
  rrr_msgs::status_t st;
  CHECK(st.decode(buf.data(), 0, static_cast<int>(buf.size())) < 0);
}

TEST_CASE("a valid trajectory command is accepted as sent", "[lcm][command]") {
  LoopCommand out;
  bool estop = true;
  std::string reason;
  REQUIRE(decode(encode(trajectory_command(3)), out, estop, reason) == CommandVerdict::kAccepted);
  CHECK_FALSE(estop);
  CHECK(out.kind == LoopCommand::kTrajectory);
  CHECK(out.seq == 42);
  CHECK(out.num_waypoints == 3);
  CHECK(out.waypoints[2].q == Vector3(0.1, -0.2, 0.3));
  CHECK(out.waypoints[2].duration == 1.5);
}

TEST_CASE("each class of invalid command is rejected with its reason", "[lcm][command]") {
  const struct {
    const char* what;
    void (*mutate)(rrr_msgs::command_t&);
    const char* reason;
  } cases[] = {
      {"NaN goal", [](rrr_msgs::command_t& c) { c.q[0][1] = std::nan(""); }, "q[1] is not finite"},
      {"out of limits", [](rrr_msgs::command_t& c) { c.q[1][0] = 100.0; }, "outside the joint limits"},
      {"zero duration", [](rrr_msgs::command_t& c) { c.duration[0] = 0.0; }, "duration must be finite"},
      {"negative duration", [](rrr_msgs::command_t& c) { c.duration[1] = -1.0; }, "duration must be finite"},
      {"infinite duration", [](rrr_msgs::command_t& c) { c.duration[1] = INFINITY; }, "duration must be finite"},
      {"unknown kind", [](rrr_msgs::command_t& c) { c.kind = 9; }, "unknown command kind 9"},
      {"no waypoints", [](rrr_msgs::command_t& c) {
         c.num_waypoints = 0;
         c.q.clear();
         c.duration.clear();
       }, "at least one waypoint"},
      {"hold with waypoints", [](rrr_msgs::command_t& c) { c.kind = rrr_msgs::command_t::HOLD; }, "only TRAJECTORY"},
  };
  for (const auto& c : cases) {
    auto cmd = trajectory_command(2);
    c.mutate(cmd);
    LoopCommand out;
    bool estop = false;
    std::string reason;
    INFO(c.what);
    CHECK(decode(encode(cmd), out, estop, reason) == CommandVerdict::kRejected);
    CHECK(reason.find(c.reason) != std::string::npos);
  }
}

TEST_CASE("a huge waypoint count is rejected before decoding", "[lcm][command]") {
  auto buf = encode(trajectory_command(1));
  // num_waypoints sits after fingerprint (8), utime (8), seq (8), kind (1).
  buf[25] = 0x7f;
  buf[26] = buf[27] = buf[28] = 0xff;
  LoopCommand out;
  bool estop = false;
  std::string reason;
  CHECK(decode(buf, out, estop, reason) == CommandVerdict::kRejected);
  CHECK(reason.find("num_waypoints 2147483647 outside") != std::string::npos);
  buf[25] = 0xff;  // negative
  CHECK(decode(buf, out, estop, reason) == CommandVerdict::kRejected);
}

TEST_CASE("truncated messages and wrong fingerprints are malformed", "[lcm][command]") {
  LoopCommand out;
  bool estop = false;
  std::string reason;
  auto buf = encode(trajectory_command(2));
  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{29}, buf.size() - 1}) {
    const std::vector<std::uint8_t> part(buf.begin(), buf.begin() + static_cast<long>(cut));
    INFO("cut at " << cut);
    CHECK(decode(part, out, estop, reason) == CommandVerdict::kMalformed);
    CHECK(reason.rfind("malformed", 0) == 0);
  }
  CHECK(decode(encode(to_state_message(TickSample{})), out, estop, reason) == CommandVerdict::kMalformed);
  CHECK(reason.find("fingerprint") != std::string::npos);
}

TEST_CASE("an emergency stop is accepted whatever else it carries", "[lcm][command]") {
  auto cmd = trajectory_command(1);
  cmd.kind = rrr_msgs::command_t::EMERGENCY_STOP;
  cmd.q[0][0] = std::nan("");  // garbage in the rest of the message does not matter
  LoopCommand out;
  bool estop = false;
  std::string reason;
  CHECK(decode(encode(cmd), out, estop, reason) == CommandVerdict::kAccepted);
  CHECK(estop);
}

TEST_CASE("a trajectory for another number of joints is rejected: one for the arm's six is taken in order",
          "[lcm][command]") {
  LoopCommand out;
  bool estop = false;
  std::string reason;
  std::int64_t seq = -1;
  // Three-joint goals sent to the RRR arm's decoder but labelled as six: rejected, seq known.
  auto six = trajectory_command(1);
  six.num_joints = 6;
  six.q = {{0.1, -0.2, 0.3, 0.4, -0.5, 0.6}};
  auto buf = encode(six);
  CHECK(decode_command(buf.data(), static_cast<int>(buf.size()), JointLimits{}, out, estop, seq, reason) ==
        CommandVerdict::kRejected);
  CHECK(reason.find("num_joints 6, but the arm has 3 joints") != std::string::npos);
  CHECK(seq == 42);
  // The same message to an arm of six joints (the PUMA's limits): accepted, every goal in its place.
  JointLimits puma;
  puma.tau_max = JointVector::Constant(6, 50.0);
  puma.q_min = JointVector::Constant(6, -3.0);
  puma.q_max = JointVector::Constant(6, 3.0);
  puma.qd_max = JointVector::Constant(6, 5.0);
  REQUIRE(decode_command(buf.data(), static_cast<int>(buf.size()), puma, out, estop, seq, reason) ==
          CommandVerdict::kAccepted);
  REQUIRE(out.waypoints[0].q.size() == 6);
  JointVector expected(6);
  expected << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  CHECK(out.waypoints[0].q == expected);
  // A joint count beyond any arm is refused from the header, before decoding.
  auto huge = encode(trajectory_command(1));
  huge[29] = 0x00;
  huge[30] = 0x10;  // num_joints = 0x00100000...
  CHECK(decode(huge, out, estop, reason) == CommandVerdict::kRejected);
  CHECK(reason.find("outside 0.." + std::to_string(kMaxJoints)) != std::string::npos);
  // HOLD needs no joints.
  auto hold = trajectory_command(0);
  hold.kind = rrr_msgs::command_t::HOLD;
  hold.num_joints = 0;
  CHECK(decode(encode(hold), out, estop, reason) == CommandVerdict::kAccepted);
}
