#pragma once
/// \file guide_path.hpp
/// A global guide for the NMPC planner: a collision-free path in joint space
/// from the start to the goal, found by RRT-Connect (Kuffner and LaValle,
/// ICRA 2000), shortened by shortcuts, and followed through a moving
/// sub-goal (a "carrot") that the NMPC is given in place of the goal.
///
/// Why: the NMPC's horizon (1 s by default) sees only a local piece of the
/// problem. A sphere between the start and the goal is a local minimum of
/// its cost: the arm stops against the sphere (controller/planner/README.md).
/// The guide decides on which side to pass; the NMPC still keeps every
/// constraint (torque, limits, clearance), so the guide need not be
/// dynamically feasible.
///
/// Collision checks use the same capsules as the NMPC (capsule_clearance.hpp),
/// in double precision, with the spheres where they are at planning time
/// (a moving sphere is taken where it is when the guide is made). A path is
/// collision-free when every configuration on it, checked at steps of at
/// most `check_step` rad (Euclidean in joint space), keeps `clearance` m.
///
/// Deterministic: the sampler is a seeded std::mt19937_64, its draws mapped
/// to [0, 1) by the top 53 bits (no library-dependent distribution).
///
/// Thread: not real-time (it allocates). Units rad, m.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/arm_model.hpp"
#include "core/robot_description.hpp"
#include "planner/planner_settings.hpp"

namespace rrr::planner {

/// The arm's collision bodies, as the NMPC has them (NmpcPlanner::segments()).
struct CollisionBodies {
  std::vector<std::pair<int, int>> segments;  ///< pairs of ArmModel::frame_origins() indices
  std::vector<double> segment_radii;          ///< m, one per segment
  double tool_radius = 0.05;                  ///< m, a sphere at the last origin
};

struct GuideSettings {
  /// Clearance every configuration on the path keeps, m: more than the
  /// NMPC's margin, so that the NMPC, which cuts corners towards the
  /// sub-goal, has room.
  double clearance = 0.05;
  /// When no path keeps `clearance`, the search runs once more with this
  /// (m, <= clearance; 0.02 m, the NMPC's default clearance_margin, which
  /// rrr_model plan passes): a narrow passage is still a passage.
  double fallback_clearance = 0.02;
  double check_step = 0.02;   ///< rad, the largest joint-space step between checked configurations
  double extend_step = 0.3;   ///< rad, RRT-Connect's step towards a sample
  int max_samples = 20000;    ///< samples before the search gives up
  int shortcut_tries = 200;   ///< random shortcuts of the found path
  std::uint64_t seed = 1;
  /// Joints without a finite limit are sampled within this far of the
  /// start and the goal, rad.
  double unlimited_span = 3.141592653589793;
  /// The sub-goal's distance along the path ahead of the arm's progress, rad.
  double lookahead = 0.8;
};

/// The first setting out of range, named ("guide.clearance must be ..."), or nothing.
std::optional<std::string> validate(const GuideSettings& s);

struct GuidePath {
  bool found = false;
  std::string status;                  ///< "found", or why not
  std::vector<JointVector> waypoints;  ///< rad, start first and goal last, shortcut (empty if not found)
  int samples = 0;                     ///< RRT-Connect samples drawn (both searches, with the fallback)
  /// The clearance the path keeps, m: GuideSettings::clearance (or its
  /// fallback_clearance), or less where the start or the goal is nearer a
  /// sphere (90 % of theirs).
  double clearance = 0.0;
  double length = 0.0;                 ///< rad, Euclidean in joint space
  double min_clearance = 0.0;          ///< m, over the densely checked path
};

/// Plans a guide from `start` to `goal` (rad, within `arm`'s limits) around
/// `spheres` (at their centres). Not found when the start or the goal
/// touches a sphere, or no path is found within max_samples.
GuidePath plan_guide_path(const RobotDescription& arm, const ArmModel& model, const CollisionBodies& bodies,
                          const std::vector<SphereObstacle>& spheres, const JointVector& start,
                          const JointVector& goal, const GuideSettings& settings);

/// The smallest clearance (m) over the straight joint-space segment [a, b],
/// checked at steps of at most check_step rad (both ends included).
double segment_clearance(const ArmModel& model, const CollisionBodies& bodies,
                         const std::vector<SphereObstacle>& spheres, const JointVector& a, const JointVector& b,
                         double check_step);

/// Follows a guide: the progress along it never goes back, so a part of the
/// path that is near in joint space but beyond an obstacle is never taken.
class GuideFollower {
 public:
  GuideFollower() = default;
  /// `path` found; lookahead > 0 rad.
  GuideFollower(GuidePath path, double lookahead);
  /// The sub-goal for the measured q: the point `lookahead` rad along the
  /// path beyond the progress, which moves on to the point of the path
  /// nearest q within one lookahead ahead (so at most one lookahead per
  /// call); the goal itself once it is within one lookahead.
  JointVector sub_goal(const JointVector& q);
  double progress() const noexcept { return progress_; }  ///< rad along the path
  const GuidePath& path() const noexcept { return path_; }
  /// The path still ahead: the point at the progress, then every waypoint
  /// beyond it (the goal last), rad.
  std::vector<JointVector> rest() const;

 private:
  JointVector point_at(double s) const;
  GuidePath path_;
  std::vector<double> arc_;  // arc length at each waypoint, rad
  double lookahead_ = 0.8;
  double progress_ = 0.0;
};

}  // namespace rrr::planner
