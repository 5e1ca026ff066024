#pragma once
/// \file guided_planner.hpp
/// One planner sample as `rrr_model plan` and rrr_control's planner thread
/// both run it: the NMPC (nmpc_planner.hpp) towards the goal, or, with the
/// global guide (guide_path.hpp), towards the guide's sub-goal. The guide is
/// planned at the first solve, from the state then, around the spheres where
/// they are then. The spheres are given at t = 0 and moved to each solve's
/// time along their velocity: centre(t) = center + velocity t.
///
/// Inputs per solve: t (s), the measured q (rad) and qd (rad/s), the goal
/// (rad). Output: the SolveReport and, when accepted, the plan.
/// Not real-time (it allocates): a planner thread, or offline runs.

#include <memory>
#include <vector>

#include "planner/guide_path.hpp"
#include "planner/nmpc_planner.hpp"

namespace rrr::planner {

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

  bool uses_guide() const noexcept { return use_guide_; }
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
  GuidePath guide_;
  GuideFollower follower_;
};

}  // namespace rrr::planner
