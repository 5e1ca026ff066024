#pragma once
// Test helper: the RRR's links as the tests draw them, independently of the
// planner's capsules (seed geometry, q2 absolute, the shipped L2 = 0.4 m
// shoulder-elbow and L3 = 0.35 m elbow-tip): the smallest distance from the
// circle (cx, cy, r) in the arm's plane to the two link capsules (0.05 m)
// and the tool circle (0.05 m), sampling each link at 200 points (an
// overestimate by at most 1 mm). Units: rad, m.
#include <algorithm>
#include <cmath>

namespace rrr::test {

inline double rrr_sampled_clearance(double q1, double q2, double cx, double cy, double r) {
  const double ex = 0.4 * std::cos(q1), ey = 0.4 * std::sin(q1);
  const double tx = ex + 0.35 * std::cos(q2), ty = ey + 0.35 * std::sin(q2);
  double best = std::hypot(tx - cx, ty - cy) - 0.05 - r;
  for (int i = 0; i <= 200; ++i) {
    const double s = i / 200.0;
    best = std::min(best, std::hypot(s * ex - cx, s * ey - cy) - 0.05 - r);
    best = std::min(best, std::hypot(ex + s * (tx - ex) - cx, ey + s * (ty - ey) - cy) - 0.05 - r);
  }
  return best;
}

}  // namespace rrr::test
