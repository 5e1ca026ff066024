#include "planner/nmpc_planner.hpp"

#include <casadi/casadi.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "planner/symbolic_arm.hpp"

namespace rrr::planner {

using casadi::DM;
using casadi::Function;
using casadi::SX;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Where an unused obstacle slot is parked, m from the base on every axis.
constexpr double kParkedAt = 1e3;
/// Parameters per obstacle slot: centre (3), velocity (3), radius.
constexpr int kObstacleParameters = 7;

/// |closest point of segment [a, b] to c - c|^2, with the segment's constant
/// length^2 L2: t* = clamp((c - a) . (b - a) / L2, 0, 1).
SX segment_distance_sq(const SX& a, const SX& b, const SX& c, double L2) {
  const SX ab = b - a;
  const SX t = fmin(fmax(SX::dot(c - a, ab) / L2, 0), 1);
  const SX d = a + t * ab - c;
  return SX::dot(d, d);
}
SX point_distance_sq(const SX& a, const SX& c) { return SX::dot(a - c, a - c); }

double default_link_radius(const RobotDescription& arm) { return arm.rrr_closed_form ? 0.05 : 0.08; }

casadi::Dict qp_options(const std::string& qp) {
  casadi::Dict o{{"error_on_fail", false}};
  if (qp == "qrqp") {
    o["print_iter"] = false;
    o["print_header"] = false;
    o["print_info"] = false;
  } else if (qp == "osqp") {
    o["osqp"] = casadi::Dict{{"verbose", false}, {"eps_abs", 1e-7}, {"eps_rel", 1e-7}, {"max_iter", 20000}};
    o["warm_start_primal"] = true;
    o["warm_start_dual"] = true;
  } else if (qp == "hpipm") {
    o["hpipm"] = casadi::Dict{{"mode", "speed_abs"}, {"iter_max", 30}, {"warm_start", 1}, {"res_g_max", 1e-5}, {"res_b_max", 1e-8}, {"res_d_max", 1e-8}, {"res_m_max", 1e-6}};
  } else if (qp == "qpoases") {
    o["printLevel"] = "none";
  }
  return o;
}

std::vector<double> to_vector(const DM& m) { return static_cast<std::vector<double>>(m); }

}  // namespace

/// The problem's CasADi functions, its bounds, and the warm start.
struct NmpcPlanner::Problem {
  int nx = 0, nu = 0, N = 0, nw = 0, ng = 0, np = 0;
  int block = 0;             // nx + nu: the variables of one interval
  int g_per_interval = 0;    // constraint rows of one interval
  int K = 0;                 // obstacle slots
  Function solver_full;      // sqpmethod, to convergence (cold starts, offline plans)
  // The real-time iteration, one Gauss-Newton SQP step done here rather
  // than by sqpmethod with max_iter = 1, which evaluates the Jacobians a
  // second time at the new point only to test convergence.
  Function linearisation;    // (w, p) -> g, J_g, grad f = 2 J_R^T R, H = 2 J_R^T J_R
  Function rti_qp;           // conic: min 1/2 dw' H dw + grad' dw, lbg - g <= J_g dw <= ubg - g
  std::vector<double> J_nz, H_nz, g_lin, grad_f;  // nonzeros of the linearisation's outputs
  Function residual;         // (w, p) -> R, cost = |R|^2
  Function constraints;      // (w, p) -> g
  Function clearances;       // (w, p) -> distance - radii at every checked point (m)
  std::vector<double> lbg, ubg;
  std::vector<int> g_kind;   // per row: 0 dynamics, 1 torque, 2 clearance
  std::vector<int> g_slot;   // per row: the obstacle slot of a clearance row, else -1
  std::vector<double> tau_max;  // per torque row, N m
  std::vector<double> lbx, ubx;  // without x_0, which each solve sets
  // Warm start: the last accepted solution and its multipliers.
  bool warm = false;
  double t_last = 0.0;
  std::vector<double> w, lam_x, lam_g;
};

NmpcPlanner::~NmpcPlanner() = default;

int NmpcPlanner::decision_variables() const noexcept { return problem_->nw; }
int NmpcPlanner::constraints() const noexcept { return problem_->ng; }

NmpcPlanner::NmpcPlanner(const RobotDescription& arm, const PlannerSettings& settings) : settings_(settings) {
  if (auto e = validate(settings)) throw std::invalid_argument(*e);
  if (auto e = validate(arm)) throw std::invalid_argument("planner: " + *e);
  n_ = arm.dof();
  if (n_ > kMaxJoints) throw std::invalid_argument("planner: at most " + std::to_string(kMaxJoints) + " joints");
  auto P = std::make_unique<Problem>();
  const int n = n_, N = settings.horizon, K = settings.max_obstacles;
  const double dt = settings.dt;
  P->nx = 2 * n;
  P->nu = n;
  P->N = N;
  P->K = K;
  P->block = P->nx + P->nu;
  P->nw = N * P->block + P->nx;
  P->np = n + kObstacleParameters * K;

  // The arm's geometry: the frame origins as a function of q, and the
  // segments between consecutive origins that have a length (constant along
  // a serial chain, so measured once at q = 0).
  const SX qs = SX::sym("q", n);
  const std::vector<SX> origins = symbolic_frame_origins(arm, qs);
  const Function origins_fn("frame_origins", {qs}, origins);
  const std::vector<DM> at_zero = origins_fn(std::vector<DM>{DM::zeros(n, 1)});
  std::vector<double> length_sq;
  for (int i = 0; i + 1 < static_cast<int>(at_zero.size()); ++i) {
    const std::vector<double> a = to_vector(at_zero[i]), b = to_vector(at_zero[i + 1]);
    const double L2 = (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]);
    if (L2 > 1e-12) {
      segments_.emplace_back(i, i + 1);
      length_sq.push_back(L2);
    }
  }
  const int S = static_cast<int>(segments_.size());
  if (settings.link_radius.empty()) {
    segment_radii_.assign(S, default_link_radius(arm));
  } else if (settings.link_radius.size() == 1) {
    segment_radii_.assign(S, settings.link_radius[0]);
  } else if (static_cast<int>(settings.link_radius.size()) == S) {
    segment_radii_ = settings.link_radius;
  } else {
    throw std::invalid_argument("planner.link_radius has " + std::to_string(settings.link_radius.size()) +
                                " values; the arm has " + std::to_string(S) +
                                " link segments (give one value, or one per segment)");
  }
  const int tool_index = static_cast<int>(origins.size()) - 1;

  // Inverse dynamics, as a function called at each node.
  const SX qd_s = SX::sym("qd", n), qdd_s = SX::sym("qdd", n);
  const Function id_fn("inverse_dynamics", {qs, qd_s, qdd_s},
                       {symbolic_inverse_dynamics(arm, qs, qd_s, qdd_s)});

  // Parameters: the goal, then each obstacle slot (centre, velocity, radius).
  const SX p = SX::sym("p", P->np);
  const SX q_goal = p(casadi::Slice(0, n));

  // Decision variables.
  std::vector<SX> x(N + 1), u(N);
  std::vector<SX> w_parts;
  for (int k = 0; k <= N; ++k) {
    x[k] = SX::sym("x_" + std::to_string(k), P->nx);
    w_parts.push_back(x[k]);
    if (k < N) {
      u[k] = SX::sym("u_" + std::to_string(k), P->nu);
      w_parts.push_back(u[k]);
    }
  }
  const SX w = SX::vertcat(w_parts);
  auto q_of = [&](int k) { return x[k](casadi::Slice(0, n)); };
  auto qd_of = [&](int k) { return x[k](casadi::Slice(n, 2 * n)); };

  const double sw_q = std::sqrt(settings.w_q), sw_qd = std::sqrt(settings.w_qd),
               sw_qdd = std::sqrt(settings.w_qdd), sw_T = std::sqrt(settings.w_terminal),
               sw_pen = std::sqrt(settings.w_penalty);
  const bool constrained = settings.obstacle_mode == ObstacleMode::kConstraint;

  std::vector<SX> R, g, clear;
  const std::vector<double> tau_limit = [&] {
    std::vector<double> t;
    for (const auto& j : arm.joints) t.push_back(j.tau_max);
    return t;
  }();
  for (int k = 0; k < N; ++k) {
    const SX qk = q_of(k), qdk = qd_of(k);
    R.push_back(sw_q * (qk - q_goal));
    R.push_back(sw_qd * qdk);
    R.push_back(sw_qdd * u[k]);
    // Continuity, written as HPIPM's stage structure wants it (the gap
    // A_k x_k + B_k u_k - x_{k+1}): x_{k+1} = f(x_k, u_k), the exact double integrator.
    const SX q_next = qk + dt * qdk + 0.5 * dt * dt * u[k], qd_next = qdk + dt * u[k];
    g.push_back(SX::vertcat({q_next, qd_next}) - x[k + 1]);
    for (int r = 0; r < P->nx; ++r) {
      P->lbg.push_back(0.0);
      P->ubg.push_back(0.0);
      P->g_kind.push_back(0);
      P->g_slot.push_back(-1);
      P->tau_max.push_back(0.0);
    }
    // Every other constraint of interval k is a function of (x_k, u_k) only
    // (the stage structure again): the state at the interval's end and at
    // its checked points is the double integrator's, exactly.
    // Torque at the interval's start (x_k, u_k), as direct multiple shooting
    // does; the terminal node holds at rest, within the limits by the
    // terminal set's argument.
    g.push_back(id_fn(std::vector<SX>{qk, qdk, u[k]})[0]);
    for (int j = 0; j < n; ++j) {
      P->lbg.push_back(-tau_limit[j]);
      P->ubg.push_back(tau_limit[j]);
      P->g_kind.push_back(1);
      P->g_slot.push_back(-1);
      P->tau_max.push_back(tau_limit[j]);
    }
    // Obstacles at the checked points of the interval, s = i / points.
    for (int i = 1; i <= settings.points_per_interval; ++i) {
      const double s = static_cast<double>(i) / settings.points_per_interval;
      const double tau = s * dt;
      const SX q_point = qk + tau * qdk + 0.5 * tau * tau * u[k];
      const std::vector<SX> pts = origins_fn(std::vector<SX>{q_point});
      const double t_rel = (k + s) * dt;
      for (int j = 0; j < K; ++j) {
        const int o = n + kObstacleParameters * j;
        const SX c = p(casadi::Slice(o, o + 3)) + t_rel * p(casadi::Slice(o + 3, o + 6));
        const SX r_obs = p(o + 6);
        auto add = [&](const SX& d2, double r_body) {
          const SX needed = r_body + r_obs + settings.clearance_margin;
          clear.push_back(sqrt(d2) - r_body - r_obs);
          if (constrained) {
            g.push_back(d2 - needed * needed);
            P->lbg.push_back(0.0);
            P->ubg.push_back(kInf);
            P->g_kind.push_back(2);
            P->g_slot.push_back(j);
            P->tau_max.push_back(0.0);
          } else {
            R.push_back(sw_pen * fmax(0, needed - sqrt(d2 + 1e-12)));
          }
        };
        for (int sgi = 0; sgi < S; ++sgi)
          add(segment_distance_sq(pts[segments_[sgi].first], pts[segments_[sgi].second], c, length_sq[sgi]),
              segment_radii_[sgi]);
        add(point_distance_sq(pts[tool_index], c), settings.tool_radius);
      }
    }
    if (k == 0) P->g_per_interval = static_cast<int>(P->lbg.size());
  }
  R.push_back(sw_T * (q_of(N) - q_goal));
  R.push_back(sw_qd * qd_of(N));

  const SX Rv = SX::vertcat(R), gv = SX::vertcat(g);
  P->ng = gv.size1();
  const SX cost = SX::dot(Rv, Rv);

  // Gauss-Newton Hessian of the Lagrangian: lam_f 2 J_R^T J_R.
  const SX lam_f = SX::sym("lam_f"), lam_g = SX::sym("lam_g", P->ng);
  const SX J = SX::jacobian(Rv, w);
  const SX H = lam_f * 2 * SX::mtimes(J.T(), J);
  const Function hess("gauss_newton_hessian", {w, p, lam_f, lam_g}, {H}, {"x", "p", "lam_f", "lam_g"},
                      {"hess_gamma_x_x"});

  const casadi::SXDict nlp{{"x", w}, {"p", p}, {"f", cost}, {"g", gv}};
  casadi::Dict qp = qp_options(settings.qp_solver);
  if (settings.qp_solver == "hpipm") {
    // The stage structure: N intervals, nx states at every node, nu inputs
    // and the interval's constraint rows at k < N, none at N.
    qp["N"] = N;
    qp["nx"] = std::vector<casadi_int>(N + 1, P->nx);
    std::vector<casadi_int> nu(N + 1, P->nu);
    nu[N] = 0;
    qp["nu"] = nu;
    std::vector<casadi_int> ng(N + 1, P->g_per_interval - P->nx);
    ng[N] = 0;
    qp["ng"] = ng;
  }
  casadi::Dict common{{"hess_lag", hess},
                      {"qpsol", settings.qp_solver},
                      {"qpsol_options", qp},
                      {"print_header", false},
                      {"print_iteration", settings.verbose},
                      {"print_status", false},
                      {"print_time", false},
                      {"error_on_fail", false}};
  if (settings.jit) {
    common["jit"] = true;
    common["compiler"] = "shell";
    common["jit_options"] = casadi::Dict{{"flags", std::vector<std::string>{"-O1"}}, {"verbose", false}};
  }
  casadi::Dict full = common;
  full["max_iter"] = settings.max_sqp_iterations;
  full["tol_pr"] = settings.sqp_tolerance;
  full["tol_du"] = settings.sqp_tolerance;
  casadi::Dict lin_options;
  if (settings.jit) {
    lin_options["jit"] = true;
    lin_options["compiler"] = "shell";
    lin_options["jit_options"] = common.at("jit_options");
  }
  const SX Jg = SX::jacobian(gv, w);
  P->linearisation = Function("linearisation", {w, p}, {gv, Jg, 2 * SX::mtimes(J.T(), Rv), 2 * SX::mtimes(J.T(), J)},
                              {"w", "p"}, {"g", "J_g", "grad_f", "H"}, lin_options);
  P->rti_qp = casadi::conic("nmpc_rti_qp", settings.qp_solver,
                            {{"h", P->linearisation.sparsity_out(3)}, {"a", P->linearisation.sparsity_out(1)}}, qp);
  P->g_lin.resize(P->ng);
  P->J_nz.resize(P->linearisation.nnz_out(1));
  P->grad_f.resize(P->nw);
  P->H_nz.resize(P->linearisation.nnz_out(3));
  P->solver_full = casadi::nlpsol("nmpc_full", "sqpmethod", nlp, full);
  P->residual = Function("residual", {w, p}, {Rv});
  P->constraints = Function("constraints", {w, p}, {gv});
  P->clearances = Function("clearances", {w, p}, {clear.empty() ? SX::zeros(0, 1) : SX::vertcat(clear)});

  // Variable bounds: joint and rate limits at every node, qd_N = 0.
  P->lbx.assign(P->nw, -kInf);
  P->ubx.assign(P->nw, kInf);
  for (int k = 0; k <= N; ++k) {
    const int o = k * P->block;
    for (int j = 0; j < n; ++j) {
      P->lbx[o + j] = arm.joints[j].q_min;
      P->ubx[o + j] = arm.joints[j].q_max;
      const double v = k == N ? 0.0 : arm.joints[j].qd_max;
      P->lbx[o + n + j] = -v;
      P->ubx[o + n + j] = v;
    }
  }
  problem_ = std::move(P);
}

void NmpcPlanner::reset() noexcept { problem_->warm = false; }

SolveReport NmpcPlanner::solve(double t, const JointVector& q, const JointVector& qd, const JointVector& q_goal,
                               const std::vector<SphereObstacle>& obstacles, Plan& out) {
  Problem& P = *problem_;
  const int n = n_, N = P.N;
  SolveReport report;
  if (q.size() != n || qd.size() != n || q_goal.size() != n || !q.allFinite() || !qd.allFinite() ||
      !q_goal.allFinite()) {
    report.status = "refused: the state and the goal must be " + std::to_string(n) + " finite values each";
    return report;
  }
  for (int j = 0; j < n; ++j)
    if (!(q_goal[j] >= P.lbx[j] && q_goal[j] <= P.ubx[j])) {
      report.status = "refused: the goal of joint " + std::to_string(j + 1) + " is outside its limits";
      return report;
    }
  if (static_cast<int>(obstacles.size()) > P.K) {
    report.status = "refused: " + std::to_string(obstacles.size()) + " obstacles, the problem has " +
                    std::to_string(P.K) + " slots (planner.max_obstacles)";
    return report;
  }
  if (auto e = validate(obstacles)) {
    report.status = "refused: " + *e;
    return report;
  }

  std::vector<double> pv(P.np, 0.0);
  for (int j = 0; j < n; ++j) pv[j] = q_goal[j];
  for (int j = 0; j < P.K; ++j) {
    double* o = pv.data() + n + kObstacleParameters * j;
    if (j < static_cast<int>(obstacles.size())) {
      for (int a = 0; a < 3; ++a) {
        o[a] = obstacles[j].center[a];
        o[3 + a] = obstacles[j].velocity[a];
      }
      o[6] = obstacles[j].radius;
    } else {
      o[0] = o[1] = o[2] = kParkedAt;
    }
  }

  // The initial guess: the last plan shifted by the intervals elapsed since
  // it (its tail held at rest at x_N), or rest at the measured q.
  std::vector<double> w0(P.nw, 0.0), lam_x0(P.nw, 0.0), lam_g0(P.ng, 0.0);
  const bool warm = P.warm;
  if (warm) {
    const int shift = std::clamp(static_cast<int>(std::lround((t - P.t_last) / settings_.dt)), 0, N);
    for (int k = 0; k <= N; ++k) {
      const int from = std::min(k + shift, N);
      for (int i = 0; i < P.nx; ++i) {
        w0[k * P.block + i] = P.w[from * P.block + i];
        // x_N's multipliers belong to its own bounds (qd_N = 0), not to the
        // rate limits of the nodes that repeat it.
        lam_x0[k * P.block + i] = (from == N && k < N) ? 0.0 : P.lam_x[from * P.block + i];
      }
      if (k < N && k + shift < N)
        for (int i = 0; i < P.nu; ++i) {
          w0[k * P.block + P.nx + i] = P.w[from * P.block + P.nx + i];
          lam_x0[k * P.block + P.nx + i] = P.lam_x[from * P.block + P.nx + i];
        }
      if (k < N && k + shift < N)
        for (int i = 0; i < P.g_per_interval; ++i) lam_g0[k * P.g_per_interval + i] = P.lam_g[(k + shift) * P.g_per_interval + i];
    }
  } else {
    for (int k = 0; k <= N; ++k)
      for (int j = 0; j < n; ++j) w0[k * P.block + j] = q[j];
  }
  for (int j = 0; j < n; ++j) {
    w0[j] = q[j];
    w0[n + j] = qd[j];
  }
  std::vector<double> lbx = P.lbx, ubx = P.ubx;
  for (int j = 0; j < n; ++j) {
    lbx[j] = ubx[j] = q[j];
    lbx[n + j] = ubx[n + j] = qd[j];
  }

  // The rows of unused slots are relaxed, not only parked far away: their
  // values (~1e6 m^2) would otherwise sit in the QP as inequalities.
  std::vector<double> lbg = P.lbg;
  for (int i = 0; i < P.ng; ++i)
    if (P.g_slot[i] >= static_cast<int>(obstacles.size())) lbg[i] = -kInf;
  const bool full = !warm || settings_.solve_mode == SolveMode::kFullConvergence;
  std::vector<double> wv, lam_x, lam_g;
  bool converged = false, solver_ok = false;
  std::string unified;
  const auto start = std::chrono::steady_clock::now();
  if (full) {
    const casadi::DMDict arg{{"x0", DM(w0)},   {"p", DM(pv)},         {"lbx", DM(lbx)},      {"ubx", DM(ubx)},
                             {"lbg", DM(lbg)}, {"ubg", DM(P.ubg)}, {"lam_x0", DM(lam_x0)}, {"lam_g0", DM(lam_g0)}};
    casadi::DMDict res;
    try {
      res = P.solver_full(arg);
    } catch (const std::exception& e) {
      report.status = std::string("solver error: ") + e.what();
      return report;
    }
    report.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const casadi::Dict stats = P.solver_full.stats();
    report.status = stats.at("return_status").to_string();
    report.iterations = static_cast<int>(stats.at("iter_count").to_int());
    report.qp_time_s = stats.count("t_wall_QP") ? stats.at("t_wall_QP").to_double() : 0.0;
    unified = stats.count("unified_return_status") ? stats.at("unified_return_status").to_string() : "";
    converged = unified == "SOLVER_RET_SUCCESS" || (unified.empty() && stats.at("success").to_bool());
    // An iteration limit is an answer, not a failure: a full solve that ran
    // out of iterations still returns a plan, which the checks below accept
    // only if it keeps its dynamics, bounds and limits (Gauss-Newton
    // converges only linearly while the goal is beyond the horizon's reach).
    // "Search_Direction_Becomes_Too_Small": the step vanished before the
    // dual tolerance was met; the same checks decide.
    solver_ok = converged || unified == "SOLVER_RET_LIMITED" || report.status == "Search_Direction_Becomes_Too_Small";
    wv = to_vector(res.at("x"));
    lam_x = to_vector(res.at("lam_x"));
    lam_g = to_vector(res.at("lam_g"));
  } else {
    // One Gauss-Newton SQP step from the shifted guess w0 (Diehl's real-time
    // iteration), with the full step: w = w0 + dw, where dw solves
    //   min 1/2 dw' H dw + grad_f' dw
    //   s.t. lbg - g(w0) <= J_g(w0) dw <= ubg - g(w0),  lbx - w0 <= dw <= ubx - w0,
    // and the multipliers are the QP's.
    try {
      P.linearisation(std::vector<const double*>{w0.data(), pv.data()},
                      std::vector<double*>{P.g_lin.data(), P.J_nz.data(), P.grad_f.data(), P.H_nz.data()});
      std::vector<double> lba(P.ng), uba(P.ng), lbdw(P.nw), ubdw(P.nw), dw(P.nw, 0.0), dw0(P.nw, 0.0);
      for (int i = 0; i < P.ng; ++i) {
        lba[i] = lbg[i] - P.g_lin[i];
        uba[i] = P.ubg[i] - P.g_lin[i];
      }
      for (int i = 0; i < P.nw; ++i) {
        lbdw[i] = lbx[i] - w0[i];
        ubdw[i] = ubx[i] - w0[i];
      }
      lam_x.assign(P.nw, 0.0);
      lam_g.assign(P.ng, 0.0);
      double qp_cost = 0.0;
      const auto qp_start = std::chrono::steady_clock::now();
      // conic's inputs: h, g, a, lba, uba, lbx, ubx, x0, lam_x0, lam_a0, q, p;
      // outputs: x, cost, lam_a, lam_x.
      P.rti_qp(std::vector<const double*>{P.H_nz.data(), P.grad_f.data(), P.J_nz.data(), lba.data(), uba.data(),
                                          lbdw.data(), ubdw.data(), dw0.data(), lam_x0.data(), lam_g0.data(), nullptr,
                                          nullptr},
               std::vector<double*>{dw.data(), &qp_cost, lam_g.data(), lam_x.data()});
      report.qp_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - qp_start).count();
      wv.resize(P.nw);
      for (int i = 0; i < P.nw; ++i) wv[i] = w0[i] + dw[i];
    } catch (const std::exception& e) {
      report.status = std::string("solver error: ") + e.what();
      return report;
    }
    report.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const casadi::Dict stats = P.rti_qp.stats();
    // Each QP plugin reports its own return status: a string, or an integer
    // code (HPIPM: 0 success, 1 iteration limit, 2 minimum step, 3 NaN).
    std::string qp_status;
    if (stats.count("return_status")) {
      const casadi::GenericType& r = stats.at("return_status");
      qp_status = r.is_string() ? r.to_string() : r.is_int() ? "return status " + std::to_string(r.to_int()) : "";
    }
    unified = stats.count("unified_return_status") ? stats.at("unified_return_status").to_string() : "";
    report.iterations = 1;
    // A real-time iteration stops at its one step by design; its QP must
    // have succeeded. (sqpmethod with max_iter 1 answered its iteration
    // limit whatever the QP did, and a QP cut short at its own limit was
    // taken.) The status names no iteration count: the summaries count
    // refusals by status.
    solver_ok = stats.count("success") && stats.at("success").to_bool();
    report.status = "real-time iteration (QP: " + unified + (qp_status.empty() ? "" : ", " + qp_status) + ")";
    if (!solver_ok && unified.empty()) unified = "the QP failed";
  }
  report.full_convergence = full;

  const std::vector<double> gv = to_vector(P.constraints(std::vector<DM>{DM(wv), DM(pv)})[0]);
  const std::vector<double> Rv = to_vector(P.residual(std::vector<DM>{DM(wv), DM(pv)})[0]);
  const std::vector<double> cv = to_vector(P.clearances(std::vector<DM>{DM(wv), DM(pv)})[0]);
  bool finite = true;
  for (double v : wv) finite = finite && std::isfinite(v);
  for (double v : gv) finite = finite && std::isfinite(v);
  report.cost = 0.0;
  for (double r : Rv) report.cost += r * r;
  report.min_clearance_m = kInf;
  for (double c : cv) report.min_clearance_m = std::min(report.min_clearance_m, c);
  for (int i = 0; i < P.ng; ++i) {
    const double over = std::max({lbg[i] - gv[i], gv[i] - P.ubg[i], 0.0});
    if (P.g_kind[i] == 0) report.dynamics_violation = std::max(report.dynamics_violation, over);
    if (P.g_kind[i] == 1) report.torque_violation_Nm = std::max(report.torque_violation_Nm, over);
  }
  for (int i = 0; i < P.nw; ++i)
    report.bound_violation = std::max({report.bound_violation, lbx[i] - wv[i], wv[i] - ubx[i]});

  // Acceptance. After a real-time iteration's one step the linear
  // constraints hold to the QP's tolerance, the nonlinear ones to first order.
  double worst_torque_fraction = 0.0;
  for (int i = 0; i < P.ng; ++i)
    if (P.g_kind[i] == 1 && std::isfinite(P.tau_max[i]))
      worst_torque_fraction = std::max(worst_torque_fraction, std::max(std::abs(gv[i]) - P.tau_max[i], 0.0) / P.tau_max[i]);
  report.converged = full && converged;
  if (!finite) {
    report.status += " (refused: not finite)";
  } else if (!solver_ok) {
    report.status += " (refused: " + unified + ")";
  } else if (report.dynamics_violation > 1e-6 || report.bound_violation > 1e-6) {
    report.status += " (refused: the plan leaves its dynamics or bounds)";
  } else if (worst_torque_fraction > 0.02) {
    report.status += " (refused: a planned torque exceeds its limit by more than 2 %)";
  } else if (settings_.obstacle_mode == ObstacleMode::kConstraint && report.min_clearance_m < 0.0) {
    report.status += " (refused: the plan collides)";
  } else {
    report.accepted = true;
  }
  if (!report.accepted) return report;

  P.warm = true;
  P.t_last = t;
  P.w = wv;
  P.lam_x = std::move(lam_x);
  P.lam_g = std::move(lam_g);
  out.dof = n;
  out.horizon = N;
  out.t0 = t;
  out.dt = settings_.dt;
  for (int k = 0; k <= N; ++k)
    for (int j = 0; j < n; ++j) {
      out.q(j, k) = wv[k * P.block + j];
      out.qd(j, k) = wv[k * P.block + n + j];
      out.qdd(j, k) = k < N ? wv[k * P.block + P.nx + j] : 0.0;
    }
  return report;
}

}  // namespace rrr::planner
