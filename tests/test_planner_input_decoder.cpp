// The planner's LCM inputs (lcm_bridge/planner_input_decoder.hpp), decoded
// and validated before anything reaches the loop or the planner thread:
// planner_goal_t as a joint goal, the RRR's tip goal and the PUMA's pose
// goal (each checked against the test's own geometry: the RRR's drawing,
// core's forward kinematics for the PUMA), and obstacles_t; each class of
// bad input is refused with its reason, huge counts before decoding.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "lcm_bridge/planner_input_decoder.hpp"
#include "lcm_encode.hpp"
#include "rrr_msgs/obstacles_t.hpp"
#include "rrr_msgs/planner_goal_t.hpp"

using namespace rrr;

namespace {

using test::encode;

struct Arm {
  LoopConfig config;
  std::unique_ptr<ArmModel> model;
  explicit Arm(const std::string& file) : config(load_loop_config(file)), model(config.controller_arm_model()) {}
};

CommandVerdict decode(const Arm& a, const std::vector<std::uint8_t>& buf, LoopCommand& out, std::string& reason,
                      const JointVector* near = nullptr) {
  std::int64_t seq = -1;
  const JointVector q_near = near ? *near : a.config.planner.goal_q;
  return decode_planner_goal(buf.data(), static_cast<int>(buf.size()), a.config, *a.model, q_near, out, seq, reason);
}

rrr_msgs::planner_goal_t joint_goal(std::vector<double> q) {
  rrr_msgs::planner_goal_t g{};
  g.seq = 7;
  g.kind = rrr_msgs::planner_goal_t::JOINT;
  g.num_joints = static_cast<int>(q.size());
  g.q = q;
  return g;
}

rrr_msgs::planner_goal_t tip_goal(double x, double y, double roll, bool elbow_up) {
  rrr_msgs::planner_goal_t g{};
  g.seq = 8;
  g.kind = rrr_msgs::planner_goal_t::TIP;
  g.position[0] = x;
  g.position[1] = y;
  g.tool_roll = roll;
  g.elbow_up = elbow_up;
  return g;
}

rrr_msgs::obstacles_t spheres(int n) {
  rrr_msgs::obstacles_t o{};
  o.seq = 9;
  o.num_obstacles = n;
  for (int i = 0; i < n; ++i) {
    o.center.push_back({0.1 * i, 0.2, 0.0});
    o.radius.push_back(0.05 + 0.01 * i);
    o.velocity.push_back({0.0, -0.1 * i, 0.0});
  }
  return o;
}

const char* const kRrr = RRR_CONFIG_DIR "/rrr_planner.json";
const char* const kPuma = RRR_CONFIG_DIR "/puma560_planner.json";

}  // namespace

TEST_CASE("a joint goal within the limits is accepted as sent", "[lcm][planner_input]") {
  const Arm rrr(kRrr);
  LoopCommand out;
  std::string reason;
  REQUIRE(decode(rrr, encode(joint_goal({0.3, -0.4, 1.0})), out, reason) == CommandVerdict::kAccepted);
  CHECK(out.kind == LoopCommand::kPlannerGoal);
  CHECK(out.seq == 7);
  CHECK(out.waypoints[0].q == Vector3(0.3, -0.4, 1.0));
}

TEST_CASE("the RRR's tip goal puts the drawn tip at the point, elbow up and down", "[lcm][planner_input]") {
  const Arm rrr(kRrr);
  for (bool up : {true, false}) {
    LoopCommand out;
    std::string reason;
    REQUIRE(decode(rrr, encode(tip_goal(0.1, 0.6, 0.2, up)), out, reason) == CommandVerdict::kAccepted);
    const JointVector& q = out.waypoints[0].q;
    // The tests' drawing: shoulder-elbow 0.4 m, elbow-tip 0.35 m, q2 absolute.
    const double x = 0.4 * std::cos(q[0]) + 0.35 * std::cos(q[1]), y = 0.4 * std::sin(q[0]) + 0.35 * std::sin(q[1]);
    INFO("elbow up " << up << ": q " << q.transpose());
    CHECK(std::hypot(x - 0.1, y - 0.6) < 1e-12);
    CHECK(q[2] == 0.2);
    // Elbow up (controller/task_space_goal.hpp): the forearm turns clockwise
    // from the upper arm, their cross product negative.
    const double ex = std::cos(q[0]), ey = std::sin(q[0]), fx = std::cos(q[1]), fy = std::sin(q[1]);
    CHECK(((ex * fy - ey * fx) < 0) == up);
  }
}

TEST_CASE("a tip whose closed-form angles fall outside the limits is reached a turn of 2 pi further",
          "[lcm][planner_input]") {
  // Tip (-0.5, -0.05) m, elbow down: the closed form gives q1 = -3.81 rad,
  // below the -3.2 limit; q1 + 2 pi = 2.48 rad (q2 absolute, each turned on its own).
  const Arm rrr(kRrr);
  LoopCommand out;
  std::string reason;
  REQUIRE(decode(rrr, encode(tip_goal(-0.5, -0.05, 0.0, false)), out, reason) == CommandVerdict::kAccepted);
  const JointVector& q = out.waypoints[0].q;
  INFO("q " << q.transpose());
  for (int j = 0; j < 2; ++j) CHECK(std::abs(q[j]) <= 3.2);
  const double x = 0.4 * std::cos(q[0]) + 0.35 * std::cos(q[1]), y = 0.4 * std::sin(q[0]) + 0.35 * std::sin(q[1]);
  CHECK(std::hypot(x + 0.5, y + 0.05) < 1e-12);
  const double ex = std::cos(q[0]), ey = std::sin(q[0]), fx = std::cos(q[1]), fy = std::sin(q[1]);
  CHECK((ex * fy - ey * fx) > 0);  // elbow down: the forearm turns counter-clockwise
}

TEST_CASE("the PUMA's pose goal is the joints nearest the current goal that reach it", "[lcm][planner_input]") {
  const Arm puma(kPuma);
  const JointVector q_ref = (JointVector(6) << 0.4, -0.6, 0.5, 0.3, -0.7, 0.2).finished();
  const TipPose pose = puma.model->tip_pose(q_ref);
  const Matrix3 R = pose.orientation.toRotationMatrix();
  rrr_msgs::planner_goal_t g{};
  g.seq = 3;
  g.kind = rrr_msgs::planner_goal_t::POSE;
  for (int i = 0; i < 3; ++i) g.position[i] = pose.position[i];
  // R = Rz(yaw) Ry(pitch) Rx(roll): the test's own extraction.
  g.rpy[0] = std::atan2(R(2, 1), R(2, 2));
  g.rpy[1] = -std::asin(R(2, 0));
  g.rpy[2] = std::atan2(R(1, 0), R(0, 0));
  LoopCommand out;
  std::string reason;
  const JointVector near = q_ref + JointVector::Constant(6, 0.05);
  REQUIRE(decode(puma, encode(g), out, reason, &near) == CommandVerdict::kAccepted);
  const JointVector& q = out.waypoints[0].q;
  INFO("q " << q.transpose());
  CHECK((q - q_ref).cwiseAbs().maxCoeff() < 1e-9);  // of its up to 8 solutions, the one near the seed
  const TipPose reached = puma.model->tip_pose(q);
  CHECK((reached.position - pose.position).norm() < 1e-9);
  CHECK(reached.orientation.angularDistance(pose.orientation) < 1e-9);
}

TEST_CASE("each class of bad planner goal is refused with its reason", "[lcm][planner_input]") {
  const Arm rrr(kRrr), puma(kPuma);
  rrr_msgs::planner_goal_t puma_tip = tip_goal(0.3, 0.2, 0.0, true);
  rrr_msgs::planner_goal_t rrr_pose{};
  rrr_pose.kind = rrr_msgs::planner_goal_t::POSE;
  rrr_pose.position[0] = 0.5;
  rrr_msgs::planner_goal_t off_plane = tip_goal(0.3, 0.2, 0.0, true);
  off_plane.position[2] = 0.1;
  rrr_msgs::planner_goal_t tip_with_joints = tip_goal(0.3, 0.2, 0.0, true);
  tip_with_joints.num_joints = 3;
  tip_with_joints.q = {0, 0, 0};
  rrr_msgs::planner_goal_t unknown = joint_goal({0, 0, 0});
  unknown.kind = 9;
  rrr_msgs::planner_goal_t nan_roll = tip_goal(0.3, 0.2, std::nan(""), true);
  const struct {
    const char* what;
    const Arm* arm;
    rrr_msgs::planner_goal_t goal;
    const char* reason;
  } cases[] = {
      {"wrong joint count", &rrr, joint_goal({0.1, 0.2}), "num_joints 2, but the arm has 3 joints"},
      {"NaN joint", &rrr, joint_goal({0.1, std::nan(""), 0.0}), "q[1] is not finite"},
      {"out of limits", &rrr, joint_goal({0.1, 0.2, 7.0}), "q[2] = 7.000000 rad outside the joint limits [-6.300000, 6.300000]"},
      {"unknown kind", &rrr, unknown, "unknown planner goal kind 9"},
      {"tip out of reach", &rrr, tip_goal(0.9, 0.0, 0.0, true), "TIP: "},
      {"tip off the plane", &rrr, off_plane, "position[2] must be 0"},
      {"tip with joints", &rrr, tip_with_joints, "a TIP goal carries no joints"},
      {"tip roll NaN", &rrr, nan_roll, "TIP: position and tool_roll must be finite"},
      {"a tip for the PUMA", &puma, puma_tip, "a tip goal is for the rrr arm"},
      {"a pose for the RRR", &rrr, rrr_pose, "a pose goal is for a chain arm"},
  };
  for (const auto& c : cases) {
    LoopCommand out;
    std::string reason;
    INFO(c.what << ": " << reason);
    CHECK(decode(*c.arm, encode(c.goal), out, reason) == CommandVerdict::kRejected);
    INFO(reason);
    CHECK(reason.find(c.reason) != std::string::npos);
  }
}

TEST_CASE("a malformed planner goal is malformed, and a huge joint count is refused before decoding",
          "[lcm][planner_input]") {
  const Arm rrr(kRrr);
  LoopCommand out;
  std::string reason;
  auto buf = encode(joint_goal({0.1, 0.2, 0.3}));
  const std::vector<std::uint8_t> truncated(buf.begin(), buf.end() - 4);
  CHECK(decode(rrr, truncated, out, reason) == CommandVerdict::kMalformed);
  CHECK(reason.find("truncated") != std::string::npos);
  CHECK(decode(rrr, encode(spheres(1)), out, reason) == CommandVerdict::kMalformed);
  CHECK(reason == "malformed: fingerprint is not rrr_msgs.planner_goal_t");
  // num_joints sits after fingerprint (8), utime (8), seq (8), kind (1).
  buf[25] = 0x7f;
  buf[26] = buf[27] = buf[28] = 0xff;
  CHECK(decode(rrr, buf, out, reason) == CommandVerdict::kRejected);
  CHECK(reason.find("num_joints 2147483647 outside") != std::string::npos);
  CHECK(planner_input_seq(buf.data(), static_cast<int>(buf.size())) == 7);
  CHECK(planner_input_seq(buf.data(), 10) == -1);
}

TEST_CASE("obstacles: a valid set is taken as sent, and too many, NaN, a radius of 0, huge counts and truncation are "
          "refused with the reason",
          "[lcm][planner_input]") {
  std::vector<planner::SphereObstacle> out;
  std::int64_t seq = -1;
  std::string reason;
  auto run = [&](const std::vector<std::uint8_t>& b, int slots = 3) {
    return decode_obstacles(b.data(), static_cast<int>(b.size()), slots, out, seq, reason);
  };
  REQUIRE(run(encode(spheres(3))) == CommandVerdict::kAccepted);
  CHECK(seq == 9);
  REQUIRE(out.size() == 3);
  CHECK(out[2].center == Eigen::Vector3d(0.2, 0.2, 0.0));
  CHECK(out[2].radius == 0.07);
  CHECK(out[2].velocity == Eigen::Vector3d(0.0, -0.2, 0.0));
  REQUIRE(run(encode(spheres(0))) == CommandVerdict::kAccepted);
  CHECK(out.empty());

  CHECK(run(encode(spheres(4))) == CommandVerdict::kRejected);
  CHECK(reason.find("num_obstacles 4 outside 0..3") != std::string::npos);
  CHECK(run(encode(spheres(4)), 4) == CommandVerdict::kAccepted);
  auto nan_centre = spheres(2);
  nan_centre.center[1][2] = std::nan("");
  CHECK(run(encode(nan_centre)) == CommandVerdict::kRejected);
  CHECK(reason == "obstacle 1: the centre must be finite (m)");
  auto zero_radius = spheres(1);
  zero_radius.radius[0] = 0.0;
  CHECK(run(encode(zero_radius)) == CommandVerdict::kRejected);
  CHECK(reason == "obstacle 0: the radius must be finite and > 0 m");
  auto huge = spheres(1);
  huge.radius[0] = 11.0;
  CHECK(run(encode(huge)) == CommandVerdict::kRejected);
  CHECK(reason == "obstacle 0: the radius must be at most 10.000000 m");
  auto far = spheres(1);
  far.center[0][0] = 1e300;
  CHECK(run(encode(far)) == CommandVerdict::kRejected);
  CHECK(reason == "obstacle 0: the centre must be within 100.000000 m of the base");
  auto fast = spheres(1);
  fast.velocity[0] = {8.0, 8.0, 0.0};
  CHECK(run(encode(fast)) == CommandVerdict::kRejected);
  CHECK(reason == "obstacle 0: the speed must be at most 10.000000 m/s");
  auto inf_velocity = spheres(1);
  inf_velocity.velocity[0][0] = INFINITY;
  CHECK(run(encode(inf_velocity)) == CommandVerdict::kRejected);
  CHECK(reason == "obstacle 0: the velocity must be finite (m/s)");
  auto buf = encode(spheres(2));
  const std::vector<std::uint8_t> truncated(buf.begin(), buf.end() - 8);
  CHECK(run(truncated) == CommandVerdict::kMalformed);
  // num_obstacles sits after fingerprint (8), utime (8), seq (8).
  buf[24] = 0x7f;
  buf[25] = buf[26] = buf[27] = 0xff;
  CHECK(run(buf) == CommandVerdict::kRejected);
  CHECK(reason.find("num_obstacles 2147483647 outside") != std::string::npos);
  CHECK(run(encode(joint_goal({0, 0, 0}))) == CommandVerdict::kMalformed);
}
