#pragma once
/// \file plant.hpp
/// The simulated arm: state y = [q; qd], dynamics y' = [qd; qdd(q, qd, tau)]
/// from any ArmModel (the RRR closed form, the PUMA 560's rigid-body
/// algorithms), torque held constant over each control period (zero-order
/// hold). The state has 2n entries for an arm of n joints.
///
/// PlantOptions add what makes a plant realistic: joint friction with
/// Coulomb terms (smooth, or exact stick-slip whose events CVODE locates by
/// root finding: joint_friction.hpp) and elastic joints (Spong 1987,
/// flexible_joints.hpp), whose state y = [q; qd; theta; thetad] has 4n entries.
///
/// Every Plant allocates at construction only. step_to() integrates exactly to
/// the next sample time and never past it, does not allocate, does not throw and does no
/// I/O; a failure is reported in the StepResult, never silently.
///
/// Units: t, dt s; q rad; qd rad/s; tau N m.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/arm_model.hpp"
#include "core/flexible_joints.hpp"
#include "core/joint_friction.hpp"
#include "core/rrr_dynamics.hpp"

namespace rrr {

/// Joint state of the arm (n entries each; default-constructed: none).
struct PlantState {
  JointVector q;   ///< joint angles, rad (RRR: q1, q2 absolute, q3 tool roll)
  JointVector qd;  ///< joint rates, rad/s
  /// Flexible joints only (empty for a rigid arm): motor angles and rates
  /// reflected to the joint side of the gear, rad and rad/s.
  JointVector theta, thetad;

  PlantState() = default;
  /// At rest at q = 0, n joints.
  explicit PlantState(int n) : q(JointVector::Zero(n)), qd(JointVector::Zero(n)) {}
  PlantState(const JointVector& q0, const JointVector& qd0) : q(q0), qd(qd0) {}
};

enum class IntegratorMethod {
  kCvodeAdams,  ///< CVODE, Adams-Moulton with fixed-point iteration (non-stiff)
  kCvodeBdf,    ///< CVODE, BDF with Newton iteration and a dense linear solver
  kRk4,         ///< classical fixed-step Runge-Kutta 4 (baseline)
};

/// Integrator configuration. Defaults chosen by measurement (README, "Choosing
/// the integrator").
struct IntegratorSettings {
  IntegratorMethod method = IntegratorMethod::kCvodeAdams;
  double rtol = 1e-11;                ///< CVODE relative tolerance
  double atol = 1e-13;                ///< CVODE absolute tolerance (rad, rad/s)
  /// CVODE internal steps allowed per control period, in total over the
  /// restarts at friction events inside it (more ends the tick in CV_TOO_MUCH_WORK)
  long max_steps_per_tick = 500;
  bool reinit_each_tick = true;       ///< CVodeReInit at every torque jump (drops the history)
  double initial_step = 0.0;          ///< first internal step after a (re)start, s; 0 = CVODE's estimate
  int max_order = 0;                  ///< CVODE maximum order; 0 = method default (Adams 12, BDF 5)
  bool analytic_jacobian = true;      ///< BDF: the model's analytic Jacobian, else forward difference quotients (no allocation)
  int rk4_substeps = 1;               ///< RK4 steps per control period
  bool fused_vector_ops = true;       ///< CVODE: fused N_Vector operations (same results, fewer calls)
};

/// Parses "cvode-adams", "cvode-bdf", "rk4".
std::optional<IntegratorMethod> parse_integrator_method(const std::string& name);
const char* integrator_method_name(IntegratorMethod m) noexcept;

/// Checks ranges (tolerances finite and > 0, max steps >= 1, substeps >= 1,
/// order within the method's range, initial step >= 0). Message names the field.
std::optional<std::string> validate(const IntegratorSettings& s);

/// One friction event of stick-slip friction (for the record of a tick).
struct FrictionEvent {
  enum Kind { kStick, kBreakaway };
  double t = 0.0;     ///< time of the event, s
  int joint = 0;      ///< joint index (for flexible joints: its motor)
  Kind kind = kStick;
  int direction = 0;  ///< stick: the direction it was slipping in; breakaway: the new one (+1 / -1)
};

/// Cost of one step_to() call.
struct StepStats {
  long steps = 0;          ///< internal integrator steps taken this tick
  long rhs_evals = 0;      ///< right-hand-side (forward dynamics) evaluations this tick
  double last_step = 0.0;  ///< size of the last internal step, s
  /// Stick-slip friction events this tick, at its start (a new torque) or
  /// inside it, counted the same way by every integrator: a stick is a
  /// slipping joint coming to rest, a breakaway a stuck joint starting to
  /// slip. A reversal through v = 0 above breakaway is one of each.
  long sticks = 0;
  long breakaways = 0;
  long events = 0;         ///< sticks + breakaways
  long restarts = 0;       ///< CVODE: restarts at friction events inside the tick (root returns)
  /// The first kEventLog events of the tick in time order (all of them are counted above).
  static constexpr int kEventLog = 4;
  FrictionEvent event_log[kEventLog];
  int logged = 0;          ///< entries of event_log filled
  long jacobian_evals = 0; ///< CVODE BDF: Jacobian evaluations this tick (each 2n or 4n RHS calls if by differences)
  /// The time the integrator itself reports reaching, s (CVODE's tret; for
  /// RK4 the start time plus its substeps). Equal to t_next on success.
  double reached = 0.0;
};

struct StepResult {
  bool ok = true;
  int flag = 0;  ///< integrator return flag (CVODE's, < 0 on failure; 0 for RK4)
  StepStats stats;
};

/// What the plant adds to the arm model (all off by default: the ideal plant).
struct PlantOptions {
  JointFriction friction;          ///< on the joint (rigid) or on the motor (flexible)
  bool flexible = false;           ///< elastic joints, parameters in `joints`
  FlexibleJoints joints;
};

/// Checks the options for an arm of n joints; the message names the field
/// ("friction.viscous[2]: ...", "flexible.stiffness[0]: ...").
std::optional<std::string> validate(const PlantOptions& o, int n);

/// Flag of a step that met more friction events in one tick than it allows
/// (1000 restarts of CVODE at events; a Zeno-like chatter of stick and slip).
inline constexpr int kTooManyFrictionEvents = -1000;
inline constexpr long kMaxFrictionRestartsPerTick = 1000;
/// Flag of an RK4 step whose state or derivative is not finite (the state
/// stays at the last good sample).
inline constexpr int kNonFiniteState = -1001;

class Plant {
 public:
  virtual ~Plant() = default;
  /// Restarts the integration at time t0 (s) from x0. Not real-time safe for CVODE
  /// on first use; allocation-free afterwards.
  virtual void reset(double t0, const PlantState& x0) noexcept = 0;
  /// Integrates from time() to t_next (s, > time()) holding tau (N m) constant.
  /// The caller passes absolute sample times (t0 + k dt), so time does not drift.
  virtual StepResult step_to(const JointVector& tau, double t_next) noexcept = 0;
  virtual const PlantState& state() const noexcept = 0;
  virtual double time() const noexcept = 0;
  /// Overwrites the state (fault injection in tests; restarts CVODE's history).
  virtual void set_state(const PlantState& x) noexcept = 0;
  /// The arm being simulated (the plant's own copy; for flexible joints the
  /// link side, without the motors' inertia).
  virtual const ArmModel& model() const noexcept = 0;
  /// Stick-slip friction: +1 / -1 joint slipping in that direction, 0 stuck
  /// (for flexible joints: the motor). 0 for every joint without it.
  virtual int friction_mode(int joint) const noexcept = 0;
  /// The link accelerations qdd (rad/s^2) of the plant's own right-hand side
  /// at state x under torque tau (N m): friction in its current modes, and
  /// for flexible joints the spring's torque on the links (tau acts on the
  /// motors). For telemetry; allocation-free.
  virtual JointVector acceleration(const PlantState& x, const JointVector& tau) const noexcept = 0;
};

class PlantDynamics;  // the right-hand side the plants share (core/src/plant_dynamics.hpp)

/// The plant's right-hand side apart from any plant: its own copy of the model
/// and the options, so that derived telemetry (qdd) is computed off the loop's
/// thread, exactly as the plant evaluates it. Built at start-up (allocates);
/// at_tick_start() does not allocate. One per thread.
class PlantAccelerations {
 public:
  /// Throws std::invalid_argument naming the field if the options are invalid.
  PlantAccelerations(const ArmModel& model, const PlantOptions& options);
  ~PlantAccelerations();
  PlantAccelerations(const PlantAccelerations&) = delete;
  PlantAccelerations& operator=(const PlantAccelerations&) = delete;

  /// qdd (rad/s^2) of the plant's right-hand side at x = x(t_k) under the
  /// torque tau (N m) applied over [t_k, t_k+1), with the friction modes in
  /// effect at t_k: `modes_before` (n entries, Plant::friction_mode read just
  /// before step_to: the modes the previous tick ended with) go through the
  /// same update the plant makes at a tick's start (a new torque may release a
  /// stuck joint; a joint at rest may stick). `modes_at_tk` (n entries, may
  /// be null) receives the modes used. Without stick-slip the modes are
  /// ignored (all 0). NaN where x is not finite.
  JointVector at_tick_start(const PlantState& x, const JointVector& tau, const std::int8_t* modes_before,
                            std::int8_t* modes_at_tk = nullptr) noexcept;
  /// The model (the plant's link side).
  const ArmModel& model() const noexcept;

 private:
  std::unique_ptr<PlantDynamics> dyn_;
};

/// Creates the plant for `model` (copied) with the given integrator and
/// options, starting at t0 (s) from x0; an empty x0.q or x0.qd stands for
/// zeros, and for flexible joints an empty theta or thetad for q or qd.
/// Throws std::invalid_argument naming the field if the settings or options
/// are invalid, x0 has the wrong number of joints, or an analytic Jacobian is
/// asked of a model that has none; std::runtime_error if SUNDIALS cannot be
/// set up. Start-up only.
std::unique_ptr<Plant> make_plant(const ArmModel& model, const IntegratorSettings& settings, double t0 = 0.0,
                                  const PlantState& x0 = PlantState{}, const PlantOptions& options = PlantOptions{});

/// The RRR arm with parameters `params` (validated here; the message names
/// the field).
std::unique_ptr<Plant> make_plant(const RrrParameters& params, const IntegratorSettings& settings,
                                  double t0 = 0.0, const PlantState& x0 = PlantState{});

/// Text for a plant failure flag ("CV_TOO_MUCH_WORK", ...). Allocates: call it
/// off the real-time path.
std::string plant_flag_name(IntegratorMethod method, int flag);

}  // namespace rrr
