#pragma once
/// \file task_space_goal.hpp
/// A task-space goal for the arm tip, converted to a joint goal by the
/// closed-form inverse kinematics of the planar two-link arm (q1, q2 absolute):
///
///   r^2 = x^2 + y^2,  cos(q2 - q1) = (r^2 - L2^2 - L3^2) / (2 L2 L3)
///   q2 - q1 = +-acos(...)     (+ elbow down / counter-clockwise forearm, - elbow up)
///   q1 = atan2(y, x) - atan2(L3 sin(q2 - q1), L2 + L3 cos(q2 - q1))
///
/// Reachable only where |L2 - L3| <= r <= L2 + L3; outside that annulus there
/// is no joint goal, and the conversion returns an error saying how far the
/// target is and what the annulus is (the goal is rejected, never clamped).
/// On the boundary both elbows coincide (a singular, stretched or folded arm).
/// q3 (tool roll) does not move the tip; it is passed through.

#include <optional>
#include <string>

#include "core/rrr_dynamics.hpp"

namespace rrr {

enum class Elbow { kUp, kDown };

struct TaskSpaceGoal {
  double x = 0.0;   ///< tip target, m, frame {0}
  double y = 0.0;   ///< tip target, m, frame {0} (up)
  double q3 = 0.0;  ///< tool roll goal, rad
  Elbow elbow = Elbow::kUp;
};

/// The joint goal (rad) for `goal`, or an error message.
struct IkResult {
  std::optional<Vector3> q;
  std::string error;
};

IkResult tip_inverse_kinematics(const RrrParameters& p, const TaskSpaceGoal& goal);

}  // namespace rrr
