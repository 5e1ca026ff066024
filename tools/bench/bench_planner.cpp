// bench_planner: the time per solve of the NMPC planner (controller/planner),
// for the RRR and the PUMA 560 at the horizon (N = 20, dt = 50 ms).
//
// Each arm moves from a start to a goal around one sphere. The first solve
// converges fully; then every sample is one real-time iteration (RTI) from
// the state the last plan predicts one interval on (nominal tracking), until
// the goal is reached or --steps run out. Prints the RTI time per solve
// (median, p99, max) and the full-convergence time over --repeats cold
// solves, and with --json writes the figures.
//
//   bench_planner [--robot rrr|puma560|both] [--qp qrqp|osqp|qpoases|daqp|proxqp]
//                 [--horizon 20] [--dt 0.05] [--steps 60] [--repeats 5] [--json FILE]
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "bench_common.hpp"
#include "core/robot_description.hpp"
#include "planner/nmpc_planner.hpp"
#include "planner/solve_times.hpp"

namespace {

using rrr::JointVector;
using namespace rrr::planner;

struct Scenario {
  rrr::RobotDescription arm;
  JointVector q0, goal;
  std::vector<SphereObstacle> obstacles;
};

Scenario scenario(const std::string& robot) {
  Scenario s;
  if (robot == "rrr") {
    s.arm = rrr::rrr_description();
    s.q0 = JointVector(3);
    s.q0 << -0.3, 0.2, 0.0;
    s.goal = JointVector(3);
    s.goal << 1.2, 1.9, 0.5;
    SphereObstacle o;
    o.center = Eigen::Vector3d(0.45, 0.45, 0.0);
    o.radius = 0.08;
    s.obstacles = {o};
  } else {
    s.arm = rrr::puma560_description();
    s.q0 = JointVector::Zero(6);
    s.q0 << 0.0, -0.5, 0.5, 0.0, 0.3, 0.0;
    s.goal = JointVector(6);
    s.goal << 1.2, -0.6, 0.2, 0.4, 0.6, 0.3;  // within the joint limits (q2 >= -45 deg, q3 <= 45 deg)
    SphereObstacle o;
    o.center = Eigen::Vector3d(0.45, 0.35, 0.2);
    o.radius = 0.1;
    s.obstacles = {o};
  }
  return s;
}

nlohmann::json run(const std::string& robot, const PlannerSettings& settings, int steps, int repeats) {
  const Scenario sc = scenario(robot);
  const auto t_build = std::chrono::steady_clock::now();
  NmpcPlanner planner(sc.arm, settings);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count();

  // Full convergence from a cold start, `repeats` times.
  std::vector<double> full_ms;
  int full_iterations = 0;
  Plan plan;
  for (int r = 0; r < repeats; ++r) {
    planner.reset();
    const SolveReport rep = planner.solve(0.0, sc.q0, JointVector::Zero(sc.q0.size()), sc.goal, sc.obstacles, plan);
    if (!rep.accepted) std::cerr << robot << ": cold solve not accepted: " << rep.status << "\n";
    full_ms.push_back(1e3 * rep.solve_time_s);
    full_iterations = rep.iterations;
  }
  // Real-time iterations along the nominal closed loop.
  std::vector<double> rti_ms, qp_ms;
  int refused = 0;
  double t = 0.0, min_clearance = INFINITY;
  JointVector q = sc.q0, qd = JointVector::Zero(sc.q0.size());
  for (int k = 0; k < steps; ++k) {
    const PlanPoint next = plan.sample(t + settings.dt);
    t += settings.dt;
    q = next.q;
    qd = next.qd;
    const SolveReport rep = planner.solve(t, q, qd, sc.goal, sc.obstacles, plan);
    if (!rep.accepted) ++refused;
    rti_ms.push_back(1e3 * rep.solve_time_s);
    qp_ms.push_back(1e3 * rep.qp_time_s);
    min_clearance = std::min(min_clearance, rep.min_clearance_m);
  }
  const double error = (q - sc.goal).cwiseAbs().maxCoeff();
  std::cout << std::fixed << std::setprecision(3) << robot << " (" << planner.decision_variables() << " variables, "
            << planner.constraints() << " constraints, " << settings.qp_solver << "): build " << build_s << " s\n"
            << "  RTI per solve: median " << nearest_rank_percentile(rti_ms, 0.5) << " ms, p99 " << nearest_rank_percentile(rti_ms, 0.99)
            << " ms, max " << nearest_rank_percentile(rti_ms, 1.0) << " ms over " << rti_ms.size() << " (" << refused
            << " refused), of which QP median " << nearest_rank_percentile(qp_ms, 0.5) << " ms\n"
            << "  full convergence (cold): median " << nearest_rank_percentile(full_ms, 0.5) << " ms, max "
            << nearest_rank_percentile(full_ms, 1.0) << " ms, " << full_iterations << " SQP iterations\n"
            << std::setprecision(5) << "  after " << steps << " samples: |q - goal|_max " << error
            << " rad, min planned clearance " << min_clearance << " m\n";
  return {{"robot", robot},
          {"qp_solver", settings.qp_solver},
          {"horizon", settings.horizon},
          {"dt_s", settings.dt},
          {"variables", planner.decision_variables()},
          {"constraints", planner.constraints()},
          {"build_s", build_s},
          {"rti_ms", {{"median", nearest_rank_percentile(rti_ms, 0.5)}, {"p99", nearest_rank_percentile(rti_ms, 0.99)}, {"max", nearest_rank_percentile(rti_ms, 1.0)}}},
          {"rti_refused", refused},
          {"full_ms", {{"median", nearest_rank_percentile(full_ms, 0.5)}, {"max", nearest_rank_percentile(full_ms, 1.0)}}},
          {"full_iterations", full_iterations},
          {"final_error_rad", error},
          {"min_planned_clearance_m", min_clearance}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Time per solve of the NMPC planner (RTI and full convergence)"};
  std::string robot = "both", json_path;
  PlannerSettings settings;
  int steps = 60, repeats = 5;
  app.add_option("--robot", robot, "rrr, puma560 or both")->check(CLI::IsMember({"rrr", "puma560", "both"}));
  app.add_option("--qp", settings.qp_solver, "QP solver of each SQP step")
      ->check(CLI::IsMember({"hpipm", "qrqp", "osqp", "qpoases", "daqp", "proxqp"}));
  app.add_option("--horizon", settings.horizon, "intervals N")->check(CLI::Range(1, kMaxHorizon));
  app.add_option("--dt", settings.dt, "interval, s")->check(CLI::Range(1e-3, 1.0));
  app.add_option("--steps", steps, "real-time iterations")->check(CLI::Range(1, 100000));
  app.add_option("--repeats", repeats, "cold full-convergence solves")->check(CLI::Range(1, 1000));
  app.add_option("--json", json_path, "write the figures here");
  app.add_option("--max-obstacles", settings.max_obstacles, "obstacle slots")->check(CLI::Range(1, 16));
  app.add_option("--points", settings.points_per_interval, "collision points per interval")->check(CLI::Range(1, 8));
  app.add_flag("--jit", settings.jit, "compile the problem's functions (CasADi JIT)");
  app.add_flag("--verbose", settings.verbose, "print the solver's iterations");
  rrr::bench::parse_or_exit(app, argc, argv);
  nlohmann::json out = nlohmann::json::array();
  for (const std::string r : {"rrr", "puma560"})
    if (robot == "both" || robot == r) out.push_back(run(r, settings, steps, repeats));
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
