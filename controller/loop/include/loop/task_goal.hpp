#pragma once
/// \file task_goal.hpp
/// A task-space goal turned into joints (rad) with the controller's model
/// and the run's joint limits, for the planner's LCM goals (planner_goal_t),
/// by the same IK the configuration's waypoints use (trajectory_config.cpp,
/// which shares has_closed_form_pose_ik with this file):
///   the RRR:        the tip (x, y) in its plane, m, with q3 and the elbow,
///                   by the planar closed form (controller/task_space_goal.hpp);
///   the PUMA 560:   the pose of frame {6}, the closed-form solution nearest
///                   q_near within the limits (controller/puma560_ik.hpp);
///   any other arm:  the tool pose by damped least squares from q_near
///                   (controller/dls_ik.hpp).
/// Not real-time (allocates): the configuration's reader, the command thread.

#include <optional>
#include <string>

#include "controller/task_space_goal.hpp"
#include "core/arm_model.hpp"
#include "core/transform.hpp"
#include "loop/loop_config.hpp"

namespace rrr {

/// Whether the arm has a closed-form pose IK of its own: the shipped PUMA
/// (Pieper's). Every other chain's pose goal is solved by damped least squares.
inline bool has_closed_form_pose_ik(const RobotDescription& d) {
  return d.name == "puma560" && d.source == "built-in";
}

/// The RRR's tip goal, q1 and q2 (absolute angles) each turned by 2 pi into
/// the joint limits where that is needed; nothing and `error` when it is out
/// of reach, outside the limits every way, or the arm is not the RRR's closed form.
std::optional<JointVector> solve_tip_goal(const LoopConfig& c, const TaskSpaceGoal& goal, std::string& error);

/// A chain arm's tool pose T (^0 T_tool, m), nearest `q_near` (rad); `arm`
/// is the controller's model. Nothing and `error` when no joints within the
/// limits reach it.
std::optional<JointVector> solve_pose_goal(const LoopConfig& c, const ArmModel& arm, const Transform& T,
                                           const JointVector& q_near, std::string& error);

}  // namespace rrr
