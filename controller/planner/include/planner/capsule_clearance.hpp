#pragma once
/// \file capsule_clearance.hpp
/// The clearance between an arm and sphere obstacles, in double precision,
/// for checking executed motions (rrr_model plan, the scenario benchmark):
/// each link is a capsule of radius r_s around the segment between two of
/// ArmModel::frame_origins(), the tool a sphere of radius r_tool around the
/// last origin. For a segment [a, b] and a sphere (c, r):
///
///   t* = clamp((c - a) . (b - a) / |b - a|^2, 0, 1),
///   clearance = |a + t* (b - a) - c| - r_s - r      (m; negative: they overlap)
///
/// Real-time safe (no allocation). Units m.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/arm_model.hpp"
#include "planner/planner_settings.hpp"

namespace rrr::planner {

/// The distance from point c to the segment [a, b], m.
inline double segment_point_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0.0 ? std::clamp((c - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

/// The clearance (m) between the arm at `origins` and one sphere at
/// centre + velocity * t_rel.
inline double sphere_clearance(const FrameOrigins& origins, const std::vector<std::pair<int, int>>& segments,
                               const std::vector<double>& segment_radii, double tool_radius, const SphereObstacle& s,
                               double t_rel = 0.0) {
  const Eigen::Vector3d c = s.center + t_rel * s.velocity;
  double best = (origins.p[origins.count - 1] - c).norm() - tool_radius - s.radius;
  for (std::size_t i = 0; i < segments.size(); ++i)
    best = std::min(best, segment_point_distance(origins.p[segments[i].first], origins.p[segments[i].second], c) -
                              segment_radii[i] - s.radius);
  return best;
}

/// The smallest clearance (m) between the arm at `origins` and the spheres,
/// each at centre + velocity * t_rel; +inf without spheres.
inline double min_clearance(const FrameOrigins& origins, const std::vector<std::pair<int, int>>& segments,
                            const std::vector<double>& segment_radii, double tool_radius,
                            const std::vector<SphereObstacle>& spheres, double t_rel = 0.0) {
  double best = std::numeric_limits<double>::infinity();
  for (const SphereObstacle& s : spheres)
    best = std::min(best, sphere_clearance(origins, segments, segment_radii, tool_radius, s, t_rel));
  return best;
}

/// Why no plan can end at a goal: the arm there (`at_goal`) is closer than
/// `margin` (m; planner.clearance_margin, which every plan keeps) to a sphere
/// that does not move, at its centre of time t_rel. Nothing when every sphere
/// leaves it room. A moving sphere over the goal is let through: it passes on.
inline std::optional<std::string> goal_blocked_by(const FrameOrigins& at_goal,
                                                  const std::vector<std::pair<int, int>>& segments,
                                                  const std::vector<double>& segment_radii, double tool_radius,
                                                  const std::vector<SphereObstacle>& spheres, double t_rel,
                                                  double margin) {
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (spheres[i].velocity.squaredNorm() > 0.0) continue;
    const double c = sphere_clearance(at_goal, segments, segment_radii, tool_radius, spheres[i], t_rel);
    if (c < margin) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "the goal puts the arm %.3f m from obstacle %zu (negative: inside it), which does not move; "
                    "every plan keeps %.3f m (planner.clearance_margin)",
                    c, i + 1, margin);
      return std::string(text);
    }
  }
  return std::nullopt;
}

}  // namespace rrr::planner
