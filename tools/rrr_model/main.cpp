// rrr_model: inspect the kinematic and dynamic models from the command line.
// Prints JSON on stdout; bad arguments give one line on stderr and exit 2.
//
//   rrr_model fk       ARM --q (n)
//   rrr_model jacobian ARM --q (n)
//   rrr_model dynamics ARM --q (n) --qd (n) --tau (n) [--no-motor-inertia]
//   rrr_model regressor ARM --q (n) --qd (n) --v (n) --a (n) [--no-motor-inertia]
//   rrr_model simulate ARM --q (n) --qd (n) (--tau (n) | --tau-file FILE) --duration T
//                      [--dt 0.001] [--integrator cvode-adams|cvode-bdf|rk4]
//                      [--no-motor-inertia] [--every N] [--rtol R] [--atol A]
//                      [--flexible --stiffness (n) [--joint-damping (n)] [--motor-inertia (n)]
//                       [--theta (n)] [--thetad (n)]]
//                      [--friction none|smooth|stick_slip [--viscous (n)] [--coulomb (n) |
//                       --coulomb-positive (n) --coulomb-negative (n)] [--static-ratio S] [--smooth-velocity V]]
//   rrr_model plan     ARM --q0 (n) [--qd0 (n)] --goal-q (n) [--obstacle x,y,z,r ...] [--horizon 20]
//                      [--dt 0.05] [--duration 5] [--obstacle-mode constraint|penalty] [--goal-tol 1e-3]
//                      [--solve-mode rti|full]
//   ARM: [--robot rrr|puma560|ur5|panda] [--params FILE (the RRR only)]
//        | --urdf FILE --base-link B --tip-link T | --dh FILE
//        (n joints: 3 for the RRR arm, 6 for the PUMA 560 and the UR5, 7 for the Panda)
// The RRR (the default) prints its closed form; every other arm is a chain
// (make_arm_model of its RobotDescription) and prints the same JSON shape.
//   rrr_model --help, rrr_model COMMAND --help
//
// Units: rad, rad/s, N m in; m, rad/s^2, J out.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>
#include <nlohmann/json.hpp>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_values.hpp"
#include "core/flexible_joints.hpp"
#include "core/plant.hpp"
#include "core/rrr_arm_model.hpp"
#include "core/robot_description.hpp"
#include "core/rrr_dynamics.hpp"
#include "description/load_robot.hpp"
#include "loop/parameters_json.hpp"
#include "planned_move.hpp"

namespace {

using nlohmann::json;
using rrr::tools::UsageError;

template <typename Derived>
json matrix_json(const Eigen::MatrixBase<Derived>& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

template <typename Derived>
json vector_json(const Eigen::MatrixBase<Derived>& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

rrr::Vector3 vec3(const std::string& text, const std::string& flag) {
  const auto v = rrr::tools::parse_list(text, 3, flag);
  return rrr::Vector3(v[0], v[1], v[2]);
}

rrr::JointVector joints(const std::string& text, int n, const std::string& flag) {
  const auto v = rrr::tools::parse_list(text, n, flag);
  return Eigen::Map<const rrr::JointVector>(v.data(), n);
}

rrr::RrrParameters load_params(const std::string& path) {
  if (path.empty()) return rrr::RrrParameters{};
  try {
    return rrr::parameters_from_json(rrr::read_json_file(path), path);
  } catch (const rrr::ConfigError& e) {
    throw UsageError(std::string("--params ") + e.what());
  }
}

/// The flags of every command, as CLI11 fills them (text; parsed strictly after).
struct Flags {
  std::string robot, q, qd, tau, params, tau_file, integrator = "cvode-adams";
  std::string v, a;  // regressor: reference velocity and acceleration
  std::string urdf, base_link, tip_link, dh;  // the arm from a file instead of --robot
  bool no_motor_inertia = false;
  bool flexible = false;  // Spong's elastic joints (flexible_joints.hpp)
  std::string stiffness, joint_damping, motor_inertia, theta, thetad;
  double duration = 0, dt = 0.001;
  long every = 0;
  double rtol = -1, atol = -1;
  // simulate: plant friction (joint_friction.hpp)
  std::string friction, viscous, coulomb, coulomb_positive, coulomb_negative;
  double static_ratio = -1, smooth_velocity = -1;
  // plan: the planner in closed loop (planned_move.hpp)
  std::string q0, qd0, goal_q, obstacle_mode = "constraint", solve_mode = "rti";
  std::vector<std::string> obstacles;
  int horizon = 20;
  double plan_dt = 0.05, plan_duration = 5.0, goal_tol = 1e-3;
  std::string guide = "rrt";
  double guide_clearance = 0.05, guide_lookahead = 0.8;
  std::uint64_t guide_seed = 1;
  double mass_error = 0.0;
  std::string law = "computed_torque";
  double observer_gain = 200.0;  // 1/s
};

std::string known_robots() {
  std::string known;
  for (const std::string& n : rrr::shipped_robot_names()) known += (known.empty() ? "" : ", ") + n;
  return known;
}

// The arm the flags name, as data (description/load_robot.hpp): a shipped
// name (--robot, default rrr), a URDF chain (--urdf --base-link --tip-link)
// or a modified-DH table in JSON (--dh). Exactly one source; a reader's
// error becomes a usage error (exit 2) with the reader's message.
rrr::RobotDescription description(const Flags& f) {
  const int sources = !f.robot.empty() + !f.urdf.empty() + !f.dh.empty();
  if (sources > 1) throw UsageError("--robot, --urdf and --dh each name the arm: give one");
  if (f.urdf.empty() && (!f.base_link.empty() || !f.tip_link.empty())) {
    throw UsageError("--base-link and --tip-link are for --urdf");
  }
  const bool rrr_arm = sources == 0 || f.robot == "rrr";
  if (!f.params.empty() && !rrr_arm) {
    throw UsageError("--params is for the RRR model; a chain (" +
                     (f.robot.empty() ? std::string(f.urdf.empty() ? "--dh" : "--urdf") : "--robot " + f.robot) +
                     ") has its parameters in its description");
  }
  if (rrr_arm) {
    if (f.no_motor_inertia) throw UsageError("--no-motor-inertia is for a chain (the RRR's closed form has no motors)");
    return rrr::rrr_description(load_params(f.params));
  }
  rrr::RobotDescription d;
  try {
    if (!f.urdf.empty()) {
      if (f.base_link.empty()) throw UsageError("--urdf needs --base-link (the chain's first link)");
      if (f.tip_link.empty()) throw UsageError("--urdf needs --tip-link (the chain's last link)");
      d = rrr::load_urdf_description(f.urdf, f.base_link, f.tip_link);
    } else if (!f.dh.empty()) {
      d = rrr::dh_description_from_json(rrr::read_json_file(f.dh), "--dh " + f.dh);
    } else {
      const auto names = rrr::shipped_robot_names();
      if (std::find(names.begin(), names.end(), f.robot) == names.end()) {
        throw UsageError("unknown robot '" + f.robot + "' (known: " + known_robots() + ")");
      }
      d = rrr::shipped_description(f.robot);
    }
  } catch (const rrr::ConfigError& e) {
    throw UsageError(e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // With flexible joints the motors are B: their inertia leaves M.
  d.motor_inertia = d.motor_inertia && !f.no_motor_inertia && !f.flexible;
  return d;
}

std::unique_ptr<rrr::ArmModel> arm_model(const rrr::RobotDescription& d) {
  try {
    return rrr::make_arm_model(d);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

// The RRR's tool frame (rrr_arm_model.hpp): at the tip, R = Rz(q2) Rx(q3).
// A chain: T = the tool pose, frames = the origins of frames {1}..{N}
// (ArmModel::frame_origins without the base and the tool), m.
json command_fk(const Flags& f) {
  const rrr::RobotDescription d = description(f);
  if (d.rrr_closed_form) {
    const rrr::RrrParameters& p = *d.rrr_closed_form;
    const rrr::Vector3 q = vec3(f.q, "--q");
    const rrr::TipPose tip = rrr::RrrArmModel(p).tip_pose(q);
    rrr::Transform T = rrr::Transform::Identity();
    T.topLeftCorner<3, 3>() = tip.orientation.toRotationMatrix();
    T.topRightCorner<3, 1>() = tip.position;
    json origins = json::array({vector_json(rrr::elbow_position(p, q)), vector_json(tip.position)});
    return {{"T", matrix_json(T)}, {"frames", origins}};
  }
  const auto arm = arm_model(d);
  const rrr::JointVector q = joints(f.q, arm->dof(), "--q");
  const rrr::TipPose tip = arm->tip_pose(q);
  rrr::Transform T = rrr::Transform::Identity();
  T.topLeftCorner<3, 3>() = tip.orientation.toRotationMatrix();
  T.topRightCorner<3, 1>() = tip.position;
  const rrr::FrameOrigins o = arm->frame_origins(q);
  json origins = json::array();
  for (int i = 1; i + 1 < o.count; ++i) origins.push_back(vector_json(o.p[i]));
  return {{"T", matrix_json(T)}, {"frames", origins}};
}

// The RRR's geometric Jacobian in its own (absolute) angles: linear rows
// d tip / dq from tip_jacobian (the arm moves in the x-y plane); angular
// rows from R = Rz(q2) Rx(q3): w = qd2 z + qd3 Rz(q2) x, q1 turns no frame
// of the tool. A chain: J_i = [z_i x (o_tool - o_i); z_i] (ArmModel::tool_jacobian).
json command_jacobian(const Flags& f) {
  const rrr::RobotDescription d = description(f);
  if (d.rrr_closed_form) {
    const rrr::RrrParameters& p = *d.rrr_closed_form;
    const rrr::Vector3 q = vec3(f.q, "--q");
    Eigen::Matrix<double, 6, 3> J = Eigen::Matrix<double, 6, 3>::Zero();
    J.topRows<2>() = rrr::tip_jacobian(p, q);
    J(5, 1) = 1.0;
    J(3, 2) = std::cos(q[1]);
    J(4, 2) = std::sin(q[1]);
    return {{"J", matrix_json(J)}};
  }
  const auto arm = arm_model(d);
  rrr::ToolJacobian J;
  arm->tool_jacobian(joints(f.q, arm->dof(), "--q"), J);
  return {{"J", matrix_json(J)}};
}

// A chain's rigid-body dynamics: tau = M qdd + c + g, so qdd = M^-1 (tau - c - g);
// c(q, qd) = ID(q, qd, 0) - g(q): Coriolis and centrifugal terms plus the
// viscous friction B qd a description may give (zero for the PUMA 560).
json chain_dynamics(const Flags& f, const rrr::RobotDescription& d) {
  const auto arm = arm_model(d);
  const int n = arm->dof();
  const rrr::JointVector q = joints(f.q, n, "--q"), qd = joints(f.qd, n, "--qd"), tau = joints(f.tau, n, "--tau");
  const rrr::JointVector g = arm->gravity_terms(q);
  const rrr::JointVector c = arm->inverse_dynamics(q, qd, rrr::JointVector::Zero(n)) - g;
  return {{"M", matrix_json(arm->mass_matrix(q))},
          {"c", vector_json(c)},
          {"g", vector_json(g)},
          {"qdd", vector_json(arm->forward_dynamics(q, qd, tau))}};
}

json command_dynamics(const Flags& f) {
  const rrr::RobotDescription d = description(f);
  if (!d.rrr_closed_form) return chain_dynamics(f, d);
  const rrr::Vector3 q = vec3(f.q, "--q"), qd = vec3(f.qd, "--qd"), tau = vec3(f.tau, "--tau");
  const rrr::RrrParameters& p = *d.rrr_closed_form;
  return {{"M", matrix_json(rrr::mass_matrix(p, q))},
          {"V", vector_json(rrr::velocity_terms(p, q, qd))},
          {"K", vector_json(rrr::gravity_terms(p, q))},
          {"F", vector_json(rrr::friction_terms(p, qd))},
          {"qdd", vector_json(rrr::forward_dynamics(p, q, qd, tau))},
          {"kinetic", rrr::kinetic_energy(p, q, qd)},
          {"potential", rrr::potential_energy(p, q)}};
}

// Y(q, qd, v, a) theta = M a + C v + g + F(v) (ArmModel::regressor, the
// Slotine-Li form), with theta the model's own parameters: the RRR's 8 base
// parameters (core/rrr_regressor.hpp), a chain's per-link set where its model
// has one. tau = Y theta, N m; at v = qd, a = qdd it is the inverse dynamics.
json command_regressor(const Flags& f) {
  const rrr::RobotDescription d = description(f);
  const auto arm = arm_model(d);
  const int n = arm->dof();
  const rrr::JointVector q = joints(f.q, n, "--q"), qd = joints(f.qd, n, "--qd"), v = joints(f.v, n, "--v"),
                         a = joints(f.a, n, "--a");
  const int p = arm->parameter_count();
  if (p == 0) {
    const std::string which = !f.robot.empty() ? f.robot : !f.urdf.empty() ? "--urdf " + f.urdf : "--dh " + f.dh;
    // Every built-in model has one now (the RRR's 8, a chain's 12 n); this stays for a model without.
    throw UsageError("robot " + which + " has no regressor (its model has no parameter set)");
  }
  rrr::Regressor Y;
  arm->regressor(q, qd, v, a, Y);
  const rrr::ParameterVector theta = arm->dynamic_parameters();
  json names = json::array();
  for (int k = 0; k < p; ++k) names.push_back(arm->parameter_name(k));
  const Eigen::VectorXd tau = Y * theta;
  return {{"Y", matrix_json(Y)}, {"theta", vector_json(theta)}, {"names", names}, {"tau", vector_json(tau)}};
}

// Torque rows from a CSV file: n numbers per line (N m); blank lines and
// lines starting with '#' or a letter (a header) are skipped.
std::vector<rrr::JointVector> read_tau_file(const std::string& path, int n) {
  std::ifstream in(path);
  if (!in) throw UsageError("--tau-file " + path + ": cannot be opened");
  std::vector<rrr::JointVector> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    rows.push_back(joints(line, n, "--tau-file " + path + " line " + std::to_string(line_no)));
  }
  return rows;
}

// One sample. Energy: the links' kinetic plus potential energy; with
// flexible joints also the motors' 0.5 B thetad^2 and the springs'
// 0.5 Kj (theta - q)^2, J.
json sample_json(const rrr::Plant& plant, const rrr::PlantOptions& o, long steps, long rhs_evals) {
  const rrr::PlantState& x = plant.state();
  const rrr::ArmModel& arm = plant.model();
  double energy = arm.kinetic_energy(x.q, x.qd) + arm.potential_energy(x.q);
  json out = {{"t", plant.time()}, {"q", vector_json(x.q)}, {"qd", vector_json(x.qd)}};
  if (o.flexible) {
    const rrr::JointVector stretch = x.theta - x.q;
    energy += 0.5 * x.thetad.dot(o.joints.motor_inertia.cwiseProduct(x.thetad)) +
              0.5 * stretch.dot(o.joints.stiffness.cwiseProduct(stretch));
    out["theta"] = vector_json(x.theta);
    out["thetad"] = vector_json(x.thetad);
  }
  out["energy"] = energy;
  out["steps"] = steps;
  out["rhs_evals"] = rhs_evals;
  return out;
}

// --flexible and its parameters: Kj required, Dj zeros by default, B by
// default the description's reflected motor inertia G^2 Jm (taken out of M;
// the PUMA 560's), required when it has none (the RRR, most URDFs).
rrr::PlantOptions plant_options(const Flags& f, const rrr::RobotDescription& d) {
  const int n = d.dof();
  rrr::PlantOptions o;
  const bool any = !f.stiffness.empty() || !f.joint_damping.empty() || !f.motor_inertia.empty() ||
                   !f.theta.empty() || !f.thetad.empty();
  if (!f.flexible) {
    if (any) throw UsageError("--stiffness, --joint-damping, --motor-inertia, --theta and --thetad need --flexible");
    return o;
  }
  o.flexible = true;
  if (f.stiffness.empty()) throw UsageError("--flexible needs --stiffness (N m/rad, one per joint)");
  o.joints.stiffness = joints(f.stiffness, n, "--stiffness");
  o.joints.damping = f.joint_damping.empty() ? rrr::JointVector::Zero(n) : joints(f.joint_damping, n, "--joint-damping");
  rrr::JointVector reflected = rrr::JointVector::Zero(n);
  for (int i = 0; i < n; ++i) reflected[i] = d.bodies[i].G * d.bodies[i].G * d.bodies[i].Jm;
  if (!f.motor_inertia.empty()) {
    o.joints.motor_inertia = joints(f.motor_inertia, n, "--motor-inertia");
  } else if (!d.rrr_closed_form && (reflected.array() > 0).all()) {
    o.joints.motor_inertia = reflected;
  } else {
    throw UsageError("--flexible needs --motor-inertia for " +
                     std::string(d.rrr_closed_form ? "the RRR arm" : "an arm without motor inertia Jm") +
                     " (kg m^2, one per joint)");
  }
  if (auto err = rrr::validate(o.joints, n)) throw UsageError("--flexible: " + *err);
  return o;
}

// --friction and its parameters (joint_friction.hpp), on the joints (rigid)
// or the motors (--flexible); per-joint lists default to zeros.
void friction_options(const Flags& f, int n, rrr::JointFriction& out) {
  const bool any = !f.viscous.empty() || !f.coulomb.empty() || !f.coulomb_positive.empty() ||
                   !f.coulomb_negative.empty() || f.static_ratio >= 0 || f.smooth_velocity >= 0;
  if (f.friction.empty() || f.friction == "none") {
    if (any) {
      throw UsageError("--viscous, --coulomb, --coulomb-positive, --coulomb-negative, --static-ratio and "
                       "--smooth-velocity need --friction smooth or stick_slip");
    }
    return;
  }
  const auto model = rrr::parse_friction_model(f.friction);
  if (!model) throw UsageError("--friction: unknown '" + f.friction + "' (none, smooth, stick_slip)");
  if (!f.coulomb.empty() && (!f.coulomb_positive.empty() || !f.coulomb_negative.empty())) {
    throw UsageError("--coulomb sets both directions: not with --coulomb-positive or --coulomb-negative");
  }
  rrr::JointFriction fr;
  fr.model = *model;
  fr.viscous = f.viscous.empty() ? rrr::JointVector::Zero(n) : joints(f.viscous, n, "--viscous");
  const rrr::JointVector zero = rrr::JointVector::Zero(n);
  if (!f.coulomb.empty()) {
    fr.coulomb_positive = fr.coulomb_negative = joints(f.coulomb, n, "--coulomb");
  } else {
    fr.coulomb_positive = f.coulomb_positive.empty() ? zero : joints(f.coulomb_positive, n, "--coulomb-positive");
    fr.coulomb_negative = f.coulomb_negative.empty() ? zero : joints(f.coulomb_negative, n, "--coulomb-negative");
  }
  if (f.static_ratio >= 0) fr.static_ratio = f.static_ratio;
  if (f.smooth_velocity >= 0) fr.smooth_velocity = f.smooth_velocity;
  if (auto err = rrr::validate(fr, n)) throw UsageError("--friction: " + *err);
  out = fr;
}

// Open-loop simulation with zero-order-hold torque; prints the final sample,
// or every Nth sample (and the final one) as a list with --every N. Energy is
// the model's kinetic plus potential energy (the PUMA's zero at the base).
json command_simulate(const Flags& f) {
  const rrr::RobotDescription d = description(f);
  const std::unique_ptr<rrr::ArmModel> arm = arm_model(d);
  const int n = arm->dof();
  rrr::PlantOptions options = plant_options(f, d);
  friction_options(f, n, options.friction);
  rrr::PlantState x0(joints(f.q, n, "--q"), joints(f.qd, n, "--qd"));
  // The motors start where the links are unless given.
  if (!f.theta.empty()) x0.theta = joints(f.theta, n, "--theta");
  if (!f.thetad.empty()) x0.thetad = joints(f.thetad, n, "--thetad");
  const double duration = f.duration, dt = f.dt;
  if (!(dt > 0)) throw UsageError("--dt must be > 0");
  if (!(duration > 0)) throw UsageError("--duration must be > 0");
  const double ticks_real = duration / dt;
  const long ticks = std::lround(ticks_real);
  if (std::abs(ticks_real - ticks) > 1e-6 || ticks < 1) {
    throw UsageError("--duration must be a positive whole multiple of --dt");
  }
  if (ticks > 100000000) throw UsageError("--duration / --dt exceeds 1e8 ticks");
  std::vector<rrr::JointVector> tau_rows;
  if (!f.tau_file.empty()) {
    tau_rows = read_tau_file(f.tau_file, n);
    if (static_cast<long>(tau_rows.size()) < ticks) {
      throw UsageError("--tau-file has " + std::to_string(tau_rows.size()) + " rows, the run needs " +
                       std::to_string(ticks) + " (one per tick)");
    }
  } else {
    tau_rows.push_back(joints(f.tau, n, "--tau"));
  }
  const long every = f.every;
  rrr::IntegratorSettings settings;
  const auto m = rrr::parse_integrator_method(f.integrator);
  if (!m) throw UsageError("--integrator: unknown '" + f.integrator + "' (cvode-adams, cvode-bdf, rk4)");
  settings.method = *m;
  settings.analytic_jacobian = arm->has_analytic_derivatives();  // BDF: else difference quotients
  if (f.rtol >= 0) settings.rtol = f.rtol;
  if (f.atol >= 0) settings.atol = f.atol;
  // Offline: no step budget per tick worth failing on (stiff joints under Adams need thousands).
  settings.max_steps_per_tick = 10000000;
  if (auto err = rrr::validate(settings)) throw UsageError("integrator: " + *err);
  auto plant = rrr::make_plant(*arm, settings, 0.0, x0, options);

  json samples = json::array();
  long steps = 0, rhs_evals = 0;
  // Stick-slip events: counted exactly; their times from each tick's log
  // (the first StepStats::kEventLog of a tick; "unlogged" counts the rest).
  long sticks = 0, breakaways = 0, unlogged = 0;
  json events = json::array();
  if (every) samples.push_back(sample_json(*plant, options, steps, rhs_evals));
  for (long k = 0; k < ticks; ++k) {
    const rrr::JointVector& tau = tau_rows.size() == 1 ? tau_rows[0] : tau_rows[k];
    const rrr::StepResult r = plant->step_to(tau, static_cast<double>(k + 1) * dt);
    steps += r.stats.steps;
    rhs_evals += r.stats.rhs_evals;
    sticks += r.stats.sticks;
    breakaways += r.stats.breakaways;
    unlogged += r.stats.events - r.stats.logged;
    for (int e = 0; e < r.stats.logged; ++e) {
      const rrr::FrictionEvent& ev = r.stats.event_log[e];
      events.push_back({{"t", ev.t},
                        {"joint", ev.joint},
                        {"kind", ev.kind == rrr::FrictionEvent::kStick ? "stick" : "breakaway"},
                        {"direction", ev.direction}});
    }
    if (!r.ok) {
      throw std::runtime_error("integration failed at t = " + std::to_string(plant->time()) + " s: " +
                               rrr::plant_flag_name(settings.method, r.flag));
    }
    if (!plant->state().q.allFinite() || !plant->state().qd.allFinite()) {
      throw std::runtime_error("state became non-finite at t = " + std::to_string(plant->time()) + " s");
    }
    if (every && ((k + 1) % every == 0 || k + 1 == ticks)) samples.push_back(sample_json(*plant, options, steps, rhs_evals));
  }
  json out = every ? samples : sample_json(*plant, options, steps, rhs_evals);
  if (options.friction.model == rrr::FrictionModel::kStickSlip) {
    json& last = every ? out.back() : out;
    last["friction"] = {{"sticks", sticks}, {"breakaways", breakaways}, {"events", events}, {"unlogged", unlogged}};
  }
  return out;
}

// The planner in closed loop with the plant and computed torque, offline
// (planned_move.hpp): the executed t, q, qd, tau at the loop's rate, the
// smallest clearance over every link and sphere, reached, the solve times.
json command_plan(const Flags& f) {
  const rrr::RobotDescription d = description(f);
  const int n = d.dof();
  rrr::tools::PlannedMove m;
  m.q0 = joints(f.q0, n, "--q0");
  m.qd0 = f.qd0.empty() ? rrr::JointVector(rrr::JointVector::Zero(n)) : joints(f.qd0, n, "--qd0");
  m.goal = joints(f.goal_q, n, "--goal-q");
  if (f.obstacles.size() > 16) throw UsageError("--obstacle: at most 16 spheres (got " + std::to_string(f.obstacles.size()) + ")");
  for (const std::string& text : f.obstacles) {
    const auto v = rrr::tools::parse_list(text, 4, "--obstacle (x,y,z,r in m)");
    rrr::planner::SphereObstacle o;
    o.center = rrr::Vector3(v[0], v[1], v[2]);
    o.radius = v[3];
    m.obstacles.push_back(o);
  }
  const auto mode = rrr::planner::obstacle_mode_from_string(f.obstacle_mode);
  if (!mode) throw UsageError("--obstacle-mode: unknown '" + f.obstacle_mode + "' (constraint, penalty)");
  const auto solve = rrr::planner::solve_mode_from_string(f.solve_mode);
  if (!solve) throw UsageError("--solve-mode: unknown '" + f.solve_mode + "' (rti, full)");
  m.settings.obstacle_mode = *mode;
  m.settings.solve_mode = *solve;
  m.settings.horizon = f.horizon;
  m.settings.dt = f.plan_dt;
  m.settings.max_obstacles = static_cast<int>(m.obstacles.size());
  m.duration = f.plan_duration;
  m.goal_tol = f.goal_tol;
  if (f.guide != "rrt" && f.guide != "none") throw UsageError("--guide: unknown '" + f.guide + "' (rrt, none)");
  m.guide = f.guide == "rrt";
  m.guide_settings.clearance = f.guide_clearance;
  m.guide_settings.lookahead = f.guide_lookahead;
  m.guide_settings.seed = f.guide_seed;
  m.mass_error = f.mass_error;
  m.law = f.law;
  m.observer_gain = f.observer_gain;
  m.guide_settings.fallback_clearance = std::min(m.guide_settings.fallback_clearance, f.guide_clearance);
  if (auto e = rrr::planner::validate(m.guide_settings)) {
    // The settings' names as this command's flags ("guide.lookahead" -> "--guide-lookahead").
    std::string text = *e;
    for (const auto& [key, flag] : {std::pair<std::string, std::string>{"guide.clearance", "--guide-clearance"},
                                    {"guide.lookahead", "--guide-lookahead"}})
      for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + flag.size()))
        text.replace(at, key.size(), flag);
    throw UsageError(text);
  }
  if (auto e = rrr::planner::validate(m.settings)) throw UsageError(*e);
  try {
    return rrr::tools::run_planned_move(d, m);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

// CLI11's number check, plus finiteness (it accepts "nan" and "inf").
const CLI::Validator kFinite(
    [](std::string& text) {
      try {
        rrr::tools::parse_number(text, "value");
      } catch (const UsageError&) {
        return "'" + text + "' is not a finite number";
      }
      return std::string();
    },
    "FINITE");

// A whole number >= 1, named so (CLI11's PositiveNumber prints its range
// up to DBL_MAX, 309 digits).
const CLI::Validator kAtLeastOne(
    [](std::string& text) {
      const char* begin = text.c_str();
      char* end = nullptr;
      errno = 0;
      const long v = std::strtol(begin, &end, 10);
      if (text.empty() || end != begin + text.size() || errno == ERANGE || v < 1) {
        return "must be a whole number >= 1 (got '" + text + "')";
      }
      return std::string();
    },
    "N >= 1");

const char* const kParamsHelp =
    "path to a JSON file of RRR parameters, an object with any of m1..m3 (kg), L1..L3 (m), I1..I3 (kg m^2), g "
    "(m/s^2), b1..b3 (N m s/rad); the others keep their defaults";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rrr_model: inspect the kinematic and dynamic models; prints JSON on stdout.\n"
               "Units: rad, rad/s, N m in; m, rad/s^2, J out."};
  app.require_subcommand(1);
  Flags f;
  auto* fk = app.add_subcommand("fk",
                                "forward kinematics -> {\"T\": 4x4 tool pose, m, \"frames\": origins, m (RRR: elbow, "
                                "tip; a chain: frames 1..N)}");
  auto* jac = app.add_subcommand("jacobian",
                                 "geometric Jacobian of the tool frame -> {\"J\": 6xn, linear rows (m/rad) then "
                                 "angular}");
  for (auto* c : {fk, jac}) {
    c->add_option("--q", f.q, "joint angles, rad, one per joint (RRR: q2 absolute)")->required();
  }
  auto* dyn = app.add_subcommand("dynamics",
                                 "dynamics at one state: RRR (default) -> {M, V, K, F, qdd, kinetic, potential}; "
                                 "any chain (--robot puma560|ur5|panda, --urdf, --dh) -> {M, c, g, qdd}");
  auto* reg = app.add_subcommand("regressor",
                                 "the model's regressor, M a + C v + g + F(v) = Y theta -> {\"Y\": n x p, \"theta\": "
                                 "p (the model's parameters), \"names\": p (with units), \"tau\": Y theta, N m}");
  auto* sim = app.add_subcommand("simulate",
                                 "open-loop simulation, zero-order-hold torque, of the RRR (default) or any chain -> "
                                 "{t, q, qd, energy, ...}");
  auto* plan = app.add_subcommand("plan",
                                  "the NMPC planner in closed loop with the plant and computed torque, offline -> "
                                  "{t, q, qd, tau (at the loop's 1 kHz), min_clearance (m), reached, final_error "
                                  "(rad), solve_ms {median, p99, max}, failed_solves, ...}");
  const std::string robot_help = "a shipped arm: " + known_robots() +
                                 " (default rrr); --q etc. then take one value per joint (6 for puma560 and ur5, 7 "
                                 "for panda)";
  for (auto* c : {fk, jac, dyn, reg, sim, plan}) {
    c->add_option("--robot", f.robot, robot_help);
    c->add_option("--urdf", f.urdf, "the arm from a URDF file: the chain from --base-link to --tip-link");
    c->add_option("--base-link", f.base_link, "with --urdf: the chain's base link (its frame is the base frame)");
    c->add_option("--tip-link", f.tip_link, "with --urdf: the chain's tip link (its frame is the tool frame)");
    c->add_option("--dh", f.dh,
                  "the arm from a JSON file {\"dh\": [{alpha, a, d, offset}...], \"links\": [{m, r, I}...]} "
                  "(modified DH; see controller/description/README.md)");
    c->add_option("--params", f.params, kParamsHelp);
  }
  for (auto* c : {dyn, reg, sim, plan}) {
    c->add_flag("--no-motor-inertia", f.no_motor_inertia,
                "a chain: leave the reflected motor inertia G^2 Jm out of M (the PUMA 560's; URDFs have none)");
  }
  for (auto* c : {dyn, reg, sim}) {
    c->add_option("--q", f.q, "joint angles, rad, one per joint (RRR: q2 absolute)")->required();
    c->add_option("--qd", f.qd, "joint rates, rad/s, one per joint")->required();
  }
  dyn->add_option("--tau", f.tau, "joint torques, N m")->required();
  reg->add_option("--v", f.v, "reference velocity v, rad/s, one per joint (v = qd: the inverse dynamics)")->required();
  reg->add_option("--a", f.a, "reference acceleration a, rad/s^2, one per joint")->required();
  auto* torque = sim->add_option_group("torque", "exactly one of --tau or --tau-file");
  torque->add_option("--tau", f.tau, "constant joint torques, N m, one per joint");
  torque->add_option("--tau-file", f.tau_file, "CSV of torques, one row per tick, one column per joint (N m)");
  torque->require_option(1);
  sim->add_option("--duration", f.duration, "simulated time, s (a whole multiple of --dt)")->required()->check(kFinite);
  sim->add_option("--dt", f.dt, "tick, s")->capture_default_str()->check(kFinite);
  sim->add_option("--integrator", f.integrator, "cvode-adams | cvode-bdf | rk4")->capture_default_str();
  sim->add_option("--every", f.every, "print every Nth sample as a list (N >= 1)")->check(kAtLeastOne);
  sim->add_option("--rtol", f.rtol, "CVODE relative tolerance")->check(kFinite);
  sim->add_option("--atol", f.atol, "CVODE absolute tolerance")->check(kFinite);
  sim->add_flag("--flexible", f.flexible,
                "elastic joints (Spong 1987): link M qdd + c + g = Kj (theta - q) + Dj (thetad - qd), motor "
                "B thetadd + Kj (theta - q) + Dj (thetad - qd) = tau; adds \"theta\", \"thetad\" to the output");
  sim->add_option("--stiffness", f.stiffness, "Kj, N m/rad, one per joint (with --flexible)");
  sim->add_option("--joint-damping", f.joint_damping, "Dj, N m s/rad, one per joint (default 0)");
  sim->add_option("--motor-inertia", f.motor_inertia,
                  "B, kg m^2, one per joint (default the description's G^2 Jm, taken out of M, e.g. the PUMA 560's; "
                  "required without it, e.g. the RRR and URDF arms)");
  sim->add_option("--theta", f.theta, "initial motor angles, rad (default: --q)");
  sim->add_option("--thetad", f.thetad, "initial motor rates, rad/s (default: --qd)");
  sim->add_option("--friction", f.friction,
                  "plant friction on the joints (on the motors with --flexible): none (default) | smooth | "
                  "stick_slip; stick_slip adds \"friction\": {sticks, breakaways, events: [{t s, joint, kind, "
                  "direction}]} to the (last) sample");
  sim->add_option("--viscous", f.viscous, "b, N m s/rad, one per joint (default 0)");
  sim->add_option("--coulomb", f.coulomb, "Coulomb level both ways, N m, one per joint (default 0)");
  sim->add_option("--coulomb-positive", f.coulomb_positive, "c+, N m, while moving positive, one per joint");
  sim->add_option("--coulomb-negative", f.coulomb_negative, "c-, N m (a magnitude), while moving negative");
  sim->add_option("--static-ratio", f.static_ratio, "breakaway level / Coulomb level, in [1, 100] (default 1)")
      ->check(kFinite);
  sim->add_option("--smooth-velocity", f.smooth_velocity, "v_eps of the smooth model, rad/s (default 1e-3)")
      ->check(kFinite);
  plan->add_option("--q0", f.q0, "start, rad, one per joint (RRR: q2 absolute)")->required();
  plan->add_option("--qd0", f.qd0, "start rates, rad/s (default 0)");
  plan->add_option("--goal-q", f.goal_q, "goal, rad, one per joint")->required();
  plan->add_option("--obstacle", f.obstacles,
                   "a sphere x,y,z,r in the base frame, m (the RRR moves in its x-y plane: z = 0); repeatable");
  plan->add_option("--horizon", f.horizon, "shooting intervals N")->capture_default_str();
  plan->add_option("--dt", f.plan_dt, "interval length and planner period, s (a multiple of the 1 ms tick)")
      ->capture_default_str()
      ->check(kFinite);
  plan->add_option("--duration", f.plan_duration, "simulated time, s")->capture_default_str()->check(kFinite);
  plan->add_option("--obstacle-mode", f.obstacle_mode, "constraint | penalty (the seed author's cost term)")
      ->capture_default_str();
  plan->add_option("--solve-mode", f.solve_mode, "rti (one SQP step per sample) | full (converge every sample)")
      ->capture_default_str();
  plan->add_option("--guide", f.guide,
                   "rrt (a collision-free joint-space path, RRT-Connect, whose sub-goal the planner follows) | "
                   "none (the goal itself: the bare NMPC, which stops at local minima)")
      ->capture_default_str();
  plan->add_option("--guide-clearance", f.guide_clearance, "clearance the guide's path keeps, m")
      ->capture_default_str()
      ->check(kFinite);
  plan->add_option("--guide-lookahead", f.guide_lookahead, "the sub-goal's distance ahead along the guide, rad")
      ->capture_default_str()
      ->check(kFinite);
  plan->add_option("--guide-seed", f.guide_seed, "the guide's random seed, >= 0")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  plan->add_option("--mass-error", f.mass_error,
                   "the plant's link masses and inertias are (1 + E) x the nominal, which the planner and the law keep")
      ->capture_default_str()
      ->check(kFinite);
  plan->add_option("--law", f.law,
                   "computed_torque | observer (computed torque, the momentum observer's estimate fed forward) | "
                   "adaptive (Slotine-Li, the RRR's tested gains)")
      ->capture_default_str();
  plan->add_option("--observer-gain", f.observer_gain, "--law observer: K_O on every joint, 1/s")
      ->capture_default_str()
      ->check(kFinite);
  plan->add_option("--goal-tol", f.goal_tol, "reached: max |q - goal| below this at the end, rad")
      ->capture_default_str()
      ->check(kFinite);
  // CLI11 says only "A subcommand is required" for these; name the commands.
  const std::string first = argc > 1 ? argv[1] : "";
  bool known = false;
  for (const CLI::App* c : app.get_subcommands([](CLI::App*) { return true; })) known = known || c->get_name() == first;
  if (argc < 2 || (first[0] != '-' && !known)) {
    std::cerr << "rrr_model: error: " << (argc < 2 ? "missing command" : "unknown command '" + first + "'")
              << " (fk, jacobian, dynamics, regressor, simulate, plan; see --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rrr_model: error: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    json out;
    if (fk->parsed()) out = command_fk(f);
    else if (jac->parsed()) out = command_jacobian(f);
    else if (dyn->parsed()) out = command_dynamics(f);
    else if (reg->parsed()) out = command_regressor(f);
    else if (plan->parsed()) out = command_plan(f);
    else out = command_simulate(f);
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "rrr_model: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rrr_model: failed: " << e.what() << "\n";
    return 1;
  }
}
