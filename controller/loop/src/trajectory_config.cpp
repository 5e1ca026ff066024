#include "trajectory_config.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

#include "controller/dls_ik.hpp"
#include "controller/puma560_ik.hpp"
#include "controller/task_space_goal.hpp"
#include "json_section.hpp"
#include "loop/task_goal.hpp"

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

// {"pose": {"position_m": [x, y, z], "rpy_rad": [roll, pitch, yaw]}}: the
// tool frame in {0}, R = Rz(yaw) Ry(pitch) Rx(roll), as ^0 T_tool (m).
Transform read_pose(Section& w, const std::string& where) {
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
  return T;
}

// PUMA 560: the pose of frame {6}; of the up to 8 closed-form solutions, the
// one nearest `q_before` (the joints at the previous waypoint) within the
// configured joint limits.
JointVector puma_pose_goal(const Transform& T, const std::string& where, const LoopConfig& c,
                           const JointVector& q_before) {
  const Puma560IkResult ik = puma560_nearest_solution(
      T, Puma560Model::JointVector(q_before),
      {Puma560Model::JointVector(c.limits.q_min), Puma560Model::JointVector(c.limits.q_max)});
  if (!ik.q) throw ConfigError(where + ".pose: " + ik.error);
  return *ik.q;
}

// The task-space goal a robot's waypoints take: "tip" for the RRR's closed
// form (planar IK with its own parameters), "pose" for every chain.
const char* task_goal_key(const RobotDescription& d) { return d.rrr_closed_form ? "tip" : "pose"; }

}  // namespace

JointVector dls_pose_goal(const Transform& target, const std::string& where, const ArmModel& arm,
                          const JointVector& q_min, const JointVector& q_max, const JointVector& q_before) {
  DlsIkResult ik;
  try {
    ik = dls_inverse_kinematics(arm, target, q_before, q_min, q_max);
  } catch (const std::invalid_argument& e) {  // sizes or limits the schema has not checked yet
    throw ConfigError(where + ".pose: " + e.what());
  }
  if (!ik.converged) throw ConfigError(where + ".pose: no joints reach it by damped least squares: " + ik.error);
  return ik.q;
}

void read_trajectory(const json& j, LoopConfig& c) {
  if (!j.is_array()) throw ConfigError("trajectory: must be an array of waypoints");
  if (j.size() > static_cast<std::size_t>(QuinticTrajectory::kMaxWaypoints)) {
    throw ConfigError("trajectory: at most " + std::to_string(QuinticTrajectory::kMaxWaypoints) + " waypoints (got " +
                      std::to_string(j.size()) + ")");
  }
  const int n = c.dof();
  const std::string task_key = task_goal_key(c.robot);
  const bool rrr = task_key == "tip";
  c.trajectory.clear();
  std::unique_ptr<ArmModel> arm;  // the controller's model, made at the first pose goal
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string where = "trajectory[" + std::to_string(i) + "]";
    Section w(j[i], where);
    Waypoint wp;
    if (!w.has("duration")) throw ConfigError(where + ".duration: required");
    w.number("duration", wp.duration, 0.0, kBig, /*lo_open=*/true);
    for (const char* other : {"tip", "pose"}) {
      if (!w.has(other) || task_key == other) continue;
      throw ConfigError(where + "." + other + ": a task-space goal of " + (rrr ? "a chain arm" : "the rrr arm") +
                        "; for " + c.robot.name + " give \"" + task_key + "\"");
    }
    const bool joint = w.has("q"), task = w.has(task_key);
    if (joint == task) {
      throw ConfigError(where + ": give exactly one of \"q\" (joint goal) or \"" + task_key + "\" (task-space goal)");
    }
    if (joint) {
      w.joints("q", wp.q, n, -kBig, kBig);
    } else if (rrr) {
      wp.q = rrr_tip_goal(w, where, c);
    } else {
      const JointVector q_before = c.trajectory.empty() ? c.initial.q : c.trajectory.back().q;
      const Transform T = read_pose(w, where);
      if (!arm) {
        try {
          arm = c.controller_arm_model();
        } catch (const std::invalid_argument& e) {
          throw ConfigError(where + ".pose: the controller's model cannot be built: " + e.what());
        }
      }
      wp.q = has_closed_form_pose_ik(c.controller_robot) ? puma_pose_goal(T, where, c, q_before)
                                           : dls_pose_goal(T, where, *arm, c.limits.q_min, c.limits.q_max, q_before);
    }
    c.trajectory.push_back(wp);
  }
}

}  // namespace rrr::config
