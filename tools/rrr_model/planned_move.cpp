#include "planned_move.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "controller/adaptive.hpp"
#include "controller/momentum_observer.hpp"
#include "controller/computed_torque.hpp"
#include "controller/limits.hpp"
#include "core/plant.hpp"
#include "planner/capsule_clearance.hpp"
#include "planner/guided_planner.hpp"
#include "planner/solve_times.hpp"

namespace rrr::tools {

namespace {

nlohmann::json row(const JointVector& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

nlohmann::json guide_json(bool used, const planner::GuidePath& g, long plans, long blocked_replans) {
  if (!used) return {{"used", false}};
  nlohmann::json w = nlohmann::json::array();
  for (const JointVector& q : g.waypoints) w.push_back(row(q));
  return {{"used", true},         {"found", g.found},   {"status", g.status},
          {"samples", g.samples}, {"clearance", g.clearance}, {"length", g.length}, {"min_clearance", g.found ? g.min_clearance : 0.0},
          {"waypoints", w}, {"plans", plans}, {"blocked_replans", blocked_replans}};
}

/// The arm with every link's mass and inertia about its COM scaled by
/// (1 + e): a density error, the centres of mass unchanged.
RobotDescription with_mass_error(RobotDescription d, double e) {
  const double k = 1.0 + e;
  for (DhLinkInertia& b : d.bodies) {
    b.m *= k;
    b.I *= k;
  }
  if (d.rrr_closed_form) {
    RrrParameters& p = *d.rrr_closed_form;
    p.m1 *= k;
    p.m2 *= k;
    p.m3 *= k;
    p.I1 *= k;
    p.I2 *= k;
    p.I3 *= k;
  }
  return d;
}

}  // namespace

nlohmann::json run_planned_move(const RobotDescription& d, const PlannedMove& m) {
  const int n = d.dof();
  if (m.q0.size() != n || m.qd0.size() != n || m.goal.size() != n)
    throw std::invalid_argument("--q0, --qd0 and --goal-q need " + std::to_string(n) + " values each");
  if (!(m.duration > 0) || m.duration > 600) throw std::invalid_argument("--duration must be in (0, 600] s");
  if (!(m.goal_tol > 0)) throw std::invalid_argument("--goal-tol must be > 0 rad");
  const double every_real = m.settings.dt / m.loop_dt;
  const long every = std::lround(every_real);
  if (every < 1 || std::abs(every_real - every) > 1e-9)
    throw std::invalid_argument("--dt must be a whole multiple of the loop's tick (" + std::to_string(m.loop_dt) +
                                " s)");
  if (auto e = planner::validate(m.obstacles)) throw std::invalid_argument("--obstacle: " + *e);
  for (int j = 0; j < n; ++j) {
    const JointDescription& jd = d.joints[j];
    for (const auto& [q, name] : {std::pair{m.q0[j], "--q0"}, std::pair{m.goal[j], "--goal-q"}})
      if (!(q >= jd.q_min && q <= jd.q_max))
        throw std::invalid_argument(std::string(name) + ": joint " + std::to_string(j + 1) + " (" + jd.name +
                                    ") is outside its limits [" + std::to_string(jd.q_min) + ", " +
                                    std::to_string(jd.q_max) + "] rad");
  }

  if (!(std::isfinite(m.mass_error) && m.mass_error > -1.0)) throw std::invalid_argument("--mass-error must be > -1");
  if (m.law != "computed_torque" && m.law != "adaptive" && m.law != "observer")
    throw std::invalid_argument("--law: unknown '" + m.law + "' (computed_torque, observer, adaptive)");
  if (!(m.observer_gain > 0 && m.observer_gain * m.loop_dt <= 1.0))
    throw std::invalid_argument("--observer-gain must be in (0, " + std::to_string(1.0 / m.loop_dt) +
                                "] 1/s (K_O dt <= 1, or the discrete estimate oscillates)");
  if (m.law == "adaptive" && !d.rrr_closed_form)
    throw std::invalid_argument("--law adaptive: tested gains exist for the RRR only");
  planner::PlannerSettings settings = m.settings;
  settings.max_obstacles = std::max<int>(settings.max_obstacles, static_cast<int>(m.obstacles.size()));
  planner::GuidedPlanner guided(d, settings, m.guide, m.guide_settings);
  const planner::NmpcPlanner& planner = guided.nmpc();
  const auto arm = make_arm_model(d);  // the nominal: the planner's and the law's
  if (auto why = planner::goal_blocked_by(arm->frame_origins(m.goal), planner.segments(), planner.segment_radii(),
                                          settings.tool_radius, m.obstacles, 0.0, settings.clearance_margin))
    throw std::invalid_argument("--goal-q and --obstacle: " + *why);
  const auto plant_arm = make_arm_model(with_mass_error(d, m.mass_error));
  IntegratorSettings integrator;
  integrator.max_steps_per_tick = 10000000;  // offline
  auto plant = make_plant(*plant_arm, integrator, 0.0, PlantState(m.q0, m.qd0));
  std::unique_ptr<Controller> law;
  std::unique_ptr<MomentumObserver> observer;  // "observer": r, fed forward
  if (m.law == "computed_torque" || m.law == "observer") {
    law = std::make_unique<ComputedTorqueController>(*arm, JointGains::uniform(n, m.kp, m.kd));
    if (m.law == "observer") observer = std::make_unique<MomentumObserver>(*arm, JointVector::Constant(n, m.observer_gain), m.loop_dt);
  } else {  // "adaptive", the RRR (checked above)
    AdaptiveGains g;
    g.lambda = JointVector::Constant(n, 20.0);
    g.damping = JointVector(n);
    g.damping << 2.6, 0.6, 0.1;  // controller/rrr_control/config/default.json's tested values
    const ParameterVector theta0 = arm->dynamic_parameters();
    g.gamma = (100.0 * theta0.array().square()).matrix();
    law = std::make_unique<AdaptiveController>(*arm, g, m.loop_dt);
  }
  JointLimits limits;
  limits.tau_max.resize(n);
  for (int j = 0; j < n; ++j) limits.tau_max[j] = d.joints[j].tau_max;

  const long ticks = std::lround(m.duration / m.loop_dt);
  nlohmann::json t_out = nlohmann::json::array(), q_out = nlohmann::json::array(), qd_out = nlohmann::json::array(),
                 tau_out = nlohmann::json::array();
  std::vector<double> solve_ms;
  std::map<std::string, int> refused;
  int failed = 0, failed_in_row = 0, worst_failed_in_row = 0;
  long saturated_ticks = 0;  // ticks where the law asked for more than a torque limit
  double min_clearance = std::numeric_limits<double>::infinity(), worst_dynamics = 0.0;
  planner::Plan plan;
  JointVector tau_before = JointVector::Zero(n);  // applied over the tick just ended (the observer's input)
  for (long k = 0; k <= ticks; ++k) {
    const double t = k * m.loop_dt;
    const PlantState x = plant->state();
    min_clearance = std::min(min_clearance,
                             planner::min_clearance(arm->frame_origins(x.q), planner.segments(),
                                                    planner.segment_radii(), settings.tool_radius, m.obstacles, t));
    if (k == ticks) {
      t_out.push_back(t);
      q_out.push_back(row(x.q));
      qd_out.push_back(row(x.qd));
      break;
    }
    if (k % every == 0) {
      // The guide's sub-goal (the guide planned at the first sample), the spheres where they are now.
      const planner::SolveReport r = guided.solve(t, x.q, x.qd, m.goal, m.obstacles, plan);
      solve_ms.push_back(1e3 * r.solve_time_s);
      worst_dynamics = std::max(worst_dynamics, r.dynamics_violation);
      if (r.accepted) {
        failed_in_row = 0;
      } else {
        ++failed;
        ++refused[r.status];
        worst_failed_in_row = std::max(worst_failed_in_row, ++failed_in_row);
      }
    }
    DesiredState desired;
    if (plan.empty()) {  // no plan yet: hold the start
      desired.q = m.q0;
      desired.qd = desired.qdd = JointVector::Zero(n);
    } else {
      const planner::PlanPoint p = plan.sample(t);
      desired.q = p.q;
      desired.qd = p.qd;
      desired.qdd = p.qdd;
    }
    JointVector tau_law = law->compute(desired, x);
    if (observer) {
      // r(t_k) from the state now and the torque over the tick just ended, as the loop does.
      if (k == 0) observer->reset(x);
      else observer->update(x, tau_before);
      tau_law -= observer->residual();  // cancel the estimated tau_ext
    }
    const TorqueSaturation sat = saturate(tau_law, limits);
    if (sat.saturated_joints > 0) ++saturated_ticks;
    const JointVector& tau = sat.applied;
    tau_before = tau;
    t_out.push_back(t);
    q_out.push_back(row(x.q));
    qd_out.push_back(row(x.qd));
    tau_out.push_back(row(tau));
    const StepResult step = plant->step_to(tau, (k + 1) * m.loop_dt);
    if (!step.ok) throw std::runtime_error("the plant failed at t = " + std::to_string(t) + " s");
  }
  const PlantState end = plant->state();
  const double error = (end.q - m.goal).cwiseAbs().maxCoeff();
  nlohmann::json statuses = nlohmann::json::object();
  for (const auto& [s, c] : refused) statuses[s] = c;
  return {{"robot", d.name},
          {"obstacle_mode", planner::to_string(settings.obstacle_mode)},
          {"horizon", settings.horizon},
          {"dt", settings.dt},
          {"loop_dt", m.loop_dt},
          {"t", t_out},
          {"q", q_out},
          {"qd", qd_out},
          {"tau", tau_out},
          {"min_clearance", min_clearance},
          {"final_error", error},
          {"final_speed", end.qd.cwiseAbs().maxCoeff()},
          {"reached", error < m.goal_tol},
          {"solves", static_cast<int>(solve_ms.size())},
          {"failed_solves", failed},
          {"failed_in_a_row", worst_failed_in_row},
          {"refused", statuses},
          {"solve_ms", {{"median", planner::nearest_rank_percentile(solve_ms, 0.5)}, {"p99", planner::nearest_rank_percentile(solve_ms, 0.99)},
                        {"max", planner::nearest_rank_percentile(solve_ms, 1.0)}}},
          {"max_dynamics_violation", worst_dynamics},
          {"saturated_ticks", saturated_ticks},
          {"guide", guide_json(m.guide, guided.guide(), guided.guide_plans(), guided.guide_blocked_replans())},
          {"law", m.law},
          {"observer_gain", m.law == "observer" ? nlohmann::json(m.observer_gain) : nlohmann::json(nullptr)},
          {"mass_error", m.mass_error}};
}

}  // namespace rrr::tools
