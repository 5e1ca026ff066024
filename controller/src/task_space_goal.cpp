#include "controller/task_space_goal.hpp"

#include <cmath>
#include <sstream>

namespace rrr {

IkResult tip_inverse_kinematics(const RrrParameters& p, const TaskSpaceGoal& goal) {
  IkResult out;
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.q3)) {
    out.error = "tip goal must be finite";
    return out;
  }
  const double r2 = goal.x * goal.x + goal.y * goal.y;
  const double r = std::sqrt(r2);
  const double r_min = std::abs(p.L2 - p.L3), r_max = p.L2 + p.L3;
  // A little slack for goals given exactly on the boundary.
  const double slack = 1e-12 * r_max;
  if (r > r_max + slack || r < r_min - slack) {
    std::ostringstream os;
    os << "tip goal (" << goal.x << ", " << goal.y << ") m is " << r << " m from the shoulder, outside the reachable annulus ["
       << r_min << ", " << r_max << "] m";
    out.error = os.str();
    return out;
  }
  double c = (r2 - p.L2 * p.L2 - p.L3 * p.L3) / (2.0 * p.L2 * p.L3);
  c = std::fmax(-1.0, std::fmin(1.0, c));
  const double rel = (goal.elbow == Elbow::kUp ? -1.0 : 1.0) * std::acos(c);  // q2 - q1
  const double q1 = std::atan2(goal.y, goal.x) - std::atan2(p.L3 * std::sin(rel), p.L2 + p.L3 * std::cos(rel));
  out.q = Vector3(q1, q1 + rel, goal.q3);
  return out;
}

}  // namespace rrr
