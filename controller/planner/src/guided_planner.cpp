#include "planner/guided_planner.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace rrr::planner {

GuidedPlanner::GuidedPlanner(const RobotDescription& arm, const PlannerSettings& settings, bool use_guide,
                             const GuideSettings& guide_settings)
    : arm_(arm), nmpc_(arm, settings), model_(make_arm_model(arm)), use_guide_(use_guide),
      guide_settings_(guide_settings) {
  if (use_guide_) {
    if (auto e = validate(guide_settings_)) throw std::invalid_argument(*e);
    // The fallback for narrow passages is the NMPC's own margin (or the guide's clearance, if lower).
    guide_settings_.fallback_clearance = std::min(settings.clearance_margin, guide_settings_.clearance);
  }
}

SolveReport GuidedPlanner::solve(double t, const JointVector& q, const JointVector& qd, const JointVector& goal,
                                 const std::vector<SphereObstacle>& spheres, Plan& out) {
  target_ = goal;  // until the guide's sub-goal is known (a search that throws leaves it so)
  std::vector<SphereObstacle> now = spheres;  // where they are at t, moving on at their velocity
  bool moving = false;
  for (SphereObstacle& o : now) {
    o.center += t * o.velocity;
    moving = moving || o.velocity.squaredNorm() > 0.0;
  }
  const CollisionBodies bodies{nmpc_.segments(), nmpc_.segment_radii(), nmpc_.settings().tool_radius};
  // A search for moving spheres keeps the guide being followed if it finds
  // nothing (a sphere passing over the goal, or the arm): the next try is a
  // kGuideReplanInterval later. A search for a new goal or sphere set
  // (replan_guide) does not: the old guide led elsewhere.
  bool for_moving_spheres = false;
  if (use_guide_ && guide_planned_ && moving && t - guide_planned_at_ >= kGuideReplanInterval) {
    if (!following_guide_ || !guide_.found) {
      for_moving_spheres = true;  // the last search found nothing: try again
    } else {
      const std::vector<JointVector> ahead = follower_.rest();
      double clearance = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i + 1 < ahead.size(); ++i)
        clearance = std::min(clearance, segment_clearance(*model_, bodies, now, ahead[i], ahead[i + 1],
                                                          guide_settings_.check_step));
      for_moving_spheres = clearance < guide_settings_.fallback_clearance;
    }
    if (for_moving_spheres) {
      guide_planned_ = false;
      ++guide_blocked_replans_;
    }
  }
  if (use_guide_ && !guide_planned_) {
    guide_ = plan_guide_path(arm_, *model_, bodies, now, q, goal, guide_settings_);
    guide_planned_ = true;  // after the search: one that threw is tried again at the next solve
    guide_planned_at_ = t;
    ++guide_plans_;
    if (guide_.found) {
      follower_ = GuideFollower(guide_, guide_settings_.lookahead);
      following_guide_ = true;
    } else if (!for_moving_spheres) {
      following_guide_ = false;
    }
  }
  target_ = use_guide_ && following_guide_ ? follower_.sub_goal(q) : goal;
  return nmpc_.solve(t, q, qd, target_, now, out);
}

}  // namespace rrr::planner
