#include "loop/loop_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "core/motor_inertia_arm.hpp"
#include "core/rigid_body/payload.hpp"
#include "description/load_robot.hpp"
#include "json_section.hpp"
#include "loop/parameters_json.hpp"
#include "planner/plan.hpp"
#include "trajectory_config.hpp"

namespace rrr {
namespace {

using namespace config;

using nlohmann::json;

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string joint_label(const RobotDescription& d, int i) {
  return "joint " + std::to_string(i + 1) + " (" + quoted(d.joints[i].name) + ")";
}

// The robot's sourced friction table, where one exists: only the shipped
// PUMA's (Armstrong, Khatib and Burdick; joint_friction.hpp). The one
// robot-specific lookup of the plant's friction.
std::optional<JointFriction> sourced_friction(const RobotDescription& d, FrictionModel m) {
  if (d.name == "puma560" && d.source == "built-in") return puma560_friction(m);
  return std::nullopt;
}

// A reader's or core's message as a ConfigError under "robot" (the readers'
// own messages may already name the key path robot.dh[...]).
ConfigError robot_error(const std::string& what) {
  return ConfigError(what.rfind("robot", 0) == 0 ? what : "robot: " + what);
}

// The arm's model, or a ConfigError under "robot" (validate(), M(0) positive definite).
std::unique_ptr<ArmModel> checked_arm_model(const RobotDescription& d) {
  try {
    return make_arm_model(d);
  } catch (const std::invalid_argument& e) {
    throw robot_error(e.what());
  }
}

// "robot": a shipped name, {"urdf": path, "base_link", "tip_link", "gravity"}
// or {"dh": [...], "links": [...], ...}.
RobotDescription robot_from_json(const json& j, const std::string& base_dir) {
  std::string names;
  for (const auto& n : shipped_robot_names()) names += (names.empty() ? "" : ", ") + quoted(n);
  const std::string forms = "a shipped robot (" + names + "), {\"urdf\": path, \"base_link\": .., \"tip_link\": ..} or "
                            "{\"dh\": [...], \"links\": [...]}";
  try {
    if (j.is_string()) {
      const std::string name = j.get<std::string>();
      const auto known = shipped_robot_names();
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        throw ConfigError("robot: unknown robot " + quoted(name) + "; give " + forms);
      }
      return shipped_description(name);
    }
    if (!j.is_object()) throw ConfigError("robot: must be " + forms);
    if (j.contains("urdf") == j.contains("dh")) throw ConfigError("robot: give exactly one of \"urdf\" or \"dh\"");
    if (j.contains("dh")) return dh_description_from_json(j, "robot");
    std::string path, base, tip;
    bool gravity_given = false;
    Vector3 gravity = Vector3::Zero();
    {
      Section s(j, "robot");  // closed (unknown keys named) before the file is read
      for (auto [key, out] : {std::pair<const char*, std::string*>{"urdf", &path}, {"base_link", &base}, {"tip_link", &tip}}) {
        if (!s.has(key)) throw ConfigError(s.child(key) + ": required (with robot.urdf: the chain runs from base_link to tip_link)");
        s.string(key, *out);
        if (out->empty()) throw ConfigError(s.child(key) + ": must not be empty");
      }
      gravity_given = s.has("gravity");
      s.vec3("gravity", gravity, -1e3, 1e3);
    }
    if (path[0] != '/' && !base_dir.empty()) path = base_dir + "/" + path;  // relative to the configuration's folder
    RobotDescription d = load_urdf_description(path, base, tip);
    if (gravity_given) d.gravity = gravity;
    return d;
  } catch (const std::invalid_argument& e) {
    throw robot_error(e.what());
  }
}

// "plant.model", "plant.puma560" and "controller.model" for a chain: over `o`.
ModelOptions model_options_from_json(const json& j, const std::string& where, ModelOptions o) {
  Section s(j, where);
  s.boolean("motor_inertia", o.motor_inertia);
  s.number("payload_kg", o.payload_kg, 0.0, 1000.0);
  s.vec3("payload_com_m", o.payload_com_m, -10.0, 10.0);
  s.number("mass_scale", o.mass_scale, 0.1, 10.0);
  return o;
}

// The defaults that depend on the robot, set as soon as "robot" is known:
// everything from the description (limits, joint count), nothing by name.
void set_robot(LoopConfig& c, const RobotDescription& d) {
  const std::unique_ptr<ArmModel> arm = checked_arm_model(d);
  c.robot = d;
  c.controller_robot = d;
  const int n = d.dof();
  if (n < 1 || n > kMaxJoints) throw robot_error("1.." + std::to_string(kMaxJoints) + " joints");  // checked_arm_model did; tells the compiler too
  c.initial = PlantState(n);
  // The values of the shipped files (default.json, puma560.json), so that a
  // key left out means what the file says (test_control compares them all):
  // gains wn = 20 rad/s, zeta = 1, i.e. Kp = wn^2, Kd = 2 zeta wn.
  c.gains.kp.setConstant(n, 400.0);  // = JointGains::uniform(n, 400, 40), without GCC 12's false memcpy-bound warning
  c.gains.kd.setConstant(n, 40.0);
  // Sliding mode (controller.type "sliding_mode"): lambda 20 1/s by default;
  // k and phi have none (they depend on the model error and on M^-1 and dt:
  // a default unsound on one arm chatters or loses the bound), so they stay
  // empty until the configuration gives them.
  c.sliding_mode.lambda.setConstant(n, 20.0);
  c.sliding_mode.k.resize(0);
  c.sliding_mode.phi.resize(0);
  // Adaptive (controller.type "adaptive"): lambda 20 1/s; K_D and Gamma have
  // no default (Gamma's scale is the parameters' own, which differ by orders
  // of magnitude between a mass and a tool inertia).
  c.adaptive.lambda.setConstant(n, 20.0);
  c.adaptive.damping.resize(0);
  c.adaptive.gamma.clear();
  c.limits.tau_max.resize(n);
  c.limits.q_min.resize(n);
  c.limits.q_max.resize(n);
  c.limits.qd_max.resize(n);
  for (int i = 0; i < n; ++i) {
    // inf where the description gives none: torque and velocity must then
    // come from "limits" (validate_loop_config names the joint); position
    // may stay unbounded (a continuous joint).
    c.limits.tau_max[i] = d.joints[i].tau_max;
    c.limits.q_min[i] = d.joints[i].q_min;
    c.limits.q_max[i] = d.joints[i].q_max;
    c.limits.qd_max[i] = d.joints[i].qd_max;
  }
  ModelOptions o;
  o.motor_inertia = d.motor_inertia;
  c.plant_model_options = c.controller_model_options = o;
  c.integrator.analytic_jacobian = arm->has_analytic_derivatives();
}

// "plant.friction": the model, and the robot's sourced table (the PUMA's)
// unless the values are given; a robot without one needs them.
JointFriction friction_from_json(const json& j, const LoopConfig& c) {
  Section s(j, "plant.friction");
  std::string model = "none";
  s.string("model", model);
  const auto m = parse_friction_model(model);
  if (!m) throw ConfigError("plant.friction.model: must be \"none\", \"smooth\" or \"stick_slip\" (got \"" + model + "\")");
  const int n = c.dof();
  const std::optional<JointFriction> sourced = sourced_friction(c.robot, *m);
  JointFriction f = sourced.value_or(JointFriction{});
  f.model = *m;
  f = f.resized(n);
  const bool positive_given = s.has("coulomb_positive"), negative_given = s.has("coulomb_negative");
  if (!sourced && f.active() && !positive_given) {
    throw ConfigError("plant.friction.coulomb_positive: required for robot " + quoted(c.robot.name) +
                      " (it has no sourced friction values)");
  }
  s.joints("viscous", f.viscous, n, 0.0, 1e6);
  s.joints("coulomb_positive", f.coulomb_positive, n, 0.0, 1e6);
  s.joints("coulomb_negative", f.coulomb_negative, n, 0.0, 1e6);
  if (positive_given && !negative_given) f.coulomb_negative = f.coulomb_positive;  // symmetric unless told
  s.number("static_ratio", f.static_ratio, 1.0, 100.0);
  s.number("smooth_velocity", f.smooth_velocity, 0.0, 10.0, true);
  return f;
}

// "controller.friction_compensation": the controller's own smooth friction
// model, from the robot's sourced table unless the values are given.
LoopConfig::FrictionCompensationSettings compensation_from_json(const json& j, const LoopConfig& c) {
  Section s(j, "controller.friction_compensation");
  const int n = c.dof();
  LoopConfig::FrictionCompensationSettings fc;
  const std::optional<JointFriction> sourced = sourced_friction(c.controller_robot, FrictionModel::kSmooth);
  JointFriction f = sourced.value_or(JointFriction{});
  f.model = FrictionModel::kSmooth;
  f = f.resized(n);
  const bool positive_given = s.has("coulomb_positive"), negative_given = s.has("coulomb_negative");
  if (!sourced && !positive_given) {
    throw ConfigError("controller.friction_compensation.coulomb_positive: required for robot " +
                      quoted(c.controller_robot.name) + " (it has no sourced friction values)");
  }
  s.joints("viscous", f.viscous, n, 0.0, 1e6);
  s.joints("coulomb_positive", f.coulomb_positive, n, 0.0, 1e6);
  s.joints("coulomb_negative", f.coulomb_negative, n, 0.0, 1e6);
  if (positive_given && !negative_given) f.coulomb_negative = f.coulomb_positive;  // symmetric unless told
  s.number("smooth_velocity", f.smooth_velocity, 0.0, 10.0, true);
  s.number("scale", fc.scale, 0.0, 10.0, true);
  f.viscous *= fc.scale;
  f.coulomb_positive *= fc.scale;
  f.coulomb_negative *= fc.scale;
  std::string velocity = "desired";
  s.string("velocity", velocity);
  if (velocity == "desired") fc.velocity = CompensationVelocity::kDesired;
  else if (velocity == "measured") fc.velocity = CompensationVelocity::kMeasured;
  else throw ConfigError("controller.friction_compensation.velocity: must be \"desired\" or \"measured\" (got \"" + velocity + "\")");
  fc.model = f;
  return fc;
}

// Why `d` has no nominal B, for the error of a key that is then required.
std::string no_nominal_b(const RobotDescription& d) {
  for (int i = 0; i < d.dof(); ++i) {
    if (!(d.bodies[i].Jm > 0)) {
      return "robot " + quoted(d.name) + " has no nominal motor inertia: " + joint_label(d, i) +
             " has no motor inertia Jm in its description";
    }
  }
  return "robot " + quoted(d.name) + " has no nominal motor inertia";
}

// "plant.flexible": Kj required; Dj zeros unless given; B the robot's
// nominal one (nominal_motor_inertia()) unless given, required without one.
FlexibleJoints flexible_from_json(const json& j, const LoopConfig& c) {
  Section s(j, "plant.flexible");
  const int n = c.dof();
  FlexibleJoints f;
  f.damping = JointVector::Zero(n);
  if (!s.has("stiffness")) throw ConfigError("plant.flexible.stiffness: required (N m/rad per joint)");
  const std::optional<JointVector> nominal = nominal_motor_inertia(c.robot);
  if (!nominal && !s.has("motor_inertia")) {
    throw ConfigError("plant.flexible.motor_inertia: required (kg m^2 per joint): " + no_nominal_b(c.robot));
  }
  if (nominal) f.motor_inertia = *nominal;
  s.joints("stiffness", f.stiffness, n, 0.0, 1e12, true);
  s.joints("damping", f.damping, n, 0.0, 1e9);
  s.joints("motor_inertia", f.motor_inertia, n, 0.0, 1e6, true);
  return f;
}

SensorSettings sensing_from_json(const json& j, const LoopConfig& c) {
  Section s(j, "sensing");
  SensorSettings ss;
  const int n = c.dof();
  // Encoders sit on the motors: |G| from the description's bodies (the
  // PUMA's table); left empty (1) when every G is 1.
  bool geared = false;
  for (int i = 0; i < n; ++i) geared = geared || std::abs(c.robot.bodies[i].G) != 1.0;
  if (geared) {
    ss.gear_ratio.resize(n);
    for (int i = 0; i < n; ++i) ss.gear_ratio[i] = std::abs(c.robot.bodies[i].G);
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
// description (never the plant's): the RRR's parameters, or a chain's model
// options; and its own motors' B ("flexible.motor_inertia").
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
  if (c.controller_robot.rrr_closed_form) {
    const RrrParameters p = parameters_from_json(links, "controller.model", *c.controller_robot.rrr_closed_form);
    c.controller_robot.rrr_closed_form = p;
    c.controller_robot.gravity = Vector3(0, -p.g, 0);
  } else {
    c.controller_model_options = model_options_from_json(links, "controller.model", c.controller_model_options);
    if (c.plant_options.flexible && links.contains("motor_inertia")) {
      c.notes.push_back("controller.model.motor_inertia is not used with plant.flexible: the controller's motors are "
                        "controller.model.flexible.motor_inertia (B)");
    }
  }
}

// A chain's model with its options (the motors' G^2 Jm left out with
// flexible joints: they are B); the RRR's closed form as it is.
std::unique_ptr<ArmModel> links_model(const RobotDescription& d, ModelOptions o, bool flexible) {
  if (d.rrr_closed_form) return make_arm_model(d);
  if (flexible) o.motor_inertia = false;
  return make_arm_model(apply_model_options(d, o));
}

}  // namespace

RobotDescription apply_model_options(RobotDescription d, const ModelOptions& o) {
  if (!(std::isfinite(o.mass_scale) && o.mass_scale > 0)) throw std::invalid_argument("mass_scale: must be finite and > 0");
  d.motor_inertia = o.motor_inertia;
  for (auto& body : d.bodies) {
    body.m *= o.mass_scale;
    body.I *= o.mass_scale;
  }
  if (d.bodies.empty() || o.payload_kg == 0.0) {
    if (!(std::isfinite(o.payload_kg) && o.payload_kg >= 0)) throw std::invalid_argument("payload mass must be finite and >= 0");
    return d;
  }
  // The payload is given in the tool frame; the last body's parameters are in frame {N}.
  Vector3 r = o.payload_com_m;
  if (!d.tool.isIdentity(0.0)) r = d.tool.topLeftCorner<3, 3>() * r + d.tool.topRightCorner<3, 1>();
  ChainModel<1> last;  // the same lumping as the PUMA's make_puma560_arm, on the last body alone
  last.bodies[0] = d.bodies.back();
  add_point_payload(last, 1, o.payload_kg, r);
  d.bodies.back() = last.bodies[0];
  return d;
}

std::optional<JointVector> nominal_motor_inertia(const RobotDescription& d) {
  if (d.rrr_closed_form) {
    JointVector b(3);
    b << 0.05, 0.02, 0.002;  // no sourced motors: default.json's values
    return b;
  }
  JointVector b(d.dof());
  for (int i = 0; i < d.dof(); ++i) {
    const DhLinkInertia& body = d.bodies[i];
    if (!(body.Jm > 0)) return std::nullopt;
    b[i] = body.G * body.G * body.Jm;  // reflected through the gear: B = G^2 Jm
  }
  return b;
}

const char* controller_type_name(ControllerType t) noexcept {
  switch (t) {
    case ControllerType::kComputedTorque: return "computed_torque";
    case ControllerType::kPdGravity: return "pd_gravity";
    case ControllerType::kSlidingMode: return "sliding_mode";
    case ControllerType::kAdaptive: return "adaptive";
  }
  return "unknown";
}

JointVector LoopConfig::controller_B() const {
  if (controller_motor_inertia.size() != 0) return controller_motor_inertia;
  return nominal_motor_inertia(controller_robot).value_or(JointVector());
}

std::unique_ptr<ArmModel> LoopConfig::plant_model() const {
  return links_model(robot, plant_model_options, plant_options.flexible);
}

std::unique_ptr<ArmModel> LoopConfig::controller_arm_model() const {
  std::unique_ptr<ArmModel> links = links_model(controller_robot, controller_model_options, plant_options.flexible);
  if (!plant_options.flexible) return links;
  return std::make_unique<MotorInertiaArm>(*links, controller_B());
}

std::optional<JointFriction> LoopConfig::compensation_friction_model() const {
  if (!friction_compensation) return std::nullopt;
  return friction_compensation->model.resized(dof());
}

LoopConfig loop_config_for(const RobotDescription& d) {
  LoopConfig c;
  set_robot(c, d);
  return c;
}

hardware::RobotServoConfig LoopConfig::robot_servo_config() const {
  hardware::RobotServoConfig s = servo;
  s.period_s = period_s();
  s.limits = limits;
  if (s.damping.size() == 0) s.damping = 0.1 * limits.tau_max;  // N m s/rad: full torque at 10 rad/s
  return s;
}

long LoopConfig::ticks() const noexcept { return std::lround(duration_s * rate_hz); }
double LoopConfig::period_s() const noexcept { return 1.0 / rate_hz; }

namespace {
// "planner": the cross-field rules (the reader checked each value's type and range).
void validate_planner(const LoopConfig& c) {
  const PlannerRun& p = c.planner;
  const int n = c.dof();
  if (p.follow && !c.trajectory.empty()) {
    throw ConfigError("planner.enabled: the planner decides the motion; remove \"trajectory\" (or set planner.enabled "
                      "false, or planner.follow false to run it in the shadow of the trajectory)");
  }
  if (p.goal_q.size() != n) {
    throw ConfigError("planner.goal_q: required, one entry per joint (" + std::to_string(n) + "), rad");
  }
  for (int i = 0; i < n; ++i) {
    if (!(p.goal_q[i] >= c.limits.q_min[i] && p.goal_q[i] <= c.limits.q_max[i])) {
      throw ConfigError("planner.goal_q[" + std::to_string(i) + "]: " + fmt(p.goal_q[i]) +
                        " rad is outside limits.q_min/q_max");
    }
  }
  if (!(std::isfinite(p.rate_hz) && p.rate_hz > 0 && p.rate_hz <= c.rate_hz)) {
    throw ConfigError("planner.rate_hz: must be in (0, loop.rate_hz] (got " + fmt(p.rate_hz) + ")");
  }
  const double every = c.rate_hz / p.rate_hz;
  if (std::abs(every - std::round(every)) > 1e-9) {
    throw ConfigError("planner.rate_hz: loop.rate_hz / planner.rate_hz must be a whole number of ticks (got " +
                      fmt(every) + ")");
  }
  if (auto err = planner::validate(p.settings)) throw ConfigError(*err);
  if (auto err = planner::validate(p.obstacles)) throw ConfigError("planner.obstacles: " + *err);
  if (p.hold_after_refused < 1) throw ConfigError("planner.hold_after_refused: must be >= 1");
}
}  // namespace

void validate_loop_config(const LoopConfig& c) {
  if (!(std::isfinite(c.rate_hz) && c.rate_hz >= 1.0 && c.rate_hz <= 100000.0)) {
    throw ConfigError("loop.rate_hz: must be in [1, 100000] (got " + fmt(c.rate_hz) + ")");
  }
  if (!(std::isfinite(c.duration_s) && c.duration_s > 0 && c.duration_s <= 1e6)) {
    throw ConfigError("loop.duration_s: must be in (0, 1e6] (got " + fmt(c.duration_s) + ")");
  }
  if (c.ticks() < 1) throw ConfigError("loop.duration_s: shorter than one period at loop.rate_hz");
  const int n = c.dof();
  if (c.robot.rrr_closed_form) {
    if (auto err = validate(*c.robot.rrr_closed_form)) throw ConfigError("plant.parameters." + *err);
  }
  if (c.controller_robot.rrr_closed_form) {
    if (auto err = validate(*c.controller_robot.rrr_closed_form)) throw ConfigError("controller.model." + *err);
  }
  if (auto err = validate(c.robot)) throw robot_error(*err);
  if (c.controller_robot.dof() != n) throw ConfigError("controller.model: a different arm from the robot's");
  if (c.integrator.method == IntegratorMethod::kCvodeBdf && c.integrator.analytic_jacobian &&
      !checked_arm_model(c.robot)->has_analytic_derivatives()) {
    throw ConfigError("integrator.jacobian: \"analytic\" needs a model with analytic derivatives, and robot " +
                      quoted(c.robot.name) + "'s chain has none (only the RRR's closed form does); use "
                      "\"difference-quotient\"");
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
  if (c.plant_options.flexible && c.controller_motor_inertia.size() == 0 && !nominal_motor_inertia(c.controller_robot)) {
    throw ConfigError("controller.model.flexible.motor_inertia: required (kg m^2 per joint): " +
                      no_nominal_b(c.controller_robot) + ", and the controller does not take the plant's B");
  }
  if (auto err = validate(c.plant_options, n)) throw ConfigError("plant." + *err);
  if (c.arm.kind == LoopConfig::Arm::kLcm) {
    if (c.offline) throw ConfigError("arm.kind: \"lcm\" runs on the robot's clock, in real time: not with loop.offline (--offline)");
    if (c.torque_delay_ticks != 0) {
      throw ConfigError("controller.torque_delay_ticks: must be 0 with arm.kind \"lcm\" (the wire is the delay)");
    }
    if (c.plant_options.flexible) {
      throw ConfigError("plant.flexible: not with arm.kind \"lcm\" (robot_state_t carries no motor state)");
    }
    if (!(c.arm.state_timeout_s > c.period_s() && c.arm.state_timeout_s <= 10.0)) {
      throw ConfigError("arm.state_timeout_ms: must be in (one period = " + fmt(c.period_s() * 1e3) +
                        " ms, 10000] (got " + fmt(c.arm.state_timeout_s * 1e3) + ")");
    }
  }
  if (auto err = validate(c.sensing, n)) throw ConfigError("sensing." + *err);
  if (c.motor_velocity_gain.size() != 0 && !c.plant_options.flexible) {
    throw ConfigError("controller.motor_velocity_gain: for flexible joints only (plant.flexible)");
  }
  if (c.friction_compensation) {
    if (c.plant_options.flexible) {
      throw ConfigError("controller.friction_compensation: for rigid joints only (with plant.flexible the "
                        "friction acts on the motors, which this feed-forward does not model)");
    }
    if (auto err = validate(c.friction_compensation->model, n)) {
      throw ConfigError("controller.friction_compensation." + *err);
    }
  }
  if (c.observer_gain.size() != 0) {
    if (c.plant_options.flexible) {
      throw ConfigError("controller.observer: for rigid joints only (with plant.flexible the controller's model is "
                        "the rigid limit, whose momentum the joints' springs do not conserve)");
    }
    if (c.observer_gain.size() != n) throw ConfigError("controller.observer.gain: must have one entry per joint");
    for (int i = 0; i < n; ++i) {
      // r_k+1 = r_k + K_O dt (tau_ext - r_k): monotone for K_O dt <= 1.
      if (!(c.observer_gain[i] > 0) || !(c.observer_gain[i] <= c.rate_hz)) {
        char rate[32];
        std::snprintf(rate, sizeof rate, "%g", c.rate_hz);
        throw ConfigError("controller.observer.gain[" + std::to_string(i) + "]: must be in (0, loop.rate_hz = " + rate +
                          "] 1/s (K_O dt <= 1, or the discrete estimate oscillates)");
      }
    }
  }
  if (c.disturbance_feedforward && c.observer_gain.size() == 0) {
    throw ConfigError("controller.disturbance_feedforward: needs controller.observer (the estimate it feeds forward)");
  }
  if (c.disturbance_feedforward && c.controller == ControllerType::kAdaptive) {
    // The observer runs on the nominal model, not theta^: its r would cancel
    // the very error the adaptation learns from.
    throw ConfigError("controller.disturbance_feedforward: not with the adaptive law (r, from the nominal model, "
                      "would cancel the tracking error theta^ adapts on); the observer may still estimate");
  }
  if (c.torque_delay_ticks < 0 || c.torque_delay_ticks > 1) {
    throw ConfigError("controller.torque_delay_ticks: must be 0 or 1");
  }
  // A limit the description does not give (inf) must come from the
  // configuration: saturation needs a finite torque, the velocity fault a
  // finite rate. (Position limits may stay infinite: a continuous joint.)
  for (int i = 0; i < n && i < c.limits.tau_max.size() && i < c.limits.qd_max.size(); ++i) {
    for (auto [key, v, what] : {std::tuple<const char*, double, const char*>{"torque", c.limits.tau_max[i], "effort (torque)"},
                                {"qd_max", c.limits.qd_max[i], "velocity"}}) {
      if (std::isinf(v)) {
        throw ConfigError(std::string("limits.") + key + ": required: " + joint_label(c.robot, i) + " of robot " +
                          quoted(c.robot.name) + " has no " + what + " limit in its description; set limits." + key +
                          " (one entry per joint)");
      }
    }
  }
  if (auto err = validate(c.limits)) throw ConfigError("limits." + *err);
  auto joints = [&](const char* what, const JointVector& v) {
    if (v.size() != n) {
      throw ConfigError(std::string(what) + ": " + std::to_string(v.size()) + " entries for the " +
                        c.robot.name + " arm's " + std::to_string(n) + " joints");
    }
  };
  joints("plant.initial_q", c.initial.q);
  joints("plant.initial_qd", c.initial.qd);
  joints("controller.kp", c.gains.kp);
  joints("controller.kd", c.gains.kd);
  if (c.controller == ControllerType::kSlidingMode) {
    if (c.sliding_mode.k.size() == 0) {
      throw ConfigError("controller.k: sliding_mode needs the robust gain per joint, N m, above the model error's "
                        "torque (no default)");
    }
    if (c.sliding_mode.phi.size() == 0) {
      throw ConfigError("controller.phi: sliding_mode needs the boundary layer's width per joint, rad/s, "
                        "phi_i >~ 2 dt k_i (M^-1)_ii so that s does not flip sign every tick (no default)");
    }
    joints("controller.lambda", c.sliding_mode.lambda);
    joints("controller.k", c.sliding_mode.k);
    joints("controller.phi", c.sliding_mode.phi);
    const SlidingModeGains& g = c.sliding_mode;
    if (!(g.lambda.array() > 0).all() || !g.lambda.allFinite()) {
      throw ConfigError("controller.lambda: every entry must be finite and > 0 (1/s)");
    }
    if (!(g.k.array() >= 0).all() || !g.k.allFinite()) throw ConfigError("controller.k: every entry must be finite and >= 0 (N m)");
    if (!(g.phi.array() >= 0).all() || !g.phi.allFinite()) {
      throw ConfigError("controller.phi: every entry must be finite and >= 0 (rad/s)");
    }
  }
  if (c.controller == ControllerType::kAdaptive) {
    if (c.adaptive.damping.size() == 0) {
      throw ConfigError("controller.damping: adaptive needs K_D per joint, N m s/rad, > 0 (no default)");
    }
    if (!c.adaptive.gamma.empty() && !(c.adaptive.gamma_relative < 0)) {
      throw ConfigError("controller: give gamma or gamma_relative, not both");
    }
    if (c.adaptive.gamma.empty() && !(c.adaptive.gamma_relative < 0) && !std::isfinite(c.adaptive.gamma_relative)) {
      throw ConfigError("controller.gamma_relative: must be finite and >= 0");
    }
    if (c.adaptive.gamma.empty() && c.adaptive.gamma_relative < 0) {
      throw ConfigError("controller.gamma: adaptive needs the adaptation gain Gamma: one number, one per "
                        "parameter of the controller's model, or gamma_relative (no default)");
    }
    joints("controller.lambda", c.adaptive.lambda);
    joints("controller.damping", c.adaptive.damping);
    if (!(c.adaptive.lambda.array() > 0).all() || !c.adaptive.lambda.allFinite()) {
      throw ConfigError("controller.lambda: every entry must be finite and > 0 (1/s)");
    }
    if (!(c.adaptive.damping.array() > 0).all() || !c.adaptive.damping.allFinite()) {
      throw ConfigError("controller.damping: every entry must be finite and > 0 (N m s/rad)");
    }
    for (double g : c.adaptive.gamma) {
      if (!(g >= 0) || !std::isfinite(g)) throw ConfigError("controller.gamma: every entry must be finite and >= 0");
    }
    const int p = c.controller_arm_model()->parameter_count();
    if (p == 0) {
      throw ConfigError("controller.type: adaptive needs a controller model with a regressor; the " +
                        c.controller_robot.name + " model has none");
    }
    if (!c.adaptive.gamma.empty() && c.adaptive.gamma.size() != 1 &&
        c.adaptive.gamma.size() != static_cast<std::size_t>(p)) {
      throw ConfigError("controller.gamma: " + std::to_string(c.adaptive.gamma.size()) +
                        " entries for the controller model's " + std::to_string(p) +
                        " parameters (give one number, or one per parameter: rrr_model regressor lists them)");
    }
  }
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
  if (c.planner.enabled) validate_planner(c);
  if (c.realtime.spin_margin_us * 1e-6 >= c.period_s()) {
    throw ConfigError("loop.realtime.spin_margin_us: must be shorter than the period");
  }
  // The models the loop will build, once here: a model that cannot be made
  // (M singular once plant.flexible takes the motors' G^2 Jm out of it) is a
  // configuration error, not an exception at start-up.
  try {
    (void)c.plant_model();
    (void)c.controller_arm_model();
  } catch (const std::invalid_argument& e) {
    throw robot_error(std::string("the models cannot be built: ") + e.what());
  }
}

namespace {
// Without plant.initial_q the arm starts at q = 0, except a joint whose range
// leaves 0 out (the Panda's joint 4, [-3.07, -0.07] rad): it starts at the
// middle of its range (or at its one finite limit), and the summary says so.
void start_within_limits(LoopConfig& c) {
  for (int i = 0; i < c.dof(); ++i) {
    const double lo = c.limits.q_min[i], hi = c.limits.q_max[i];
    if (lo <= 0.0 && 0.0 <= hi) continue;
    // The middle of a finite range; 0.1 rad inside a one-sided one (not on it).
    const double q = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : (std::isfinite(lo) ? lo + 0.1 : hi - 0.1);
    c.initial.q[i] = q;
    c.notes.push_back("plant.initial_q not given: joint " + std::to_string(i + 1) + " (\"" + c.robot.joints[i].name +
                      "\") starts at " + fmt(q) + " rad, inside its limits [" + fmt(lo) + ", " + fmt(hi) +
                      "] rad, which leave 0 out");
  }
}
// A parameter's symbol, its name without the unit or the definition:
// "m_6 [kg]" -> "m_6", "theta2 = L3 m3 / 2 [kg m]" -> "theta2".
std::string parameter_symbol(const char* name) {
  const std::string s(name);
  return s.substr(0, std::min(s.find(" ["), s.find(" = ")));
}

// "gamma": {"m_6": 5000, "mr_z_6": 100, ...}: Gamma's diagonal by parameter
// name (`rrr_model regressor`'s names, without the unit); a parameter not
// named is not adapted (Gamma_k = 0).
std::vector<double> gamma_from_names(const json& g, const std::string& where, const ArmModel& model) {
  const int p = model.parameter_count();
  if (p == 0) {
    throw ConfigError(where + ": the controller's model (" + model.name() + ") has no regressor, so no parameters to name");
  }
  std::vector<double> gamma(static_cast<std::size_t>(p), 0.0);
  config::Section s(g, where);
  for (auto it = g.begin(); it != g.end(); ++it) {
    int k = 0;
    while (k < p && parameter_symbol(model.parameter_name(k)) != it.key()) ++k;
    if (k == p) {
      throw ConfigError(s.child(it.key()) + ": not a parameter of the controller's model (its " + std::to_string(p) +
                        " are listed by `rrr_model regressor`, e.g. \"" + parameter_symbol(model.parameter_name(0)) +
                        "\", \"" + parameter_symbol(model.parameter_name(p - 1)) + "\")");
    }
    s.number(it.key(), gamma[static_cast<std::size_t>(k)], 0.0, 1e12);
  }
  return gamma;
}

// "planner": {"enabled", "rate_hz", "goal_q", "obstacles": [{"center", "radius",
// "velocity"}], "horizon", "dt", "obstacle_mode", "solve_mode", "link_radius",
// "tool_radius", "clearance_margin", "guide", "hold_after_refused"}.
void read_planner(const json& j, LoopConfig& c) {
  Section s(j, "planner");
  PlannerRun& p = c.planner;
  const int n = c.dof();
  s.boolean("enabled", p.enabled);
  s.number("rate_hz", p.rate_hz, 0.0, 100000.0, true);
  s.joints("goal_q", p.goal_q, n, -kBig, kBig);
  s.integer("horizon", p.settings.horizon, 1, planner::kMaxHorizon);
  s.number("dt", p.settings.dt, 0.0, 10.0, true);
  std::string word;
  s.string("obstacle_mode", word);
  if (!word.empty()) {
    const auto m = planner::obstacle_mode_from_string(word);
    if (!m) throw ConfigError("planner.obstacle_mode: must be \"constraint\" or \"penalty\" (got \"" + word + "\")");
    p.settings.obstacle_mode = *m;
  }
  word.clear();
  s.string("solve_mode", word);
  if (!word.empty()) {
    const auto m = planner::solve_mode_from_string(word);
    if (!m) throw ConfigError("planner.solve_mode: must be \"rti\" or \"full\" (got \"" + word + "\")");
    p.settings.solve_mode = *m;
  }
  if (const json* r = s.take("link_radius")) {
    if (r->is_number()) {
      double x = 0;
      Section::read_numbers(json::array({*r}), s.child("link_radius"), &x, 1, 0.0, 10.0, true);
      p.settings.link_radius = {x};
    } else {
      if (!r->is_array() || r->empty()) throw ConfigError("planner.link_radius: a number or an array of numbers, m");
      p.settings.link_radius.resize(r->size());
      Section::read_numbers(*r, s.child("link_radius"), p.settings.link_radius.data(), static_cast<int>(r->size()),
                            0.0, 10.0, true);
    }
  }
  s.number("tool_radius", p.settings.tool_radius, 0.0, 10.0);
  s.number("clearance_margin", p.settings.clearance_margin, 0.0, 10.0);
  s.boolean("guide", p.guide);
  s.integer("hold_after_refused", p.hold_after_refused, 1, 1000000);
  s.boolean("follow", p.follow);
  s.number("torque_share", p.torque_share, 0.0, 1.0, true);
  if (const json* o = s.take("obstacles")) {
    if (!o->is_array()) throw ConfigError("planner.obstacles: must be an array of {center, radius, velocity}");
    for (std::size_t k = 0; k < o->size(); ++k) {
      const std::string where = "planner.obstacles[" + std::to_string(k) + "]";
      Section so((*o)[k], where);
      planner::SphereObstacle sphere;
      if (!so.has("center") || !so.has("radius")) throw ConfigError(where + ": needs \"center\" (m) and \"radius\" (m)");
      so.vec3("center", sphere.center, -kBig, kBig);
      so.number("radius", sphere.radius, 0.0, kBig, true);
      so.vec3("velocity", sphere.velocity, -kBig, kBig);
      p.obstacles.push_back(sphere);
    }
  }
  p.settings.max_obstacles = std::max<int>(p.settings.max_obstacles, static_cast<int>(p.obstacles.size()));
}

}  // namespace

LoopConfig parse_loop_config(const std::string& json_text, const std::string& origin, const std::string& base_dir) {
  const json root = parse_json_text(json_text, origin);  // errors name the origin; a key given twice is one
  LoopConfig c;
  {
    Section top(root, "");
    if (const json* j = top.take("robot")) {
      set_robot(c, robot_from_json(*j, base_dir));
    } else {
      set_robot(c, shipped_description("rrr"));
    }
    const int n = c.dof();
    const bool rrr = c.robot.rrr_closed_form.has_value();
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
    std::string options_key;  // "plant.model" or "plant.puma560", when given
    bool plant_motor_inertia_given = false;
    bool initial_q_given = false;
    if (const json* j = top.take("plant")) {
      Section s(*j, "plant");
      if (const json* p = s.take("parameters")) {
        if (!rrr) throw ConfigError("plant.parameters: for the RRR's closed form only; a chain's options are plant.model");
        const RrrParameters params = parameters_from_json(*p, "plant.parameters");
        c.robot.rrr_closed_form = params;
        c.robot.gravity = Vector3(0, -params.g, 0);
      }
      const json* puma = s.take("puma560");
      const json* model = s.take("model");
      if (puma && model) throw ConfigError("plant.puma560: the same options as plant.model; give one of them (plant.model)");
      if (puma && c.robot.name != "puma560") {
        throw ConfigError("plant.puma560: for robot \"puma560\" only; any chain's options are plant.model");
      }
      if (model && rrr) throw ConfigError("plant.model: for a chain; the RRR's closed form takes plant.parameters");
      if (const json* p = puma ? puma : model) {
        options_key = puma ? "plant.puma560" : "plant.model";
        c.plant_model_options = model_options_from_json(*p, options_key, c.plant_model_options);
        plant_motor_inertia_given = p->contains("motor_inertia");
      }
      initial_q_given = s.has("initial_q");
      s.joints("initial_q", c.initial.q, n, -kBig, kBig);
      s.joints("initial_qd", c.initial.qd, n, -kBig, kBig);
      if (const json* f = s.take("friction")) c.plant_options.friction = friction_from_json(*f, c);
      if (const json* f = s.take("flexible")) {
        c.plant_options.flexible = true;
        c.plant_options.joints = flexible_from_json(*f, c);
        // A chain's G^2 Jm leaves M whatever plant.model.motor_inertia says:
        // with flexible joints the motors are B (plant_model()), and the summary says so.
        if (plant_motor_inertia_given) {
          c.notes.push_back(options_key + ".motor_inertia is not used with plant.flexible: the motors are "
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
      const json* gamma_by_name = nullptr;  // "gamma": {"m_6": ..., ...}
      std::string type = "computed_torque";
      s.string("type", type);
      if (type == "computed_torque") c.controller = ControllerType::kComputedTorque;
      else if (type == "pd_gravity") c.controller = ControllerType::kPdGravity;
      else if (type == "sliding_mode") c.controller = ControllerType::kSlidingMode;
      else if (type == "adaptive") c.controller = ControllerType::kAdaptive;
      else {
        throw ConfigError("controller.type: must be \"computed_torque\", \"pd_gravity\", \"sliding_mode\" or "
                          "\"adaptive\" (got \"" + type + "\")");
      }
      if (c.controller == ControllerType::kAdaptive) {
        // Slotine-Li: tau = Y theta^ - K_D s, theta^' = -Gamma Y^T s.
        s.joints("lambda", c.adaptive.lambda, n, 0.0, 1e5, true);
        s.joints("damping", c.adaptive.damping, n, 0.0, 1e6, true);
        if (const json* g = s.take("gamma")) {
          const std::string where = s.child("gamma");
          if (g->is_number()) {
            double x = 0.0;
            config::Section::read_numbers(json::array({*g}), where, &x, 1, 0.0, 1e12);
            c.adaptive.gamma.assign(1, x);
          } else if (g->is_array() && !g->empty() && g->size() <= static_cast<std::size_t>(kMaxParameters)) {
            c.adaptive.gamma.assign(g->size(), 0.0);
            config::Section::read_numbers(*g, where, c.adaptive.gamma.data(), static_cast<int>(g->size()), 0.0, 1e12);
          } else if (g->is_object() && !g->empty()) {
            gamma_by_name = g;  // resolved below, once controller.model has set the parameter set
          } else {
            throw ConfigError(where + ": must be a number (every parameter), an array of one number per "
                              "parameter of the controller's model, or an object {name: gamma} naming the "
                              "adapted parameters");
          }
        }
        if (s.has("gamma_relative")) {
          if (s.has("gamma")) throw ConfigError("controller: give gamma or gamma_relative, not both");
          s.number("gamma_relative", c.adaptive.gamma_relative, 0.0, 1e12);
        }
        for (const char* key : {"kp", "kd", "natural_frequency", "damping_ratio", "k", "phi"}) {
          if (s.has(key)) {
            throw ConfigError(s.child(key) + ": not a key of adaptive (its gains are lambda, damping, gamma)");
          }
        }
      }
      if (c.controller == ControllerType::kSlidingMode) {
        // Slotine-Li sliding mode: s = e' + Lambda e, tau = ... - K sat(s / phi).
        s.joints("lambda", c.sliding_mode.lambda, n, 0.0, 1e5, true);
        s.joints("k", c.sliding_mode.k, n, 0.0, 1e6);
        s.joints("phi", c.sliding_mode.phi, n, 0.0, 1e6);
        // The PD gains are not this law's: given here they would be read and ignored.
        for (const char* key : {"kp", "kd", "natural_frequency", "damping_ratio"}) {
          if (s.has(key)) {
            throw ConfigError(s.child(key) + ": not a key of sliding_mode (its gains are lambda, k, phi)");
          }
        }
      }
      if (const json* m = s.take("model")) controller_model_from_json(*m, c);
      if (gamma_by_name) c.adaptive.gamma = gamma_from_names(*gamma_by_name, s.child("gamma"), *c.controller_arm_model());
      if (const json* o = s.take("observer")) {
        Section so(*o, "controller.observer");
        if (!so.has("gain")) throw ConfigError("controller.observer.gain: required (K_O, 1/s per joint)");
        so.joints("gain", c.observer_gain, n, 0.0, 1e6, true);
      }
      s.boolean("disturbance_feedforward", c.disturbance_feedforward);
      // After the model: the sourced table is the controller's robot's.
      if (const json* f = s.take("friction_compensation")) c.friction_compensation = compensation_from_json(*f, c);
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
    if (!initial_q_given) start_within_limits(c);  // before the trajectory: its IK seeds at c.initial.q
    if (const json* j = top.take("trajectory")) read_trajectory(*j, c);
    if (const json* j = top.take("planner")) read_planner(*j, c);
    if (c.trajectory.empty() && !(c.planner.enabled && c.planner.follow)) {
      c.notes.push_back("no trajectory: the arm only holds its initial pose (until a trajectory command arrives)");
    }
    if (const json* j = top.take("servo")) {
      Section s(*j, "servo");
      double timeout_ms = c.servo.command_timeout_s * 1e3;
      s.number("command_timeout_ms", timeout_ms, 0.0, 10000.0, true);
      c.servo.command_timeout_s = timeout_ms * 1e-3;
      long window = c.servo.late_window, max_late = c.servo.max_late;
      s.integer("late_window", window, 1, 4096);
      s.integer("max_late", max_late, 0, 4095);
      c.servo.late_window = static_cast<int>(window);
      c.servo.max_late = static_cast<int>(max_late);
      std::string brake = c.servo.brake == hardware::BrakeKind::kZeroTorque ? "zero_torque" : "damped_hold";
      s.string("brake", brake);
      if (brake == "damped_hold") c.servo.brake = hardware::BrakeKind::kDampedHold;
      else if (brake == "zero_torque") c.servo.brake = hardware::BrakeKind::kZeroTorque;
      else throw ConfigError("servo.brake: must be \"damped_hold\" or \"zero_torque\" (got \"" + brake + "\")");
      s.joints("damping", c.servo.damping, n, 0.0, 1e6);
    }
    if (const json* j = top.take("arm")) {
      Section s(*j, "arm");
      std::string kind = c.arm.kind == LoopConfig::Arm::kLcm ? "lcm" : "simulated";
      s.string("kind", kind);
      if (kind == "simulated") c.arm.kind = LoopConfig::Arm::kSimulated;
      else if (kind == "lcm") c.arm.kind = LoopConfig::Arm::kLcm;
      else throw ConfigError("arm.kind: must be \"simulated\" or \"lcm\" (got \"" + kind + "\")");
      double state_ms = c.arm.state_timeout_s * 1e3, connect_ms = c.arm.connect_timeout_s * 1e3;
      s.number("state_timeout_ms", state_ms, 0.0, 10000.0, true);
      s.number("connect_timeout_ms", connect_ms, 0.0, 600000.0, true);
      c.arm.state_timeout_s = state_ms * 1e-3;
      c.arm.connect_timeout_s = connect_ms * 1e-3;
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
                                {"status_channel", &c.lcm.status_channel},
                                {"parameter_channel", &c.lcm.parameter_channel},
                                {"planner_goal_channel", &c.lcm.planner_goal_channel},
                                {"obstacles_channel", &c.lcm.obstacles_channel},
                                {"plan_channel", &c.lcm.plan_channel},
                                {"robot_state_channel", &c.lcm.robot_state_channel},
                                {"robot_command_channel", &c.lcm.robot_command_channel}}) {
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
  const auto slash = path.find_last_of('/');
  return parse_loop_config(j.dump(), path, slash == std::string::npos ? "" : path.substr(0, slash == 0 ? 1 : slash));
}

}  // namespace rrr
