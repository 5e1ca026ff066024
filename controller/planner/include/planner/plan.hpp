#pragma once
/// \file plan.hpp
/// A planned motion as the loop follows it: the nodes of the multiple-shooting
/// solution, k = 0..N, at times t0 + k dt, with a constant joint acceleration
/// over each interval. Between nodes the motion is exactly the one the
/// planner's dynamics describe (a double integrator per joint):
///
///   q(t)   = q_k + qd_k s + qdd_k s^2 / 2,   s = t - t0 - k dt in [0, dt]
///   qd(t)  = qd_k + qdd_k s
///   qdd(t) = qdd_k
///
/// so q and qd are continuous at every node, and sample() is exact (no
/// spline fitted through the nodes). After the last node the plan holds
/// q_N with qd = qdd = 0 (the terminal constraint qd_N = 0 makes that
/// continuous).
///
/// Fixed-size storage: a Plan is copied and sampled without allocation, on
/// the loop's thread. Units: t s, q rad, qd rad/s, qdd rad/s^2.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "core/joint_vector.hpp"

namespace rrr::planner {

inline constexpr int kMaxHorizon = 100;  ///< the most intervals a Plan holds

struct PlanPoint {
  JointVector q;    ///< rad
  JointVector qd;   ///< rad/s
  JointVector qdd;  ///< rad/s^2
};

struct Plan {
  using NodeMatrix = Eigen::Matrix<double, kMaxJoints, kMaxHorizon + 1>;
  int dof = 0;        ///< n joints
  int horizon = 0;    ///< N intervals (0: no plan)
  double t0 = 0.0;    ///< time of node 0, s
  double dt = 0.05;   ///< interval length, s
  NodeMatrix q = NodeMatrix::Zero();    ///< column k: q_k, rad
  NodeMatrix qd = NodeMatrix::Zero();   ///< column k: qd_k, rad/s
  NodeMatrix qdd = NodeMatrix::Zero();  ///< column k < N: the acceleration over interval k, rad/s^2

  bool empty() const noexcept { return horizon <= 0; }

  /// Copies `other`'s nodes in use only (dof x (horizon + 1) of each matrix,
  /// 1.5 kB for the RRR's 20 intervals, against 17 kB for the whole): what
  /// the loop does on the tick a plan arrives. The rest of this plan's
  /// storage is left as it was, and never read.
  void assign_used(const Plan& other) noexcept {
    dof = other.dof;
    horizon = other.horizon;
    t0 = other.t0;
    dt = other.dt;
    const int cols = horizon + 1;
    q.topLeftCorner(dof, cols) = other.q.topLeftCorner(dof, cols);
    qd.topLeftCorner(dof, cols) = other.qd.topLeftCorner(dof, cols);
    qdd.topLeftCorner(dof, cols) = other.qdd.topLeftCorner(dof, cols);
  }
  double end_time() const noexcept { return t0 + horizon * dt; }

  /// The planned state at time t (s). Before t0: node 0's state, extrapolated
  /// along interval 0 (it is the same quadratic); after the end: q_N at rest.
  PlanPoint sample(double t) const noexcept {
    PlanPoint p;
    p.q = q.col(0).head(dof);
    p.qd = qd.col(0).head(dof);
    p.qdd = JointVector::Zero(dof);
    if (empty()) return p;
    const double u = (t - t0) / dt;
    if (!(u < horizon)) {  // at or after the end, and NaN
      p.q = q.col(horizon).head(dof);
      p.qd = qd.col(horizon).head(dof);
      return p;
    }
    const int k = std::clamp(static_cast<int>(std::floor(u)), 0, horizon - 1);
    const double s = t - t0 - k * dt;
    p.q = q.col(k).head(dof) + s * qd.col(k).head(dof) + 0.5 * s * s * qdd.col(k).head(dof);
    p.qd = qd.col(k).head(dof) + s * qdd.col(k).head(dof);
    p.qdd = qdd.col(k).head(dof);
    return p;
  }
};

}  // namespace rrr::planner
