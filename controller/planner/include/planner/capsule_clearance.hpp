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
#include <limits>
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

/// The smallest clearance (m) between the arm at `origins` and the spheres,
/// each at centre + velocity * t_rel; +inf without spheres.
inline double min_clearance(const FrameOrigins& origins, const std::vector<std::pair<int, int>>& segments,
                            const std::vector<double>& segment_radii, double tool_radius,
                            const std::vector<SphereObstacle>& spheres, double t_rel = 0.0) {
  double best = std::numeric_limits<double>::infinity();
  for (const SphereObstacle& s : spheres) {
    const Eigen::Vector3d c = s.center + t_rel * s.velocity;
    for (std::size_t i = 0; i < segments.size(); ++i)
      best = std::min(best, segment_point_distance(origins.p[segments[i].first], origins.p[segments[i].second], c) -
                                segment_radii[i] - s.radius);
    best = std::min(best, (origins.p[origins.count - 1] - c).norm() - tool_radius - s.radius);
  }
  return best;
}

}  // namespace rrr::planner
