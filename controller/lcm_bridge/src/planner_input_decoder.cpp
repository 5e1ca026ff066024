#include "lcm_bridge/planner_input_decoder.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "lcm_wire.hpp"
#include "loop/task_goal.hpp"
#include "rrr_msgs/obstacles_t.hpp"
#include "rrr_msgs/planner_goal_t.hpp"

namespace rrr {
namespace {

using lcm_wire::be32;
using lcm_wire::be64;

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

std::string joint_text(int j, double q) { return "q[" + std::to_string(j) + "] = " + std::to_string(q) + " rad"; }

}  // namespace

std::int64_t planner_input_seq(const void* data, int size) noexcept {
  return data && size >= 24 ? be64(static_cast<const std::uint8_t*>(data) + 16) : -1;
}

CommandVerdict decode_planner_goal(const void* data, int size, const LoopConfig& c, const ArmModel& arm,
                                   const JointVector& q_near, LoopCommand& out, std::int64_t& seq,
                                   std::string& reason) noexcept {
  seq = -1;
  try {
    // Header: fingerprint (8), utime (8), seq (8), kind (1), num_joints (4).
    constexpr int kHeader = 8 + 8 + 8 + 1 + 4;
    const auto* p = static_cast<const std::uint8_t*>(data);
    if (!data || size < kHeader) {
      reason = "malformed: " + std::to_string(size) + " bytes is shorter than a planner_goal_t header";
      return CommandVerdict::kMalformed;
    }
    if (be64(p) != rrr_msgs::planner_goal_t::getHash()) {
      reason = "malformed: fingerprint is not rrr_msgs.planner_goal_t";
      return CommandVerdict::kMalformed;
    }
    seq = be64(p + 16);
    const std::int32_t joints = be32(p + 25);
    if (joints < 0 || joints > kMaxJoints) {
      reason = "num_joints " + std::to_string(joints) + " outside 0.." + std::to_string(kMaxJoints);
      return CommandVerdict::kRejected;
    }
    rrr_msgs::planner_goal_t msg;
    if (msg.decode(data, 0, size) < 0) {
      reason = "malformed: truncated or inconsistent planner_goal_t (" + std::to_string(size) + " bytes)";
      return CommandVerdict::kMalformed;
    }
    const int n = c.dof();
    out = LoopCommand{};
    out.kind = LoopCommand::kPlannerGoal;
    out.seq = msg.seq;
    out.num_waypoints = 1;
    JointVector goal(n);
    switch (msg.kind) {
      case rrr_msgs::planner_goal_t::JOINT: {
        if (joints != n) {
          reason = "num_joints " + std::to_string(joints) + ", but the arm has " + std::to_string(n) + " joints";
          return CommandVerdict::kRejected;
        }
        for (int j = 0; j < n; ++j) {
          const double q = msg.q[j];
          if (!std::isfinite(q)) {
            reason = "q[" + std::to_string(j) + "] is not finite";
            return CommandVerdict::kRejected;
          }
          if (q < c.limits.q_min[j] || q > c.limits.q_max[j]) {
            reason = joint_text(j, q) + " outside the joint limits [" + std::to_string(c.limits.q_min[j]) + ", " +
                     std::to_string(c.limits.q_max[j]) + "]";
            return CommandVerdict::kRejected;
          }
          goal[j] = q;
        }
        break;
      }
      case rrr_msgs::planner_goal_t::TIP: {
        if (joints != 0) {
          reason = "a TIP goal carries no joints (num_joints " + std::to_string(joints) + ")";
          return CommandVerdict::kRejected;
        }
        if (!all_finite(msg.position, 3) || !std::isfinite(msg.tool_roll)) {
          reason = "TIP: position and tool_roll must be finite";
          return CommandVerdict::kRejected;
        }
        if (msg.position[2] != 0.0) {
          reason = "TIP: position[2] must be 0 (the rrr arm moves in the plane z = 0)";
          return CommandVerdict::kRejected;
        }
        TaskSpaceGoal t;
        t.x = msg.position[0];
        t.y = msg.position[1];
        t.q3 = msg.tool_roll;
        t.elbow = msg.elbow_up ? Elbow::kUp : Elbow::kDown;
        std::string error;
        const auto q = solve_tip_goal(c, t, error);
        if (!q) {
          reason = "TIP: " + error;
          return CommandVerdict::kRejected;
        }
        goal = *q;
        break;
      }
      case rrr_msgs::planner_goal_t::POSE: {
        if (joints != 0) {
          reason = "a POSE goal carries no joints (num_joints " + std::to_string(joints) + ")";
          return CommandVerdict::kRejected;
        }
        if (!all_finite(msg.position, 3) || !all_finite(msg.rpy, 3)) {
          reason = "POSE: position and rpy must be finite";
          return CommandVerdict::kRejected;
        }
        // R = Rz(yaw) Ry(pitch) Rx(roll), as the configuration's pose goals.
        const Matrix3 R = (Eigen::AngleAxisd(msg.rpy[2], Vector3::UnitZ()) *
                           Eigen::AngleAxisd(msg.rpy[1], Vector3::UnitY()) *
                           Eigen::AngleAxisd(msg.rpy[0], Vector3::UnitX()))
                              .toRotationMatrix();
        Transform T = Transform::Identity();
        T.block<3, 3>(0, 0) = R;
        T.block<3, 1>(0, 3) = Vector3(msg.position[0], msg.position[1], msg.position[2]);
        std::string error;
        const auto q = solve_pose_goal(c, arm, T, q_near, error);
        if (!q) {
          reason = "POSE: " + error;
          return CommandVerdict::kRejected;
        }
        goal = *q;
        break;
      }
      default:
        reason = "unknown planner goal kind " + std::to_string(static_cast<int>(msg.kind)) +
                 " (JOINT 1, POSE 2, TIP 3)";
        return CommandVerdict::kRejected;
    }
    out.waypoints[0].q = goal;
    out.waypoints[0].duration = 0.0;
    return CommandVerdict::kAccepted;
  } catch (...) {
    reason = "malformed: could not be decoded";
    return CommandVerdict::kMalformed;
  }
}

CommandVerdict decode_obstacles(const void* data, int size, int max_obstacles,
                                std::vector<planner::SphereObstacle>& out, std::int64_t& seq,
                                std::string& reason) noexcept {
  seq = -1;
  try {
    // Header: fingerprint (8), utime (8), seq (8), num_obstacles (4).
    constexpr int kHeader = 8 + 8 + 8 + 4;
    const auto* p = static_cast<const std::uint8_t*>(data);
    if (!data || size < kHeader) {
      reason = "malformed: " + std::to_string(size) + " bytes is shorter than an obstacles_t header";
      return CommandVerdict::kMalformed;
    }
    if (be64(p) != rrr_msgs::obstacles_t::getHash()) {
      reason = "malformed: fingerprint is not rrr_msgs.obstacles_t";
      return CommandVerdict::kMalformed;
    }
    seq = be64(p + 16);
    const std::int32_t count = be32(p + 24);
    if (count < 0 || count > max_obstacles) {
      reason = "num_obstacles " + std::to_string(count) + " outside 0.." + std::to_string(max_obstacles) +
               " (the problem's slots, planner.max_obstacles)";
      return CommandVerdict::kRejected;
    }
    rrr_msgs::obstacles_t msg;
    if (msg.decode(data, 0, size) < 0) {
      reason = "malformed: truncated or inconsistent obstacles_t (" + std::to_string(size) + " bytes)";
      return CommandVerdict::kMalformed;
    }
    out.clear();
    for (int i = 0; i < msg.num_obstacles; ++i) {
      planner::SphereObstacle o;
      o.center = Eigen::Vector3d(msg.center[i][0], msg.center[i][1], msg.center[i][2]);
      o.radius = msg.radius[i];
      o.velocity = Eigen::Vector3d(msg.velocity[i][0], msg.velocity[i][1], msg.velocity[i][2]);
      out.push_back(o);
    }
    if (auto e = planner::validate(out)) {
      reason = *e;
      return CommandVerdict::kRejected;
    }
    // Finite is not enough: a sphere the size of a room or a centre 1e300 m
    // away makes every solve fail or its arithmetic overflow.
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::string name = "obstacle " + std::to_string(i);
      if (out[i].center.cwiseAbs().maxCoeff() > kMaxObstacleCentreM) {
        reason = name + ": the centre must be within " + std::to_string(kMaxObstacleCentreM) + " m of the base";
        return CommandVerdict::kRejected;
      }
      if (out[i].radius > kMaxObstacleRadiusM) {
        reason = name + ": the radius must be at most " + std::to_string(kMaxObstacleRadiusM) + " m";
        return CommandVerdict::kRejected;
      }
      if (out[i].velocity.norm() > kMaxObstacleSpeedMs) {
        reason = name + ": the speed must be at most " + std::to_string(kMaxObstacleSpeedMs) + " m/s";
        return CommandVerdict::kRejected;
      }
    }
    return CommandVerdict::kAccepted;
  } catch (...) {
    reason = "malformed: could not be decoded";
    return CommandVerdict::kMalformed;
  }
}

}  // namespace rrr
