#include "loop/loop_config.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/motor_inertia_arm.hpp"
#include "core/puma560_dynamics.hpp"
#include "core/rrr_arm_model.hpp"
#include "json_section.hpp"
#include "loop/parameters_json.hpp"
#include "trajectory_config.hpp"

namespace rrr {
namespace {

using namespace config;

using nlohmann::json;

// "plant.puma560" and "controller.model" for the PUMA: over `o`.
Puma560Options puma_options_from_json(const json& j, const std::string& where, Puma560Options o) {
  Section s(j, where);
  s.boolean("motor_inertia", o.motor_inertia);
  s.number("payload_kg", o.payload_kg, 0.0, 1000.0);
  s.vec3("payload_com_m", o.payload_com_m, -10.0, 10.0);
  s.number("mass_scale", o.mass_scale, 0.1, 10.0);
  return o;
}

// The defaults that depend on the robot, set as soon as "robot" is known.
void robot_defaults(LoopConfig& c) {
  const int n = c.dof();
  c.initial = PlantState(n);
  // The values of the shipped files (default.json, puma560.json), so that a
  // key left out means what the file says (test_control compares them all):
  // gains wn = 20 rad/s, zeta = 1, i.e. Kp = wn^2, Kd = 2 zeta wn.
  c.gains = JointGains::uniform(n, 400.0, 40.0);
  if (c.robot == Robot::kRrr) {
    c.limits.q_min = Vector3(-3.2, -3.2, -6.3);
    c.limits.q_max = Vector3(3.2, 3.2, 6.3);
    c.limits.qd_max = Vector3(15.0, 15.0, 30.0);
  }
  if (c.robot == Robot::kPuma560) {
    const auto q_lim = puma560_joint_limits();
    c.limits.tau_max = puma560_torque_limits();
    c.limits.q_min = q_lim[0];
    c.limits.q_max = q_lim[1];
    c.limits.qd_max = JointVector::Constant(n, 10.0);  // a safety envelope, not a manufacturer figure
    c.integrator.analytic_jacobian = false;            // the chain has no analytic derivatives
  }
}

// "plant.friction": the model, and for the PUMA its sourced table unless
// the values are given; the RRR has no sourced values, so they are required.
JointFriction friction_from_json(const json& j, const LoopConfig& c) {
  Section s(j, "plant.friction");
  std::string model = "none";
  s.string("model", model);
  const auto m = parse_friction_model(model);
  if (!m) throw ConfigError("plant.friction.model: must be \"none\", \"smooth\" or \"stick_slip\" (got \"" + model + "\")");
  const int n = c.dof();
  JointFriction f = c.robot == Robot::kPuma560 ? puma560_friction(*m) : JointFriction{};
  f.model = *m;
  f = f.resized(n);
  const bool positive_given = s.has("coulomb_positive"), negative_given = s.has("coulomb_negative");
  if (c.robot == Robot::kRrr && f.active() && !positive_given) {
    throw ConfigError("plant.friction.coulomb_positive: required for robot \"rrr\" (it has no sourced friction values)");
  }
  s.joints("viscous", f.viscous, n, 0.0, 1e6);
  s.joints("coulomb_positive", f.coulomb_positive, n, 0.0, 1e6);
  s.joints("coulomb_negative", f.coulomb_negative, n, 0.0, 1e6);
  if (positive_given && !negative_given) f.coulomb_negative = f.coulomb_positive;  // symmetric unless told
  s.number("static_ratio", f.static_ratio, 1.0, 100.0);
  s.number("smooth_velocity", f.smooth_velocity, 0.0, 10.0, true);
  return f;
}

// "plant.flexible": Kj required; Dj zeros unless given; B the robot's
// nominal one (nominal_motor_inertia()) unless given.
FlexibleJoints flexible_from_json(const json& j, const LoopConfig& c) {
  Section s(j, "plant.flexible");
  const int n = c.dof();
  FlexibleJoints f;
  f.damping = JointVector::Zero(n);
  f.motor_inertia = nominal_motor_inertia(c.robot);
  if (!s.has("stiffness")) throw ConfigError("plant.flexible.stiffness: required (N m/rad per joint)");
  s.joints("stiffness", f.stiffness, n, 0.0, 1e12, true);
  s.joints("damping", f.damping, n, 0.0, 1e9);
  s.joints("motor_inertia", f.motor_inertia, n, 0.0, 1e6, true);
  return f;
}

SensorSettings sensing_from_json(const json& j, const LoopConfig& c) {
  Section s(j, "sensing");
  SensorSettings ss;
  const int n = c.dof();
  if (c.robot == Robot::kPuma560) {
    // The PUMA's encoders sit on its motors: |G| from the dynamic model's table.
    const Puma560Model m = puma560_model(false);
    ss.gear_ratio.resize(6);
    for (int i = 0; i < 6; ++i) ss.gear_ratio[i] = std::abs(m.bodies[i].G);
  }
  long counts = 0;
  s.integer("counts_per_rev", counts, 0, 1L << 31);
  ss.counts_per_rev = counts;
  s.joints("gear_ratio", ss.gear_ratio, n, 0.0, 1e6, true);
  s.number("noise_std_rad", ss.noise_std, 0.0, 1.0);
  long seed = 1;
  s.integer("seed", seed, 0, 9007199254740991L);  // integers JSON carries exactly
  ss.seed = static_cast<std::uint64_t>(seed);
  std::string velocity = "true";
  s.string("velocity", velocity);
  if (velocity == "true") ss.velocity = VelocitySource::kTrue;
  else if (velocity == "backward_difference") ss.velocity = VelocitySource::kBackwardDifference;
  else throw ConfigError("sensing.velocity: must be \"true\" or \"backward_difference\" (got \"" + velocity + "\")");
  s.number("velocity_cutoff_hz", ss.velocity_cutoff_hz, 0.0, 1e6);
  if (ss.velocity == VelocitySource::kTrue && ss.velocity_cutoff_hz > 0) {
    // The low pass filters the difference quotient; the true rate has none to filter.
    throw ConfigError("sensing.velocity_cutoff_hz: filters the estimated velocity only; with sensing.velocity \"true\" "
                      "it would be ignored (set velocity \"backward_difference\" or the cutoff 0)");
  }
  return ss;
}

// "controller.model": the controller's own arm, over the robot's nominal
// model (never the plant's), and its own motors' B ("flexible.motor_inertia").
void controller_model_from_json(const json& j, LoopConfig& c) {
  if (!j.is_object()) throw ConfigError("controller.model: must be an object");
  json links = j;
  if (const auto it = links.find("flexible"); it != links.end()) {
    if (!c.plant_options.flexible) throw ConfigError("controller.model.flexible: for flexible joints only (plant.flexible)");
    {
      Section s(*it, "controller.model.flexible");  // refers to *it: closed before the erase
      s.joints("motor_inertia", c.controller_motor_inertia, c.dof(), 0.0, 1e6, true);
    }
    links.erase("flexible");
  }
  if (c.robot == Robot::kRrr) {
    c.controller_model = parameters_from_json(links, "controller.model", RrrParameters{});
  } else {
    c.puma_controller = puma_options_from_json(links, "controller.model", Puma560Options{});
    if (c.plant_options.flexible && links.contains("motor_inertia")) {
      c.notes.push_back("controller.model.motor_inertia is not used with plant.flexible: the controller's motors are "
                        "controller.model.flexible.motor_inertia (B)");
    }
  }
}

}  // namespace

JointVector nominal_motor_inertia(Robot r) {
  if (r == Robot::kPuma560) return puma560_reflected_motor_inertia();
  JointVector b(3);
  b << 0.05, 0.02, 0.002;
  return b;
}

JointVector LoopConfig::controller_B() const {
  return controller_motor_inertia.size() != 0 ? controller_motor_inertia : nominal_motor_inertia(robot);
}

const char* robot_name(Robot r) noexcept { return r == Robot::kRrr ? "rrr" : "puma560"; }

std::unique_ptr<ArmModel> LoopConfig::plant_model() const {
  if (robot == Robot::kRrr) return std::make_unique<RrrArmModel>(plant);
  Puma560Options o = puma_plant;
  if (plant_options.flexible) o.motor_inertia = false;  // the motors are the flexible model's B
  return make_puma560_arm(o);
}

std::unique_ptr<ArmModel> LoopConfig::controller_arm_model() const {
  std::unique_ptr<ArmModel> links;
  if (robot == Robot::kRrr) {
    links = std::make_unique<RrrArmModel>(controller_model);
  } else {
    Puma560Options o = puma_controller;
    if (plant_options.flexible) o.motor_inertia = false;
    links = make_puma560_arm(o);
  }
  if (!plant_options.flexible) return links;
  return std::make_unique<MotorInertiaArm>(*links, controller_B());
}

long LoopConfig::ticks() const noexcept { return std::lround(duration_s * rate_hz); }
double LoopConfig::period_s() const noexcept { return 1.0 / rate_hz; }

void validate_loop_config(const LoopConfig& c) {
  if (!(std::isfinite(c.rate_hz) && c.rate_hz >= 1.0 && c.rate_hz <= 100000.0)) {
    throw ConfigError("loop.rate_hz: must be in [1, 100000] (got " + fmt(c.rate_hz) + ")");
  }
  if (!(std::isfinite(c.duration_s) && c.duration_s > 0 && c.duration_s <= 1e6)) {
    throw ConfigError("loop.duration_s: must be in (0, 1e6] (got " + fmt(c.duration_s) + ")");
  }
  if (c.ticks() < 1) throw ConfigError("loop.duration_s: shorter than one period at loop.rate_hz");
  const int n = c.dof();
  if (c.robot == Robot::kRrr) {
    if (auto err = validate(c.plant)) throw ConfigError("plant.parameters." + *err);
    if (auto err = validate(c.controller_model)) throw ConfigError("controller.model." + *err);
  }
  if (c.robot != Robot::kRrr && c.integrator.method == IntegratorMethod::kCvodeBdf && c.integrator.analytic_jacobian) {
    throw ConfigError("integrator.jacobian: \"analytic\" is for robot \"rrr\" only (the puma560 chain has no "
                      "analytic derivatives); use \"difference-quotient\"");
  }
  if (auto err = validate(c.integrator)) throw ConfigError("integrator." + *err);
  if (c.controller_motor_inertia.size() != 0) {
    if (!c.plant_options.flexible) throw ConfigError("controller.model.flexible: for flexible joints only (plant.flexible)");
    if (c.controller_motor_inertia.size() != n) {
      throw ConfigError("controller.model.flexible.motor_inertia: must have one entry per joint");
    }
    if (!(c.controller_motor_inertia.array() > 0).all() || !c.controller_motor_inertia.allFinite()) {
      throw ConfigError("controller.model.flexible.motor_inertia: every entry must be finite and > 0");
    }
  }
  if (auto err = validate(c.plant_options, n)) throw ConfigError("plant." + *err);
  if (auto err = validate(c.sensing, n)) throw ConfigError("sensing." + *err);
  if (c.motor_velocity_gain.size() != 0 && !c.plant_options.flexible) {
    throw ConfigError("controller.motor_velocity_gain: for flexible joints only (plant.flexible)");
  }
  if (c.torque_delay_ticks < 0 || c.torque_delay_ticks > 1) {
    throw ConfigError("controller.torque_delay_ticks: must be 0 or 1");
  }
  if (auto err = validate(c.limits)) throw ConfigError("limits." + *err);
  auto joints = [&](const char* what, const JointVector& v) {
    if (v.size() != n) {
      throw ConfigError(std::string(what) + ": " + std::to_string(v.size()) + " entries for the " +
                        robot_name(c.robot) + " arm's " + std::to_string(n) + " joints");
    }
  };
  joints("plant.initial_q", c.initial.q);
  joints("plant.initial_qd", c.initial.qd);
  joints("controller.kp", c.gains.kp);
  joints("controller.kd", c.gains.kd);
  joints("limits.torque", c.limits.tau_max);
  for (std::size_t k = 0; k < c.trajectory.size(); ++k) {
    joints(("trajectory[" + std::to_string(k) + "].q").c_str(), c.trajectory[k].q);
  }
  for (int i = 0; i < n; ++i) {
    if (c.initial.q[i] < c.limits.q_min[i] || c.initial.q[i] > c.limits.q_max[i]) {
      throw ConfigError("plant.initial_q[" + std::to_string(i) + "]: outside limits.q_min/q_max");
    }
    if (std::abs(c.initial.qd[i]) > c.limits.qd_max[i]) {
      throw ConfigError("plant.initial_qd[" + std::to_string(i) + "]: above limits.qd_max");
    }
  }
  for (std::size_t k = 0; k < c.trajectory.size(); ++k) {
    for (int i = 0; i < n; ++i) {
      const double q = c.trajectory[k].q[i];
      if (q < c.limits.q_min[i] || q > c.limits.q_max[i]) {
        throw ConfigError("trajectory[" + std::to_string(k) + "]: joint " + std::to_string(i + 1) + " goal " + fmt(q) +
                          " rad is outside limits.q_min/q_max");
      }
    }
  }
  if (c.realtime.spin_margin_us * 1e-6 >= c.period_s()) {
    throw ConfigError("loop.realtime.spin_margin_us: must be shorter than the period");
  }
}

LoopConfig parse_loop_config(const std::string& json_text, const std::string& origin) {
  json root;
  try {
    root = json::parse(json_text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e999
    throw ConfigError(json_error_text(origin, e));
  }
  LoopConfig c;
  {
    Section top(root, "");
    if (const json* j = top.take("robot")) {
      if (!j->is_string()) throw ConfigError("robot: must be a string");
      const std::string r = j->get<std::string>();
      if (r == "rrr") c.robot = Robot::kRrr;
      else if (r == "puma560") c.robot = Robot::kPuma560;
      else throw ConfigError("robot: must be \"rrr\" or \"puma560\" (got \"" + r + "\")");
    }
    robot_defaults(c);
    const int n = c.dof();
    const bool rrr = c.robot == Robot::kRrr;
    if (const json* j = top.take("loop")) {
      Section s(*j, "loop");
      s.number("rate_hz", c.rate_hz, 1.0, 100000.0);
      s.number("duration_s", c.duration_s, 0.0, 1e6, true);
      s.boolean("offline", c.offline);
      s.integer("stop_after_consecutive_overruns", c.stop_after_consecutive_overruns, 0, 1000000000);
      s.boolean("profile_plant", c.profile_plant);
      if (const json* r = s.take("realtime")) {
        Section rt(*r, "loop.realtime");
        rt.integer("fifo_priority", c.realtime.fifo_priority, 0, 99);
        rt.boolean("lock_memory", c.realtime.lock_memory);
        rt.integer("cpu", c.realtime.cpu, -1, 1023);
        rt.number("spin_margin_us", c.realtime.spin_margin_us, 0.0, 1e6);
        rt.boolean("low_timer_slack", c.realtime.low_timer_slack);
      }
    }
    const json* controller_json = nullptr;
    bool puma_motor_inertia_given = false;
    if (const json* j = top.take("plant")) {
      Section s(*j, "plant");
      if (const json* p = s.take("parameters")) {
        if (!rrr) throw ConfigError("plant.parameters: for robot \"rrr\" only; the PUMA's options are plant.puma560");
        c.plant = parameters_from_json(*p, "plant.parameters");
      }
      if (const json* p = s.take("puma560")) {
        if (rrr) throw ConfigError("plant.puma560: for robot \"puma560\" only");
        c.puma_plant = puma_options_from_json(*p, "plant.puma560", c.puma_plant);
        puma_motor_inertia_given = p->contains("motor_inertia");
      }
      s.joints("initial_q", c.initial.q, n, -kBig, kBig);
      s.joints("initial_qd", c.initial.qd, n, -kBig, kBig);
      if (const json* f = s.take("friction")) c.plant_options.friction = friction_from_json(*f, c);
      if (const json* f = s.take("flexible")) {
        c.plant_options.flexible = true;
        c.plant_options.joints = flexible_from_json(*f, c);
        // The PUMA's G^2 Jm leaves M whatever plant.puma560.motor_inertia says:
        // with flexible joints the motors are B (plant_model()), and the summary says so.
        if (puma_motor_inertia_given) {
          c.notes.push_back("plant.puma560.motor_inertia is not used with plant.flexible: the motors are "
                            "plant.flexible.motor_inertia (B)");
        }
      }
    }
    if (const json* j = top.take("sensing")) c.sensing = sensing_from_json(*j, c);
    // The controller's model stays the nominal one (LoopConfig's defaults)
    // unless controller.model says otherwise: plant.* never reaches it.
    if (const json* j = top.take("integrator")) {
      Section s(*j, "integrator");
      std::string method = integrator_method_name(c.integrator.method);
      s.string("method", method);
      const auto m = parse_integrator_method(method);
      if (!m) throw ConfigError("integrator.method: must be \"cvode-adams\", \"cvode-bdf\" or \"rk4\" (got \"" + method + "\")");
      c.integrator.method = *m;
      s.number("rtol", c.integrator.rtol, 0.0, 1.0, true);
      s.number("atol", c.integrator.atol, 0.0, 1.0, true);
      s.integer("max_steps_per_tick", c.integrator.max_steps_per_tick, 1, 1000000);
      s.boolean("reinit_each_tick", c.integrator.reinit_each_tick);
      s.number("initial_step", c.integrator.initial_step, 0.0, 1.0);
      s.integer("max_order", c.integrator.max_order, 0, 12);
      std::string jac = c.integrator.analytic_jacobian ? "analytic" : "difference-quotient";
      s.string("jacobian", jac);
      if (jac != "analytic" && jac != "difference-quotient") {
        throw ConfigError("integrator.jacobian: must be \"analytic\" or \"difference-quotient\"");
      }
      c.integrator.analytic_jacobian = jac == "analytic";
      s.integer("rk4_substeps", c.integrator.rk4_substeps, 1, 10000);
    }
    controller_json = top.take("controller");
    if (controller_json) {
      Section s(*controller_json, "controller");
      std::string type = "computed_torque";
      s.string("type", type);
      if (type == "computed_torque") c.controller = ControllerType::kComputedTorque;
      else if (type == "pd_gravity") c.controller = ControllerType::kPdGravity;
      else throw ConfigError("controller.type: must be \"computed_torque\" or \"pd_gravity\" (got \"" + type + "\")");
      if (const json* m = s.take("model")) controller_model_from_json(*m, c);
      const bool by_frequency = s.has("natural_frequency") || s.has("damping_ratio");
      const bool direct = s.has("kp") || s.has("kd");
      if (by_frequency && direct) {
        throw ConfigError("controller: give natural_frequency/damping_ratio or kp/kd, not both");
      }
      if (by_frequency) {
        JointVector wn = JointVector::Constant(n, 10.0), zeta = JointVector::Constant(n, 1.0);
        s.joints("natural_frequency", wn, n, 0.0, 1e5, true);
        s.joints("damping_ratio", zeta, n, 0.0, 100.0, true);
        c.gains = JointGains::from_natural_frequency(wn, zeta);
      } else {
        s.joints("kp", c.gains.kp, n, 0.0, 1e10);
        s.joints("kd", c.gains.kd, n, 0.0, 1e10);
      }
      s.joints("motor_velocity_gain", c.motor_velocity_gain, n, 0.0, 1e6);
      s.integer("torque_delay_ticks", c.torque_delay_ticks, 0, 1);
    }
    if (const json* j = top.take("limits")) {
      Section s(*j, "limits");
      s.joints("torque", c.limits.tau_max, n, 0.0, 1e6, true);
      s.joints("q_min", c.limits.q_min, n, -kBig, kBig);
      s.joints("q_max", c.limits.q_max, n, -kBig, kBig);
      s.joints("qd_max", c.limits.qd_max, n, 0.0, 1e6, true);
    }
    if (const json* j = top.take("trajectory")) read_trajectory(*j, c);
    if (c.trajectory.empty()) {
      c.notes.push_back("no trajectory: the arm only holds its initial pose (until a trajectory command arrives)");
    }
    if (const json* j = top.take("output")) {
      Section s(*j, "output");
      s.string("summary_json", c.summary_path);
      s.string("trace_csv", c.trace_path);
      s.integer("trace_every", c.trace_every, 1, 1000000000);
      s.boolean("progress", c.progress);
    }
    if (const json* j = top.take("lcm")) {
      Section s(*j, "lcm");
      s.string("url", c.lcm.url);
      for (auto [key, field] : {std::pair<const char*, std::string*>{"state_channel", &c.lcm.state_channel},
                                {"batch_channel", &c.lcm.batch_channel},
                                {"timing_channel", &c.lcm.timing_channel},
                                {"command_channel", &c.lcm.command_channel},
                                {"status_channel", &c.lcm.status_channel}}) {
        s.string(key, *field);
        if (field->empty() || field->size() > 200) throw ConfigError(s.child(key) + ": must be 1..200 characters");
      }
      s.integer("publish_every", c.lcm.publish_every, 1, 1000000);
      s.integer("batch_size", c.lcm.batch_size, 0, 200);
      s.number("max_messages_per_s", c.lcm.max_messages_per_s, 0.0, 1e6);
    }
  }
  validate_loop_config(c);
  return c;
}

LoopConfig load_loop_config(const std::string& path) {
  const json j = read_json_file(path);  // errors name the file
  return parse_loop_config(j.dump(), path);
}

}  // namespace rrr
