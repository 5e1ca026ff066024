#pragma once
/// \file tick_sample.hpp
/// One tick of the loop as it is handed to telemetry: fixed size, trivially
/// copyable, filled in place in the ring's slot by the real-time thread.
///
/// The loop's thread writes what it has (states, torques, timing) and what
/// the plant's right-hand side depends on (the friction modes); the derived
/// quantities (qdd, the tool pose) are computed from those off that thread,
/// by TickDerivation::fill, the one function the publisher and the trace use.

#include <cstdint>
#include <memory>
#include <optional>

#include "core/joint_friction.hpp"
#include "core/joint_vector.hpp"
#include "core/plant.hpp"

namespace rrr {

struct TickSample {
  std::int64_t tick = 0;
  double t = 0.0;                     ///< sample time t_k, s
  std::int64_t utime = 0;             ///< wall clock at the tick, us since the epoch
  std::int32_t joints = 0;            ///< n: the first n entries of each joint array are used
  // Joint arrays, entry i for joint i + 1:
  double q[kMaxJoints], qd[kMaxJoints];          ///< measured at t_k: what the controller saw (rad, rad/s)
  double q_true[kMaxJoints], qd_true[kMaxJoints];  ///< the plant's true state at t_k (rad, rad/s)
  /// Derived (TickDerivation::fill; not written by the loop): the plant's link
  /// accelerations at x(t_k) under tau over [t_k, t_k+1) with the friction
  /// modes in effect at t_k, rad/s^2.
  double qdd[kMaxJoints];
  /// Stick-slip modes (+1 / -1 slipping, 0 stuck) the plant held just before
  /// this tick's step (the previous tick's end); the step's start updates
  /// them under tau (PlantAccelerations::at_tick_start). 0 without stick-slip.
  std::int8_t friction_modes[kMaxJoints];
  std::int32_t motors = 0;                       ///< n for flexible joints, else 0
  double theta[kMaxJoints], thetad[kMaxJoints];  ///< true motor angles and rates (flexible), rad, rad/s
  double q_d[kMaxJoints], qd_d[kMaxJoints], qdd_d[kMaxJoints];  ///< desired at t_k (rad, rad/s, rad/s^2)
  double tau_cmd[kMaxJoints], tau[kMaxJoints];  ///< commanded (before saturation) and applied torque, N m
  double error[kMaxJoints];           ///< tracking error q_d - q_true, rad
  /// The law's sliding variable at t_k, s = (qd - qd_d) + Lambda (q - q_d)
  /// at the measured state, rad/s (sliding_mode and adaptive; sliding_joints
  /// = n, else 0 and the array unused).
  std::int32_t sliding_joints = 0;
  double sliding[kMaxJoints];
  /// The momentum observer's r at t_k (controller.observer), N m: its
  /// estimate of the torque the controller's model does not explain, with
  /// the sign of tau. observer_joints = n with an observer, else 0 (and r 0).
  std::int32_t observer_joints = 0;
  double disturbance[kMaxJoints];
  /// Derived (TickDerivation::fill, with an observer): the torque r
  /// estimates, from the plant's truth: tau_ext = M^ qdd + C^ qd + g^ + F^
  /// + f^ - tau at q_true, qd_true and the plant's qdd, N m, with the
  /// controller's model (and friction feed-forward model f^).
  double disturbance_true[kMaxJoints];
  double tip_position[3];             ///< derived (TickDerivation::fill): tool frame origin in {0} at t_k, m
  double tip_orientation[4];          ///< derived: tool frame orientation in {0}, unit quaternion (w, x, y, z)
  double wake_latency_ns = 0.0;       ///< wake time minus deadline, ns (0 offline)
  double compute_ns = 0.0;            ///< controller + plant + checks, ns
  std::int64_t overruns = 0;          ///< total so far
  std::int64_t dropped = 0;           ///< telemetry samples dropped so far
  std::int32_t steps = 0, rhs_evals = 0;  ///< integrator cost of this tick
  bool safe_stop = false;             ///< the loop's last sample: zero torque after a stop
};

/// What a viewer draws of one sample (arm_state_t's frame fields), m, in {0}:
/// the arm's frame origins (ArmModel::frame_origins) at q_true and at the
/// measured q, and the tool's origin at q_d. count 0: nothing to draw (a
/// non-finite state; for `measured`, also q equal to q_true).
struct TickFrames {
  FrameOrigins at_true;
  FrameOrigins measured;
  double tip_position_des[3] = {0.0, 0.0, 0.0};  ///< tool origin at q_d, m (NaN if q_d is not finite)
};

/// Computes a sample's derived telemetry from its true state, applied torque
/// and friction modes, with its own copy of the plant's model and options
/// (never the loop's). Start-up builds it (allocates); fill() does not
/// allocate. One per consumer thread.
class TickDerivation {
 public:
  /// `plant_model`: the simulated arm (LoopConfig::plant_model()); `options`:
  /// the plant's (LoopConfig::plant_options).
  TickDerivation(const ArmModel& plant_model, const PlantOptions& options);
  /// The observer's model (the controller's, and its friction feed-forward
  /// model f^ or null), copied: with it, fill() also gives a sample with an
  /// observer its disturbance_true. Start-up only (allocates).
  void set_observer_model(const ArmModel& controller_model, const JointFriction* friction);
  /// Fills s.qdd, s.tip_position and s.tip_orientation, and with an observer
  /// model and s.observer_joints > 0 s.disturbance_true. A non-finite state
  /// gets NaN qdd (and NaN disturbance_true) and the base frame as its tip pose.
  void fill(TickSample& s) noexcept;
  /// The drawing's points of a sample (TickFrames), from its q_true, q and
  /// q_d with this derivation's own model copy; kept out of TickSample so
  /// that the loop's slot stays as small as it is. Does not allocate.
  void frames(const TickSample& s, TickFrames& out) noexcept;

 private:
  PlantAccelerations acc_;
  std::unique_ptr<ArmModel> observer_model_;       // null: no disturbance_true
  std::optional<JointFriction> observer_friction_;  // f^, when the observer's model has one
};

}  // namespace rrr
