#pragma once
// Test helper: the clearance between an arm and a sphere by sampling, as an
// independent check of the planner's closed-form capsule distance
// (planner/capsule_clearance.hpp): each link a capsule of radius r_link
// around the segment between two of core's ArmModel::frame_origins(), the
// tool a sphere of radius r_tool at the last origin; each segment sampled at
// 200 points (an overestimate by at most half a step).
#include <Eigen/Core>
#include <algorithm>
#include <utility>
#include <vector>

#include "core/arm_model.hpp"

namespace rrr::test {

inline double sampled_clearance(const ArmModel& model, const JointVector& q, const Eigen::Vector3d& c, double r,
                                const std::vector<std::pair<int, int>>& segments, const std::vector<double>& r_link,
                                double r_tool) {
  const FrameOrigins f = model.frame_origins(q);
  double best = (f.p[f.count - 1] - c).norm() - r_tool - r;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Eigen::Vector3d a = f.p[segments[s].first], b = f.p[segments[s].second];
    for (int i = 0; i <= 200; ++i) {
      const Eigen::Vector3d p = a + (b - a) * (i / 200.0);
      best = std::min(best, (p - c).norm() - r_link[s] - r);
    }
  }
  return best;
}

}  // namespace rrr::test
