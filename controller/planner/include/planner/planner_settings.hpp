#pragma once
/// \file planner_settings.hpp
/// What the nonlinear MPC planner (nmpc_planner.hpp) is asked to do: its
/// horizon, weights, obstacle formulation and solver, and the obstacles and
/// goal of one solve. Plain data; validate() names the first value out of
/// range. Units: s, m, rad, and the weights' units as stated.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace rrr::planner {

/// How obstacles enter the problem.
enum class ObstacleMode {
  kConstraint,  ///< hard constraints: every link capsule and the tool sphere keep clear of every sphere
  kPenalty,     ///< the seed author's formulation: the same clearances as a cost term only
};
const char* to_string(ObstacleMode mode) noexcept;
/// "constraint" or "penalty"; nothing for another word.
std::optional<ObstacleMode> obstacle_mode_from_string(const std::string& word) noexcept;

/// How far each solve goes.
enum class SolveMode {
  kRealTimeIteration,  ///< one Gauss-Newton SQP step per sample, warm-started from the shifted last solution
  kFullConvergence,    ///< SQP iterations until converged (offline planning, and the first solve)
};
const char* to_string(SolveMode mode) noexcept;
std::optional<SolveMode> solve_mode_from_string(const std::string& word) noexcept;

/// A sphere obstacle (a circle in the RRR's plane: its z is 0), moving at a
/// constant velocity: centre(t) = center + velocity (t - t_plan).
struct SphereObstacle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    ///< in frame {0}, m
  double radius = 0.1;                                 ///< m, > 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s
};

struct PlannerSettings {
  int horizon = 20;    ///< N, shooting intervals
  double dt = 0.05;    ///< interval length, s
  ObstacleMode obstacle_mode = ObstacleMode::kConstraint;
  SolveMode solve_mode = SolveMode::kRealTimeIteration;
  int max_obstacles = 3;  ///< sphere slots in the problem (fewer given: the rest are parked far away)
  /// Capsule radius of each link segment (one value: every segment), m.
  /// Empty: 0.05 m for the RRR, 0.08 m for any other arm.
  std::vector<double> link_radius;
  double tool_radius = 0.05;  ///< sphere around the tool origin, m
  /// Clearance the constraint keeps beyond touching at the checked points, m:
  /// room for the tracking error and for the motion between the checked
  /// points (not a bound on it: a fast link moves further than this).
  double clearance_margin = 0.02;
  /// Checked points per interval, at s = i / points of it: 1 checks the
  /// nodes, 2 also each interval's midpoint (the plan's state there is the
  /// double integrator's, exactly).
  int points_per_interval = 2;
  // Cost, summed over the nodes k = 0..N-1, plus the terminal term at N:
  //   l = w_q |q_k - q_goal|^2 + w_qd |qd_k|^2 + w_qdd |qdd_k|^2,  l_N = w_terminal |q_N - q_goal|^2
  double w_q = 100.0;         ///< 1/rad^2
  double w_qd = 1.0;          ///< s^2/rad^2
  double w_qdd = 1e-3;        ///< s^4/rad^2
  double w_terminal = 1e3;    ///< 1/rad^2
  double w_penalty = 1e4;     ///< 1/m^2, penalty mode: w max(0, clearance_needed - distance)^2
  /// CasADi QP solver of each SQP step: "hpipm" (structure-exploiting
  /// interior point; the fastest measured, bench_planner), or "qrqp",
  /// "osqp", "qpoases", "daqp", "proxqp".
  std::string qp_solver = "hpipm";
  int max_sqp_iterations = 50;  ///< full convergence only
  double sqp_tolerance = 1e-6;  ///< full convergence: primal and dual tolerance
  /// Compile the problem's functions to machine code at construction
  /// (CasADi's JIT through the system C compiler) instead of evaluating
  /// them in CasADi's virtual machine: slower to build, faster per solve.
  bool jit = false;
  bool verbose = false;         ///< print the solver's iterations (stdout)
};

/// The first setting out of range, named ("planner.horizon must be ..."), or nothing.
std::optional<std::string> validate(const PlannerSettings& s);
/// The first obstacle out of range (non-finite, radius <= 0), named by index.
std::optional<std::string> validate(const std::vector<SphereObstacle>& obstacles);

}  // namespace rrr::planner
