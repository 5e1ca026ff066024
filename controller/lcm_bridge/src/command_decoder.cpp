#include "lcm_bridge/command_decoder.hpp"

#include <cmath>

#include "lcm_wire.hpp"
#include "rrr_msgs/command_t.hpp"

namespace rrr {

using lcm_wire::be32;
using lcm_wire::be64;

CommandVerdict decode_command(const void* data, int size, const JointLimits& limits, LoopCommand& out,
                              bool& emergency, std::int64_t& seq, std::string& reason) noexcept {
  emergency = false;
  seq = -1;
  try {
    // Header: fingerprint (8), utime (8), seq (8), kind (1), num_waypoints (4), num_joints (4).
    constexpr int kHeader = 8 + 8 + 8 + 1 + 4 + 4;
    const auto* p = static_cast<const std::uint8_t*>(data);
    if (!data || size < kHeader) {
      reason = "malformed: " + std::to_string(size) + " bytes is shorter than a command header";
      return CommandVerdict::kMalformed;
    }
    if (be64(p) != rrr_msgs::command_t::getHash()) {
      reason = "malformed: fingerprint is not rrr_msgs.command_t";
      return CommandVerdict::kMalformed;
    }
    const std::int32_t n = be32(p + 25);
    if (n < 0 || n > QuinticTrajectory::kMaxWaypoints) {
      seq = be64(p + 16);
      reason = "num_waypoints " + std::to_string(n) + " outside 0.." + std::to_string(QuinticTrajectory::kMaxWaypoints);
      return CommandVerdict::kRejected;
    }
    const std::int32_t joints = be32(p + 29);
    if (joints < 0 || joints > kMaxJoints) {
      seq = be64(p + 16);
      reason = "num_joints " + std::to_string(joints) + " outside 0.." + std::to_string(kMaxJoints);
      return CommandVerdict::kRejected;
    }
    rrr_msgs::command_t msg;
    const int used = msg.decode(data, 0, size);
    if (used < 0) {
      reason = "malformed: truncated or inconsistent command_t (" + std::to_string(size) + " bytes)";
      return CommandVerdict::kMalformed;
    }
    seq = msg.seq;
    switch (msg.kind) {
      case rrr_msgs::command_t::EMERGENCY_STOP:
        emergency = true;  // always accepted, whatever else the message holds
        return CommandVerdict::kAccepted;
      case rrr_msgs::command_t::HOLD:
        out.kind = LoopCommand::kHold;
        break;
      case rrr_msgs::command_t::STOP:
        out.kind = LoopCommand::kStop;
        break;
      case rrr_msgs::command_t::TRAJECTORY:
        out.kind = LoopCommand::kTrajectory;
        break;
      default:
        reason = "unknown command kind " + std::to_string(static_cast<int>(msg.kind));
        return CommandVerdict::kRejected;
    }
    out.seq = msg.seq;
    out.num_waypoints = 0;
    if (out.kind == LoopCommand::kTrajectory) {
      if (msg.num_waypoints < 1) {
        reason = "trajectory needs at least one waypoint";
        return CommandVerdict::kRejected;
      }
      if (joints != limits.q_min.size()) {
        reason = "num_joints " + std::to_string(joints) + ", but the arm has " +
                 std::to_string(limits.q_min.size()) + " joints";
        return CommandVerdict::kRejected;
      }
      for (int i = 0; i < msg.num_waypoints; ++i) {
        const double duration = msg.duration[i];
        if (!std::isfinite(duration) || !(duration > 0) || duration > 1e6) {
          reason = "waypoint " + std::to_string(i) + ": duration must be finite and in (0, 1e6] s";
          return CommandVerdict::kRejected;
        }
        for (int j = 0; j < joints; ++j) {
          const double q = msg.q[i][j];
          if (!std::isfinite(q)) {
            reason = "waypoint " + std::to_string(i) + ": q[" + std::to_string(j) + "] is not finite";
            return CommandVerdict::kRejected;
          }
          if (q < limits.q_min[j] || q > limits.q_max[j]) {
            reason = "waypoint " + std::to_string(i) + ": q[" + std::to_string(j) + "] = " + std::to_string(q) +
                     " rad outside the joint limits [" + std::to_string(limits.q_min[j]) + ", " +
                     std::to_string(limits.q_max[j]) + "]";
            return CommandVerdict::kRejected;
          }
        }
        out.waypoints[i].q = Eigen::Map<const JointVector>(msg.q[i].data(), joints);
        out.waypoints[i].duration = duration;
      }
      out.num_waypoints = msg.num_waypoints;
    } else if (msg.num_waypoints != 0) {
      reason = "only TRAJECTORY commands carry waypoints";
      return CommandVerdict::kRejected;
    }
    return CommandVerdict::kAccepted;
  } catch (...) {
    reason = "malformed: could not be decoded";
    return CommandVerdict::kMalformed;
  }
}

}  // namespace rrr
