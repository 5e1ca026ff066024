#pragma once
/// \file nmpc_planner.hpp
/// Nonlinear model-predictive planning for a serial arm: one multiple-shooting
/// optimal-control problem over N intervals of dt, solved by CasADi.
///
/// Decision variables w = (x_0, u_0, x_1, ..., u_{N-1}, x_N), x_k = (q_k, qd_k),
/// u_k = qdd_k. The input is the joint acceleration; the torque is a
/// constraint through the arm's inverse dynamics:
///
///   x_{k+1} = (q_k + qd_k dt + u_k dt^2/2,  qd_k + u_k dt)     (exact for a constant u_k)
///   -tau_max <= ID(q_k, qd_k, u_k) <= tau_max                  (at each interval's start)
///   q_min <= q_k <= q_max,  |qd_k| <= qd_max,  x_0 = the measured state,
///   qd_N = 0                                                   (terminal set)
///   |p(q(t)) - c_j(t)|^2 >= (r_link + r_j + margin)^2          (every link capsule and
///                                                                the tool sphere, each sphere j)
///
/// Why acceleration and not torque as the input: the dynamics are then linear
/// and integrate exactly (no Runge-Kutta error between the plan and what it
/// promises), the loop gets q, qd and qdd of the plan exactly (plan.hpp),
/// and the nonlinearity sits in the constraints, where inverse dynamics (RNEA)
/// is cheaper than forward dynamics (no M^-1).
///
/// Why the terminal set qd_N = 0: a state at rest is held by the gravity
/// torque (assumed within the limits; not a constraint at x_N); so, for
/// static obstacles and a measured state on the last plan, the shifted last
/// plan, extended by holding, is feasible at the next sample (recursive
/// feasibility). Tracking error or a moving sphere can break that: the
/// clearance rows have no slack yet, and an infeasible solve is refused (the
/// last plan stays). The goal is reached through the cost
///   sum_k w_q |q_k - q_goal|^2 + w_qd |qd_k|^2 + w_qdd |u_k|^2 + w_terminal |q_N - q_goal|^2.
///
/// The cost is a sum of squares |R(w)|^2, so each SQP step uses the
/// Gauss-Newton Hessian 2 J_R^T J_R (positive definite, no constraint
/// curvature): a real-time iteration is one such step, warm-started from the
/// last solution shifted by the elapsed intervals. Derivatives come from
/// CasADi's automatic differentiation of the symbolic model
/// (symbolic_arm.hpp).
///
/// Thread: not real-time. Building the problem and each solve allocate; run
/// it on a planner thread (or synchronously in offline runs), never on the
/// loop's thread. One instance per thread.

#include <memory>
#include <string>
#include <vector>

#include "core/robot_description.hpp"
#include "planner/plan.hpp"
#include "planner/planner_settings.hpp"

namespace rrr::planner {

/// What one solve did.
struct SolveReport {
  bool accepted = false;      ///< the plan is finite and within the tolerances below
  std::string status;         ///< the solver's return status (CasADi's), or why it was refused
  int iterations = 0;         ///< SQP iterations
  double solve_time_s = 0.0;  ///< wall time of the solver call, s
  double qp_time_s = 0.0;     ///< of which in the QP solver, s (CasADi's t_wall_QP)
  /// The full-convergence solver ran (the first solve, or SolveMode::kFullConvergence):
  /// SQP iterations up to max_sqp_iterations; `converged` says whether it met its tolerance.
  bool full_convergence = false;
  bool converged = false;     ///< the full-convergence solver met sqp_tolerance (a plan at the limit may still be accepted)
  double cost = 0.0;          ///< |R(w)|^2 at the returned plan
  /// The smallest distance between a link capsule (or the tool sphere) and
  /// an obstacle over the plan's checked points, m (negative: they overlap;
  /// +inf without obstacles). The margin is not subtracted.
  double min_clearance_m = 0.0;
  double dynamics_violation = 0.0;  ///< max |x_{k+1} - f(x_k, u_k)| (rad or rad/s)
  double torque_violation_Nm = 0.0; ///< max amount a planned torque exceeds its limit, N m
  double bound_violation = 0.0;     ///< max amount a state leaves its bounds (rad or rad/s)
};

class NmpcPlanner {
 public:
  /// Builds the problem for `arm` (its joint limits: q_min/q_max, qd_max,
  /// tau_max, infinities allowed). Throws std::invalid_argument naming a
  /// setting out of range, or an arm with more joints than Plan holds.
  NmpcPlanner(const RobotDescription& arm, const PlannerSettings& settings);
  ~NmpcPlanner();
  NmpcPlanner(const NmpcPlanner&) = delete;
  NmpcPlanner& operator=(const NmpcPlanner&) = delete;

  /// Plans from the measured state (q rad, qd rad/s) at time t (s) to q_goal
  /// (rad, within the joint limits) around `obstacles` (at most
  /// settings().max_obstacles; centres at time t, moving on at their
  /// velocity). On
  /// acceptance writes `out` (out.t0 = t) and keeps it as the next warm
  /// start; otherwise leaves `out` alone. The first solve after construction
  /// or reset() runs the full-convergence solver.
  SolveReport solve(double t, const JointVector& q, const JointVector& qd, const JointVector& q_goal,
                    const std::vector<SphereObstacle>& obstacles, Plan& out);

  /// Forgets the warm start: the next solve converges fully from rest at q.
  void reset() noexcept;

  const PlannerSettings& settings() const noexcept { return settings_; }
  int dof() const noexcept { return n_; }
  /// Link segments the capsules cover (pairs of frame-origin indices, as
  /// ArmModel::frame_origins() numbers them) and their radii, m.
  const std::vector<std::pair<int, int>>& segments() const noexcept { return segments_; }
  const std::vector<double>& segment_radii() const noexcept { return segment_radii_; }
  int decision_variables() const noexcept;
  int constraints() const noexcept;

 private:
  struct Problem;  // the CasADi functions and solvers (nmpc_planner.cpp)
  PlannerSettings settings_;
  int n_ = 0;
  std::vector<std::pair<int, int>> segments_;
  std::vector<double> segment_radii_;
  std::unique_ptr<Problem> problem_;
};

}  // namespace rrr::planner
