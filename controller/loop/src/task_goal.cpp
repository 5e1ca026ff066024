#include "loop/task_goal.hpp"

#include <cmath>
#include <stdexcept>

#include "controller/dls_ik.hpp"
#include "controller/puma560_ik.hpp"

namespace rrr {

std::optional<JointVector> solve_tip_goal(const LoopConfig& c, const TaskSpaceGoal& goal, std::string& error) {
  if (!c.controller_robot.rrr_closed_form) {
    error = "a tip goal is for the rrr arm; " + c.controller_robot.name + " takes a pose";
    return std::nullopt;
  }
  const IkResult ik = tip_inverse_kinematics(*c.controller_robot.rrr_closed_form, goal);
  if (!ik.q) {
    error = ik.error;
    return std::nullopt;
  }
  JointVector q = *ik.q;
  for (int i = 0; i < q.size(); ++i) {
    // q1 and q2 are absolute angles: the same tip for q + 2 pi k. The first
    // turn within the limits, nearest 0 (the tool roll q3 is as asked).
    if (i < 2 && !(q[i] >= c.limits.q_min[i] && q[i] <= c.limits.q_max[i])) {
      for (int k : {1, -1, 2, -2}) {
        const double wrapped = q[i] + 2.0 * M_PI * k;
        if (wrapped >= c.limits.q_min[i] && wrapped <= c.limits.q_max[i]) {
          q[i] = wrapped;
          break;
        }
      }
    }
    if (!(q[i] >= c.limits.q_min[i] && q[i] <= c.limits.q_max[i])) {
      error = "its joints put q[" + std::to_string(i) + "] = " + std::to_string(q[i]) + " rad outside the joint limits";
      return std::nullopt;
    }
  }
  return q;
}

std::optional<JointVector> solve_pose_goal(const LoopConfig& c, const ArmModel& arm, const Transform& T,
                                           const JointVector& q_near, std::string& error) {
  if (c.controller_robot.rrr_closed_form) {
    error = "a pose goal is for a chain arm; the rrr arm takes a tip goal";
    return std::nullopt;
  }
  if (has_closed_form_pose_ik(c.controller_robot)) {
    const Puma560IkResult ik = puma560_nearest_solution(
        T, Puma560Model::JointVector(q_near),
        {Puma560Model::JointVector(c.limits.q_min), Puma560Model::JointVector(c.limits.q_max)});
    if (!ik.q) {
      error = ik.error;
      return std::nullopt;
    }
    return JointVector(*ik.q);
  }
  try {
    const DlsIkResult ik = dls_inverse_kinematics(arm, T, q_near, c.limits.q_min, c.limits.q_max);
    if (!ik.converged) {
      error = "no joints reach it by damped least squares: " + ik.error;
      return std::nullopt;
    }
    return ik.q;
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return std::nullopt;
  }
}

}  // namespace rrr
