#pragma once
/// \file guided_planner.hpp
/// One planner sample as `rrr_model plan` and rrr_control's planner thread
/// both run it: the NMPC (nmpc_planner.hpp) towards the goal, or, with the
/// global guide (guide_path.hpp), towards the guide's sub-goal. The guide is
/// planned at the first solve, from the state then, around the spheres where
/// they are then. The spheres are given at t = 0 and moved to each solve's
/// time along their velocity: centre(t) = center + velocity t.
///
/// A sphere that moves can come onto the path ahead. While any sphere moves,
/// each solve checks the rest of the guide (from the follower's progress,
/// every check_step rad) against the spheres where they are then; when it
/// comes within the guide's fallback clearance (the NMPC's margin), the
/// guide is planned again from the state then, at most once every
/// kGuideReplanInterval s (a search can take a few hundred ms). A search
/// that finds nothing then (a sphere passing over the goal) keeps the guide
/// being followed, and is tried again a kGuideReplanInterval later.
///
/// Inputs per solve: t (s), the measured q (rad) and qd (rad/s), the goal
/// (rad). Output: the SolveReport and, when accepted, the plan.
/// Not real-time (it allocates): a planner thread, or offline runs.

#include <memory>
#include <vector>

#include "planner/guide_path.hpp"
#include "planner/nmpc_planner.hpp"

namespace rrr::planner {

/// The shortest time between two guide searches for moving spheres, s.
inline constexpr double kGuideReplanInterval = 1.0;

class GuidedPlanner {
 public:
  /// `arm` with the limits the plans keep. Throws std::invalid_argument
  /// naming a setting out of range (the planner's or, with `use_guide`, the guide's).
  GuidedPlanner(const RobotDescription& arm, const PlannerSettings& settings, bool use_guide,
                const GuideSettings& guide_settings = {});

  /// One sample from the measured state at time t towards `goal`, around
  /// `spheres` (their centres at t = 0).
  SolveReport solve(double t, const JointVector& q, const JointVector& qd, const JointVector& goal,
                    const std::vector<SphereObstacle>& spheres, Plan& out);

  /// Plans the guide again at the next solve, from the state and around the
  /// spheres then (a new goal, or new spheres). Without the guide: nothing.
  void replan_guide() noexcept { guide_planned_ = false; }
  /// Forgets the NMPC's warm start: the next solve converges fully from rest
  /// at the state then (NmpcPlanner::reset).
  void restart_cold() noexcept { nmpc_.reset(); }

  bool uses_guide() const noexcept { return use_guide_; }
  long guide_plans() const noexcept { return guide_plans_; }           ///< guide searches run so far
  long guide_blocked_replans() const noexcept { return guide_blocked_replans_; }  ///< of which: for moving spheres (the path ahead blocked, or the last such search found nothing)
  bool following_guide() const noexcept { return following_guide_; }  ///< a found guide gives the sub-goals
  const JointVector& last_target() const noexcept { return target_; }  ///< the last solve's sub-goal (or goal), rad
  bool guide_planned() const noexcept { return guide_planned_; }
  const GuidePath& guide() const noexcept { return guide_; }  ///< after the first solve
  const NmpcPlanner& nmpc() const noexcept { return nmpc_; }

 private:
  RobotDescription arm_;
  NmpcPlanner nmpc_;
  std::unique_ptr<ArmModel> model_;
  bool use_guide_;
  GuideSettings guide_settings_;
  bool guide_planned_ = false;
  long guide_plans_ = 0;
  long guide_blocked_replans_ = 0;
  double guide_planned_at_ = 0.0;  // s
  bool following_guide_ = false;   // follower_ holds a found guide for this goal
  JointVector target_;
  GuidePath guide_;
  GuideFollower follower_;
};

}  // namespace rrr::planner
