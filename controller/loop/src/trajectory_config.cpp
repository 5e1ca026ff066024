#include "trajectory_config.hpp"

#include <Eigen/Geometry>

#include "controller/puma560_ik.hpp"
#include "controller/task_space_goal.hpp"
#include "json_section.hpp"

namespace rrr::config {
namespace {

// RRR: {"tip": [x, y], "q3", "elbow"} by the planar two-link inverse
// kinematics, with the controller's own model of the arm.
JointVector rrr_tip_goal(Section& w, const std::string& where, const LoopConfig& c) {
  const json* t = w.take("tip");
  if (!t->is_array() || t->size() != 2 || !(*t)[0].is_number() || !(*t)[1].is_number()) {
    throw ConfigError(where + ".tip: must be an array of 2 numbers [x, y] (m)");
  }
  TaskSpaceGoal goal;
  goal.x = (*t)[0].get<double>();
  goal.y = (*t)[1].get<double>();
  w.number("q3", goal.q3, -kBig, kBig);
  std::string elbow = "up";
  w.string("elbow", elbow);
  if (elbow != "up" && elbow != "down") throw ConfigError(where + ".elbow: must be \"up\" or \"down\"");
  goal.elbow = elbow == "up" ? Elbow::kUp : Elbow::kDown;
  const IkResult ik = tip_inverse_kinematics(*c.controller_robot.rrr_closed_form, goal);
  if (!ik.q) throw ConfigError(where + ".tip: " + ik.error);
  return *ik.q;
}

// PUMA 560: {"pose": {"position_m": [x, y, z], "rpy_rad": [roll, pitch, yaw]}}
// for frame {6} in {0}, R = Rz(yaw) Ry(pitch) Rx(roll); of the up to 8
// closed-form solutions, the one nearest `q_before` (the joints at the
// previous waypoint) within the configured joint limits.
JointVector puma_pose_goal(Section& w, const std::string& where, const LoopConfig& c, const JointVector& q_before) {
  Section pose(*w.take("pose"), where + ".pose");
  if (!pose.has("position_m") || !pose.has("rpy_rad")) {
    throw ConfigError(where + ".pose: needs \"position_m\" [x, y, z] (m) and \"rpy_rad\" [roll, pitch, yaw] (rad)");
  }
  Vector3 p = Vector3::Zero(), rpy = Vector3::Zero();
  pose.vec3("position_m", p, -10.0, 10.0);
  pose.vec3("rpy_rad", rpy, -kBig, kBig);
  const Matrix3 R = (Eigen::AngleAxisd(rpy[2], Vector3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vector3::UnitY()) *
                     Eigen::AngleAxisd(rpy[0], Vector3::UnitX()))
                        .toRotationMatrix();
  Transform T = Transform::Identity();
  T.block<3, 3>(0, 0) = R;
  T.block<3, 1>(0, 3) = p;
  const Puma560IkResult ik = puma560_nearest_solution(
      T, Puma560Model::JointVector(q_before),
      {Puma560Model::JointVector(c.limits.q_min), Puma560Model::JointVector(c.limits.q_max)});
  if (!ik.q) throw ConfigError(where + ".pose: " + ik.error);
  return *ik.q;
}

// The task-space goal a robot's waypoints take: the one robot-specific lookup
// of the trajectory. "tip" for the RRR's closed form (planar IK with its own
// parameters), "pose" for the shipped PUMA (closed-form IK); none otherwise.
const char* task_goal_key(const RobotDescription& d) {
  if (d.rrr_closed_form) return "tip";
  if (d.name == "puma560" && d.source == "built-in") return "pose";
  return nullptr;
}

}  // namespace

void read_trajectory(const json& j, LoopConfig& c) {
  if (!j.is_array()) throw ConfigError("trajectory: must be an array of waypoints");
  if (j.size() > static_cast<std::size_t>(QuinticTrajectory::kMaxWaypoints)) {
    throw ConfigError("trajectory: at most " + std::to_string(QuinticTrajectory::kMaxWaypoints) + " waypoints (got " +
                      std::to_string(j.size()) + ")");
  }
  const int n = c.dof();
  const char* task_key = task_goal_key(c.robot);
  const bool rrr = task_key && std::string(task_key) == "tip";
  c.trajectory.clear();
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string where = "trajectory[" + std::to_string(i) + "]";
    Section w(j[i], where);
    Waypoint wp;
    if (!w.has("duration")) throw ConfigError(where + ".duration: required");
    w.number("duration", wp.duration, 0.0, kBig, /*lo_open=*/true);
    for (const char* other : {"tip", "pose"}) {
      if (!w.has(other) || (task_key && std::string(task_key) == other)) continue;
      if (!task_key) {
        throw ConfigError(where + "." + other + ": robot \"" + c.robot.name +
                          "\" has no inverse kinematics here; give a joint goal \"q\"");
      }
      throw ConfigError(where + "." + other + ": a task-space goal of the " + (rrr ? "puma560" : "rrr") +
                        " robot; for " + c.robot.name + " give \"" + task_key + "\"");
    }
    const bool joint = w.has("q"), task = task_key && w.has(task_key);
    if (joint == task) {
      throw ConfigError(where + ": give exactly one of \"q\" (joint goal)" +
                        (task_key ? std::string(" or \"") + task_key + "\" (task-space goal)" : std::string()));
    }
    if (joint) {
      w.joints("q", wp.q, n, -kBig, kBig);
    } else if (rrr) {
      wp.q = rrr_tip_goal(w, where, c);
    } else {
      wp.q = puma_pose_goal(w, where, c, c.trajectory.empty() ? c.initial.q : c.trajectory.back().q);
    }
    c.trajectory.push_back(wp);
  }
}

}  // namespace rrr::config
