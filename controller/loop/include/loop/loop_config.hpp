#pragma once
/// \file loop_config.hpp
/// Everything rrr_control needs to run, read from one JSON file (comments
/// allowed) by load_loop_config(). See app/config/default.json for the
/// documented default. Units SI; rates Hz; times s unless a name says _us / _ns.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "controller/controller.hpp"
#include "controller/friction_compensation.hpp"
#include "controller/limits.hpp"
#include "controller/sliding_mode.hpp"
#include "controller/task_space_goal.hpp"
#include "controller/trajectory.hpp"
#include "core/joint_sensors.hpp"
#include "core/plant.hpp"
#include "core/robot_description.hpp"
#include "hardware/robot_servo.hpp"
#include "loop/config_error.hpp"
#include "loop/realtime_settings.hpp"
#include "planner/planner_settings.hpp"

namespace rrr {

enum class ControllerType { kComputedTorque, kPdGravity, kSlidingMode, kAdaptive };
/// "computed_torque", "pd_gravity", "sliding_mode" or "adaptive": the law's controller.type.
const char* controller_type_name(ControllerType t) noexcept;

/// Changes to a chain's description for one model of it ("plant.model",
/// "controller.model"; "plant.puma560" is the same for robot "puma560"):
/// mismatch studies and a carried load. Not for the RRR's closed form, whose
/// parameters are "plant.parameters".
struct ModelOptions {
  bool motor_inertia = true;                    ///< add G^2 Jm to M's diagonal (default: the description's)
  double payload_kg = 0.0;                      ///< point mass carried by the last link, kg (>= 0)
  Vector3 payload_com_m = Vector3(0, 0, 0.1);   ///< its position in the tool frame, m
  /// Every link's mass and inertia times this (not the motors').
  double mass_scale = 1.0;
};

/// `d` with `o` applied: each body's m and I times mass_scale, then the
/// payload lumped into the last body (core/rigid_body/payload.hpp). Start-up only.
RobotDescription apply_model_options(RobotDescription d, const ModelOptions& o);

/// Fault injection for the tests, set in code only: the configuration file
/// has no key for it, so a production run cannot switch it on. All off by default.
struct FaultInjection {
  /// Ticks first .. first + count - 1 each busy-wait `us` microseconds
  /// after the plant step (extra compute time); first < 0: off.
  struct DelayWindow {
    long first = -1;
    long count = 0;
    double us = 0.0;
  };
  std::array<DelayWindow, 2> delays;
  long nan_state_tick = -1;    ///< tick at which q1 becomes NaN
  long nan_torque_tick = -1;   ///< tick at which the commanded tau1 becomes NaN
  /// Offline, how long the loop waits for the planner's answer before it
  /// stops with a fault, s (a solve takes milliseconds; a cold PUMA solve 0.1 s).
  double planner_answer_timeout_s = 30.0;
};

/// LCM telemetry and commands ("lcm" key). The URL comes from --lcm-url, then
/// this key, then the LCM_DEFAULT_URL environment variable; with none of them
/// LCM stays off (the default multicast URL is never used implicitly).
struct LcmSettings {
  std::string url;                                  ///< e.g. "udpm://239.255.76.67:7667?ttl=0", "memq://"
  std::string state_channel = "RRR_STATE";          ///< arm_state_t, one per published tick
  std::string batch_channel = "RRR_STATE_BATCH";    ///< arm_state_batch_t when batch_size > 1
  std::string timing_channel = "RRR_TIMING";        ///< loop_timing_t, one per state message
  std::string command_channel = "RRR_COMMAND";      ///< command_t, received
  std::string status_channel = "RRR_STATUS";        ///< status_t
  std::string parameter_channel = "RRR_PARAMETERS";  ///< parameter_estimate_t (adaptive law), every 10 ms
  std::string planner_goal_channel = "RRR_PLANNER_GOAL";  ///< planner_goal_t, received (planner.enabled)
  std::string obstacles_channel = "RRR_OBSTACLES";        ///< obstacles_t, received (planner.enabled)
  std::string plan_channel = "RRR_PLAN";                  ///< plan_t, one per planner solve
  std::string robot_state_channel = "RRR_ROBOT_STATE";    ///< robot_state_t, the robot's every tick (controller/hardware)
  std::string robot_command_channel = "RRR_ROBOT_COMMAND";  ///< robot_command_t, the controller's answers
  long publish_every = 1;                           ///< publish every Nth tick
  /// Ticks per message (1: arm_state_t per tick). 0 = automatic: 1 up to
  /// 2 kHz, rate / 1000 above (one message per ms), 100 in offline mode.
  long batch_size = 0;
  /// Most state messages per second (pacing); 0 = automatic: unlimited in
  /// real time, 1000 in offline mode (so UDP receivers keep up).
  double max_messages_per_s = 0;
  long effective_batch_size(double rate_hz, bool offline) const noexcept {
    if (batch_size > 0) return batch_size;
    if (offline) return 100;
    return rate_hz <= 2000.0 ? 1 : static_cast<long>(rate_hz / 1000.0 + 0.5);
  }
  double effective_max_messages_per_s(bool offline) const noexcept {
    return max_messages_per_s > 0 ? max_messages_per_s : (offline ? 1000.0 : 0.0);
  }
};

/// The planner thread ("planner", controller/planner/nmpc_planner.hpp):
/// when enabled it decides the motion. Every 1 / rate_hz s it solves from
/// the measured state towards goal_q around the spheres; the loop follows
/// each accepted plan (planner/plan_follower.hpp) and keeps the last one
/// through refused, late or failed solves. Off by default.
struct PlannerRun {
  bool enabled = false;
  double rate_hz = 20.0;  ///< solves per second, Hz; loop.rate_hz / rate_hz must be a whole number
  JointVector goal_q;     ///< rad, one per joint, within the limits (required when enabled)
  /// Spheres (circles in the RRR's plane, z = 0): centre at t = 0 (m),
  /// radius (m), velocity (m/s): centre(t) = center + velocity t.
  std::vector<planner::SphereObstacle> obstacles;
  planner::PlannerSettings settings;  ///< horizon, dt, obstacle_mode, radii, weights, solver
  /// Follow a global guide (planner/guide_path.hpp) planned once at the
  /// first solve, around the spheres where they are then; false: the goal itself.
  bool guide = true;
  /// Refused solves in a row after which the run reports that it holds (the
  /// last plan, which ends at rest) and why.
  int hold_after_refused = 3;
  /// The share of each torque limit (limits.torque) a plan may use, in
  /// (0, 1]: the rest is the feedback's headroom against tracking error and
  /// model error, so that the loop need not saturate.
  double torque_share = 0.9;
  /// false: shadow mode. The planner runs and is reported on, but the loop
  /// follows its "trajectory" as without it (what the planner costs the
  /// loop, with the motion unchanged: tools/bench/bench_planner_loop.sh).
  bool follow = true;
};

struct LoopConfig {
  double rate_hz = 1000.0;     ///< control rate, Hz
  double duration_s = 10.0;    ///< simulated (and, in real time, wall-clock) duration, s
  bool offline = false;        ///< run as fast as possible, no sleeping (not real time; same results)
  RealtimeSettings realtime;
  long stop_after_consecutive_overruns = 0;  ///< 0 = count and continue
  /// Time the plant and the law alone each tick (four more clock reads;
  /// summary "plant_us", "law_us", and "loop_own_us": compute_us less
  /// plant_us, tick by tick).
  bool profile_plant = false;

  /// The simulated arm ("robot"): a shipped description, a URDF's chain or a
  /// DH table, with plant.parameters applied when it is the RRR's closed form.
  RobotDescription robot = rrr_description();
  ModelOptions plant_model_options;  ///< "plant.model" ("plant.puma560"): chains only
  PlantState initial{3};       ///< initial q (rad), qd (rad/s), one per joint
  IntegratorSettings integrator;
  /// Friction and flexible joints of the simulated arm ("plant.friction",
  /// "plant.flexible"); with flexible joints a chain's link model leaves out
  /// the motor inertia, which is B (default the nominal G^2 Jm).
  PlantOptions plant_options;
  SensorSettings sensing;      ///< what the controller sees ("sensing"); ideal by default

  ControllerType controller = ControllerType::kComputedTorque;
  /// The controller's own estimate of the arm: the description as shipped or
  /// loaded (the RRR's closed form with its shipped parameters) unless
  /// "controller.model" says otherwise. Nothing under "plant" reaches it.
  RobotDescription controller_robot = rrr_description();
  ModelOptions controller_model_options;  ///< "controller.model" for a chain
  /// Flexible joints: the controller's estimate of the motors' inertia B,
  /// kg m^2 per joint ("controller.model.flexible.motor_inertia"); default
  /// the nominal B (nominal_motor_inertia()), whatever plant.flexible says.
  JointVector controller_motor_inertia;
  JointGains gains;
  /// controller.type "sliding_mode": "lambda" (1/s, > 0), "k" (N m, >= 0) and
  /// "phi" (rad/s, >= 0; 0 = pure switching), one entry per joint; unused
  /// by the other laws. Default lambda 20 per joint (set for n joints when
  /// the configuration is read); k and phi have no default: empty, and
  /// validation under sliding_mode names the missing one (exit 2). Tested
  /// values: controller/rrr_control/config/default.json and puma560.json.
  SlidingModeGains sliding_mode = {JointVector::Constant(3, 20.0), JointVector(), JointVector()};
  /// controller.type "adaptive" (controller/adaptive.hpp): "lambda" (1/s,
  /// > 0, default 20 per joint), "damping" K_D (N m s/rad, > 0, one per
  /// joint) and "gamma", Gamma's diagonal (>= 0, [theta_k]^2 / (N m rad)):
  /// one number for every parameter, one per parameter of the controller's
  /// model (`rrr_model regressor` lists them), or an object naming the
  /// adapted ones by symbol ({"m_6": 5000, "theta2": 7}; the others get 0:
  /// not adapted), resolved into one per parameter when read; or instead
  /// "gamma_relative" c (1/(N m rad), >= 0): Gamma_k = c theta_k(0)^2, each
  /// estimate adapting in proportion to its nominal size (an entry whose
  /// nominal is 0 is then not adapted). damping and one of gamma or
  /// gamma_relative have no default (validation names the missing one, exit 2).
  struct Adaptive {
    JointVector lambda = JointVector::Constant(3, 20.0);
    JointVector damping;
    std::vector<double> gamma;
    double gamma_relative = -1.0;  ///< < 0: not given
  } adaptive;
  /// Flexible joints: the composite law's gain Kf on thetad - qd, N m s/rad
  /// per joint, tau = tau_rigid - Kf (thetad - qd); empty = rigid computed
  /// torque alone ("controller.motor_velocity_gain").
  JointVector motor_velocity_gain;
  /// Friction feed-forward for any law ("controller.friction_compensation",
  /// controller/friction_compensation.hpp): tau += b v + c(v) tanh(v / v_eps)
  /// from the controller's own smooth model, at v = qd_d ("velocity":
  /// "desired", the default) or the measured qd ("measured"). The model is
  /// the robot's sourced table (the PUMA's, puma560_friction) unless
  /// "viscous" (N m s/rad), "coulomb_positive", "coulomb_negative" (N m) are
  /// given; a robot without one needs coulomb_positive. "smooth_velocity"
  /// v_eps (rad/s, default 1e-3) and "scale" (every b and c times it, (0, 10],
  /// default 1: a model 20 % off is 0.8 or 1.2). Rigid joints only.
  struct FrictionCompensationSettings {
    JointFriction model;  ///< kSmooth, n entries per vector, scale applied
    CompensationVelocity velocity = CompensationVelocity::kDesired;
    double scale = 1.0;   ///< as given (already in `model`)
  };
  std::optional<FrictionCompensationSettings> friction_compensation;  ///< none: off
  /// The momentum observer (controller/momentum_observer.hpp) on the
  /// controller's model: "controller.observer": {"gain": K_O per joint, 1/s,
  /// in (0, rate_hz]}, the bandwidth of its estimate r of the torque the model
  /// does not explain; empty = off. Rigid joints only.
  JointVector observer_gain;
  /// "controller.disturbance_feedforward": true subtracts r from the law's
  /// torque (tau = tau_law - r, cancelling the estimated disturbance); needs
  /// the observer. Default false: r is estimated and reported only.
  bool disturbance_feedforward = false;
  /// Ticks between computing a torque and applying it: 0, or 1 as a real
  /// controller that applies at the next sample ("controller.torque_delay_ticks").
  int torque_delay_ticks = 0;
  JointLimits limits;
  std::vector<Waypoint> trajectory;  ///< joint goals (task-space goals already converted)
  PlannerRun planner;                ///< "planner": off by default; when on (and followed), no "trajectory"

  /// Settings that are read but change nothing as written, and other facts a
  /// reader of the summary must not miss (e.g. "the arm only holds"): one
  /// sentence each, printed in the summary. Start-up only.
  std::vector<std::string> notes;

  std::string summary_path;    ///< summary JSON ("output.summary_json", --summary); "" = none (stdout only)
  std::string trace_path;      ///< CSV of every trace_every-th tick; "" = none
  long trace_every = 1;
  bool progress = true;        ///< one line per second on stderr on long runs
  LcmSettings lcm;
  FaultInjection faults;
  /// The robot's side of the wire, for rrr_robot ("servo": command_timeout_ms,
  /// late_window, max_late, brake, damping; controller/hardware/README.md).
  /// Its period and limits are the loop's (robot_servo_config()). The
  /// section is not called "robot": that key names the arm.
  hardware::RobotServoConfig servo;
  /// The arm the loop drives ("arm"; hardware/arm_interface.hpp).
  struct Arm {
    /// kSimulated: the in-process plant (the default). kLcm: a robot over
    /// LCM (rrr_robot or a driver for a real arm), the loop paced by its
    /// robot_state_t (event-driven; real time only).
    enum Kind { kSimulated, kLcm };
    Kind kind = kSimulated;
    /// kLcm: no robot_state_t for this long (s): the arm is lost, the loop
    /// stops (exit code 3). Default 10 ms, ten servo periods at 1 kHz.
    double state_timeout_s = 10e-3;
    /// kLcm, start-up: how long to wait for the robot's first state and for
    /// it to leave braking after the RESET, s.
    double connect_timeout_s = 2.0;
  };
  Arm arm;

  int dof() const noexcept { return robot.dof(); }  ///< joints of the robot
  /// The plant's and the controller's models of the arm. For flexible joints
  /// the plant's is the links alone and the controller's adds the motors'
  /// inertia B (MotorInertiaArm): the rigid limit it was designed for.
  /// Start-up only.
  std::unique_ptr<ArmModel> plant_model() const;
  std::unique_ptr<ArmModel> controller_arm_model() const;
  /// The friction feed-forward's model f^ with every vector filled for n
  /// joints (a configuration built in code may leave one empty): the law's
  /// and the observer's. Empty when friction_compensation is off.
  std::optional<JointFriction> compensation_friction_model() const;
  /// The controller's B (flexible joints): controller_motor_inertia, or the
  /// nominal one when that is empty. kg m^2 per joint.
  JointVector controller_B() const;
  /// `servo` with the period 1 / rate_hz, the limits, and the damping
  /// filled in when not given (D_i = 0.1 s x tau_max_i / rad: the brake's
  /// full torque at 10 rad/s). Start-up only.
  hardware::RobotServoConfig robot_servo_config() const;
  long ticks() const noexcept;       ///< round(duration_s * rate_hz)
  double period_s() const noexcept;  ///< 1 / rate_hz
};

/// The robot's nominal motor inertia B for flexible joints, kg m^2 per joint:
/// G^2 Jm from the description's bodies (the PUMA's: Armstrong, Khatib and
/// Burdick) when every joint has Jm > 0; for the RRR's closed form, which has
/// no sourced motors, (0.05, 0.02, 0.002), as in default.json; otherwise none
/// (plant.flexible.motor_inertia is then required).
std::optional<JointVector> nominal_motor_inertia(const RobotDescription& d);

/// A configuration for robot `d` with every other setting at its default
/// (what parse_loop_config gives for {"robot": ...}): limits from the
/// description, initial state zero, gains wn = 20 rad/s, zeta = 1. A joint
/// whose description gives no torque or velocity limit (inf) is a ConfigError
/// naming the joint and the key to set, by validate_loop_config (set
/// c.limits first). For tests and tools building a configuration in code.
/// Throws ConfigError when the description is invalid.
LoopConfig loop_config_for(const RobotDescription& d);

/// Reads and validates a configuration file. Throws ConfigError whose
/// message names the key path and the rule ("limits.torque[1]: must be > 0").
LoopConfig load_loop_config(const std::string& path);

/// Same, from JSON text (for tests); `origin` names the source in errors.
/// A relative "robot.urdf" path is relative to `base_dir` ("": the working
/// directory); load_loop_config passes the file's folder.
LoopConfig parse_loop_config(const std::string& json_text, const std::string& origin,
                             const std::string& base_dir = "");

/// Re-checks the cross-field rules after command-line overrides
/// (rate, duration). Throws ConfigError.
void validate_loop_config(const LoopConfig& c);

}  // namespace rrr
