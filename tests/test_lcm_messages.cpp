// LCM messages: encode/decode round trip of every type, fingerprint mismatch
// detection, and the command decoder/validator on good and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "app/lcm_bridge.hpp"

using namespace rrr;

namespace {

template <typename M>
std::vector<std::uint8_t> encode(const M& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  return buf;
}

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
  c.q.assign(n, std::vector<double>{0.1, -0.2, 0.3});
  c.duration.assign(n, 1.5);
  return c;
}

CommandVerdict decode(const std::vector<std::uint8_t>& buf, LoopCommand& out, bool& estop, std::string& reason) {
  std::int64_t seq = -1;
  return decode_command(buf.data(), static_cast<int>(buf.size()), JointLimits{}, out, estop, seq, reason);
}

}  // namespace

TEST_CASE("every message type survives an encode/decode round trip", "[lcm]") {
  TickSample s;
  s.tick = 7;
  s.t = 0.007;
  s.utime = 123456789;
  for (int i = 0; i < 3; ++i) {
    s.q[i] = 0.1 * i;
    s.qd[i] = -0.2 * i;
    s.qdd[i] = 3.0 * i;
    s.q_d[i] = 0.5 + i;
    s.qd_d[i] = 1.5;
    s.qdd_d[i] = -2.5;
    s.tau_cmd[i] = 9.0;
    s.tau[i] = 8.0;
    s.error[i] = 1e-7 * i;
  }
  s.tip[0] = 0.4;
  s.tip[1] = -0.3;
  s.wake_latency_ns = 51234;
  s.compute_ns = 9876;
  const auto state = to_state_message(s);
  const auto state2 = round_trip(state);
  CHECK(state2.tick == 7);
  CHECK(state2.q[2] == 0.2);
  CHECK(state2.tip[1] == -0.3);
  CHECK(state2.q_des[1] == 1.5);
  CHECK(state2.error[2] == 2e-7);
  const auto timing = round_trip(to_timing_message(s, 1e-3));
  CHECK(timing.period_us == 1000.0);
  CHECK(timing.wake_latency_us == Approx(51.234));
  rrr_msgs::arm_state_batch_t batch;
  batch.utime = 5;
  batch.count = 3;
  batch.samples.assign(3, state);
  CHECK(round_trip(batch).samples[2].qd[1] == -0.2);
  const auto cmd = round_trip(trajectory_command(2));
  CHECK(cmd.q[1][2] == 0.3);
  rrr_msgs::status_t st{};
  st.mode = rrr_msgs::status_t::FAULT;
  st.fault = "joint 2 velocity above qd_max";
  st.reason = "";
  CHECK(round_trip(st).fault == st.fault);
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
