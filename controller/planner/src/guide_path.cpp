#include "planner/guide_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "planner/capsule_clearance.hpp"

namespace rrr::planner {

namespace {

double clearance_at(const ArmModel& model, const CollisionBodies& b, const std::vector<SphereObstacle>& spheres,
                    const JointVector& q) {
  return min_clearance(model.frame_origins(q), b.segments, b.segment_radii, b.tool_radius, spheres);
}

/// A tree of RRT-Connect: configurations and each one's parent (-1 at the root).
struct Tree {
  std::vector<JointVector> q;
  std::vector<int> parent;
  int nearest(const JointVector& x) const {
    int best = 0;
    double d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < static_cast<int>(q.size()); ++i) {
      const double di = (q[i] - x).squaredNorm();
      if (di < d) {
        d = di;
        best = i;
      }
    }
    return best;
  }
  /// The configurations from node i back to the root.
  std::vector<JointVector> to_root(int i) const {
    std::vector<JointVector> out;
    for (; i >= 0; i = parent[i]) out.push_back(q[i]);
    return out;
  }
};

enum class Extend { kTrapped, kAdvanced, kReached };

}  // namespace

std::optional<std::string> validate(const GuideSettings& s) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!(std::isfinite(s.clearance) && s.clearance >= 0)) return "guide.clearance must be finite and >= 0 m";
  if (!(std::isfinite(s.fallback_clearance) && s.fallback_clearance >= 0 && s.fallback_clearance <= s.clearance))
    return "guide.fallback_clearance must be finite, >= 0 m and <= guide.clearance";
  if (!positive(s.check_step)) return "guide.check_step must be finite and > 0 rad";
  if (!positive(s.extend_step)) return "guide.extend_step must be finite and > 0 rad";
  if (s.max_samples < 1) return "guide.max_samples must be >= 1";
  if (s.shortcut_tries < 0) return "guide.shortcut_tries must be >= 0";
  if (!positive(s.unlimited_span)) return "guide.unlimited_span must be finite and > 0 rad";
  if (!positive(s.lookahead)) return "guide.lookahead must be finite and > 0 rad";
  return std::nullopt;
}

double segment_clearance(const ArmModel& model, const CollisionBodies& bodies,
                         const std::vector<SphereObstacle>& spheres, const JointVector& a, const JointVector& b,
                         double check_step) {
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / check_step)));
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    best = std::min(best, clearance_at(model, bodies, spheres, a + s * (b - a)));
  }
  return best;
}

namespace {

GuidePath search(const RobotDescription& arm, const ArmModel& model, const CollisionBodies& bodies,
                 const std::vector<SphereObstacle>& spheres, const JointVector& start, const JointVector& goal,
                 const GuideSettings& g) {
  const int n = arm.dof();
  GuidePath out;
  if (start.size() != n || goal.size() != n || !start.allFinite() || !goal.allFinite()) {
    out.status = "the start and the goal must be " + std::to_string(n) + " finite values each";
    return out;
  }
  // A start or goal closer to a sphere than the clearance lowers it to 90 %
  // of its own clearance (the path must leave from there); one that touches
  // a sphere has no path.
  const double c_start = clearance_at(model, bodies, spheres, start);
  const double c_goal = clearance_at(model, bodies, spheres, goal);
  if (!(c_start > 0.0)) {
    out.status = "the start touches an obstacle (clearance " + std::to_string(c_start) + " m)";
    return out;
  }
  if (!(c_goal > 0.0)) {
    out.status = "the goal touches an obstacle (clearance " + std::to_string(c_goal) + " m)";
    return out;
  }
  const double clearance = std::min({g.clearance, 0.9 * c_start, 0.9 * c_goal});
  out.clearance = clearance;
  // The sampling box: the joint limits, or the span around start and goal.
  JointVector lo(n), hi(n);
  for (int j = 0; j < n; ++j) {
    const double a = std::min(start[j], goal[j]), b = std::max(start[j], goal[j]);
    lo[j] = std::isfinite(arm.joints[j].q_min) ? arm.joints[j].q_min : a - g.unlimited_span;
    hi[j] = std::isfinite(arm.joints[j].q_max) ? arm.joints[j].q_max : b + g.unlimited_span;
  }
  std::mt19937_64 rng(g.seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };  // [0, 1)
  auto free_segment = [&](const JointVector& a, const JointVector& b) {
    return segment_clearance(model, bodies, spheres, a, b, g.check_step) >= clearance;
  };
  // RRT-Connect's EXTEND: one step of at most extend_step towards x.
  auto extend = [&](Tree& T, const JointVector& x) {
    const int i = T.nearest(x);
    const JointVector d = x - T.q[i];
    const double dist = d.norm();
    const bool reaches = dist <= g.extend_step;
    const JointVector q_new = reaches ? x : JointVector(T.q[i] + (g.extend_step / dist) * d);
    if (!free_segment(T.q[i], q_new)) return Extend::kTrapped;
    T.q.push_back(q_new);
    T.parent.push_back(i);
    return reaches ? Extend::kReached : Extend::kAdvanced;
  };

  Tree from_start{{start}, {-1}}, from_goal{{goal}, {-1}};
  Tree* a = &from_start;
  Tree* b = &from_goal;
  std::vector<JointVector> path;
  if (free_segment(start, goal)) path = {start, goal};
  for (int s = 0; path.empty() && s < g.max_samples; ++s) {
    out.samples = s + 1;
    JointVector x(n);
    for (int j = 0; j < n; ++j) x[j] = lo[j] + uniform() * (hi[j] - lo[j]);
    if (extend(*a, x) != Extend::kTrapped) {
      const JointVector q_new = a->q.back();
      Extend r = Extend::kAdvanced;  // CONNECT: extend b towards q_new until reached or trapped
      while (r == Extend::kAdvanced) r = extend(*b, q_new);
      if (r == Extend::kReached) {
        std::vector<JointVector> pa = a->to_root(static_cast<int>(a->q.size()) - 1);
        std::vector<JointVector> pb = b->to_root(static_cast<int>(b->q.size()) - 1);
        // pa runs q_new -> a's root, pb q_new -> b's root: root_a .. q_new .. root_b.
        std::reverse(pa.begin(), pa.end());
        path = pa;
        path.insert(path.end(), pb.begin() + 1, pb.end());
        if (a == &from_goal) std::reverse(path.begin(), path.end());
      }
    }
    std::swap(a, b);
  }
  if (path.empty()) {
    out.status = "no collision-free path found in " + std::to_string(g.max_samples) + " samples";
    return out;
  }
  // Shortcuts: join two random waypoints where the straight segment is free.
  for (int t = 0; t < g.shortcut_tries && path.size() > 2; ++t) {
    const auto m = static_cast<double>(path.size());
    int i = static_cast<int>(uniform() * m), j = static_cast<int>(uniform() * m);
    if (i > j) std::swap(i, j);
    if (j - i < 2) continue;
    if (free_segment(path[i], path[j])) path.erase(path.begin() + i + 1, path.begin() + j);
  }
  out.found = true;
  out.status = "found";
  out.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    out.length += (path[i + 1] - path[i]).norm();
    out.min_clearance = std::min(out.min_clearance,
                                 segment_clearance(model, bodies, spheres, path[i], path[i + 1], g.check_step));
  }
  out.waypoints = std::move(path);
  return out;
}

}  // namespace

GuidePath plan_guide_path(const RobotDescription& arm, const ArmModel& model, const CollisionBodies& bodies,
                          const std::vector<SphereObstacle>& spheres, const JointVector& start,
                          const JointVector& goal, const GuideSettings& g) {
  if (auto e = validate(g)) throw std::invalid_argument(*e);
  GuidePath first = search(arm, model, bodies, spheres, start, goal, g);
  // The fallback only where it lowers the clearance the first search kept
  // (a start or goal near a sphere may have lowered it already).
  if (first.found || first.samples == 0 || g.fallback_clearance >= first.clearance) return first;
  GuideSettings narrow = g;
  narrow.clearance = g.fallback_clearance;
  GuidePath second = search(arm, model, bodies, spheres, start, goal, narrow);
  second.samples += first.samples;
  if (!second.found) {
    std::ostringstream text;
    text << second.status << " with " << second.clearance << " m clearance, nor with " << first.clearance << " m";
    second.status = text.str();
  }
  return second;
}

GuideFollower::GuideFollower(GuidePath path, double lookahead) : path_(std::move(path)), lookahead_(lookahead) {
  if (!path_.found || path_.waypoints.empty()) throw std::invalid_argument("guide: no path to follow");
  if (!(std::isfinite(lookahead) && lookahead > 0)) throw std::invalid_argument("guide.lookahead must be > 0 rad");
  arc_.push_back(0.0);
  for (std::size_t i = 0; i + 1 < path_.waypoints.size(); ++i)
    arc_.push_back(arc_.back() + (path_.waypoints[i + 1] - path_.waypoints[i]).norm());
}

JointVector GuideFollower::point_at(double s) const {
  const auto& w = path_.waypoints;
  if (s <= 0.0) return w.front();
  for (std::size_t i = 0; i + 1 < w.size(); ++i)
    if (s <= arc_[i + 1]) {
      const double L = arc_[i + 1] - arc_[i];
      return L > 0 ? JointVector(w[i] + ((s - arc_[i]) / L) * (w[i + 1] - w[i])) : w[i + 1];
    }
  return w.back();
}

std::vector<JointVector> GuideFollower::rest() const {
  std::vector<JointVector> out{point_at(progress_)};
  for (std::size_t i = 0; i < path_.waypoints.size(); ++i)
    if (arc_[i] > progress_) out.push_back(path_.waypoints[i]);
  return out;
}

JointVector GuideFollower::sub_goal(const JointVector& q) {
  // The nearest point of the path at or beyond the progress so far, looked
  // for within one lookahead of it (the progress moves on, never back).
  const auto& w = path_.waypoints;
  double best_s = progress_, best_d = (point_at(progress_) - q).squaredNorm();
  const double s_end = std::min(arc_.back(), progress_ + lookahead_);
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double L = arc_[i + 1] - arc_[i];
    if (L <= 0 || arc_[i + 1] < progress_ || arc_[i] > s_end) continue;
    const JointVector d = w[i + 1] - w[i];
    const double t = std::clamp((q - w[i]).dot(d) / (L * L), 0.0, 1.0);
    const double s = std::clamp(arc_[i] + t * L, progress_, s_end);
    const double di = (point_at(s) - q).squaredNorm();
    if (di < best_d) {
      best_d = di;
      best_s = s;
    }
  }
  progress_ = best_s;
  return point_at(progress_ + lookahead_);
}

}  // namespace rrr::planner
