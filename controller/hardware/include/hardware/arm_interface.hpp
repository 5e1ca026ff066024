#pragma once
/// \file arm_interface.hpp
/// The one boundary between the control loop and the arm it drives
/// (ros2_control's hardware_interface read() / write(), libfranka's
/// robot state and torque command). Each tick k the loop
///   1. `read(k)`: the state x(t_k) the controller sees (and, for an arm that
///      knows it, the true state, for the tracking error and telemetry);
///   2. computes tau;
///   3. `write(tau, t_{k+1})`: tau (N m) is applied over [t_k, t_{k+1}) as a
///      zero-order hold.
/// The controller never sees which arm it has: the simulated arm
/// (SimulatedArm, the plant integrated in-process) and an arm over LCM
/// (lcm_bridge's LcmArm, a robot process speaking robot_state_t /
/// robot_command_t) are interchangeable.
///
/// Both calls are real-time safe: no allocation, no exceptions. A remote
/// arm's read() may wait for the robot's state: it then paces the loop
/// (`paces_loop()`), and the loop does not sleep to its own deadlines.
/// Units: s, rad, rad/s, N m.

#include <atomic>
#include <cstdint>
#include <string>

#include "core/plant.hpp"

namespace rrr::hardware {

/// What read() gives for tick k.
struct ArmReading {
  enum Status : std::int8_t {
    kOk = 0,      ///< a state for tick k
    kLost = 1,    ///< no state within the arm's timeout (a remote arm: the robot is gone)
    kStopped = 2, ///< the caller's stop flag was raised while waiting
    kRobotStopped = 3,  ///< the robot stopped itself (braking or fault: it says why)
  };
  Status status = kOk;
  /// The tick of the state: k for an arm the loop paces; for an arm that
  /// paces the loop, its state's seq counted from the loop's first tick
  /// (it jumps over states never received or never answered).
  std::int64_t tick = 0;
  /// The true state where the arm knows it (a simulated arm); a remote arm's
  /// true state is its measurement. Valid until the next read().
  const PlantState* truth = nullptr;
  /// What the sensors give: the controller's input. Valid until the next read().
  const PlantState* measured = nullptr;
};

class ArmInterface {
 public:
  virtual ~ArmInterface() = default;
  /// The state at t_k = k T. `stop` ends a wait early (kStopped).
  virtual ArmReading read(std::int64_t k, const std::atomic<bool>& stop) noexcept = 0;
  /// Applies tau (N m, one per joint, within the limits: the loop saturates)
  /// over [t_k, t_next), t_next in s. A simulated arm integrates; a remote arm
  /// sends the command (its StepResult has no integrator statistics).
  virtual StepResult write(const JointVector& tau, double t_next) noexcept = 0;
  /// The (true) state after the last write: the simulated arm's integrated
  /// state; a remote arm's last received state.
  virtual const PlantState& state() const noexcept = 0;
  /// Stick-slip friction mode of a joint (Plant::friction_mode); 0 where the
  /// arm does not model it.
  virtual int friction_mode(int /*joint*/) const noexcept { return 0; }
  /// Why read() returned kLost or kRobotStopped, for the run's fault text.
  /// After the run (allocates).
  virtual std::string stop_text() const { return {}; }
  /// True if read() waits for the arm's own clock: the loop then does not
  /// sleep to its deadlines (event-driven, libfranka's callback).
  virtual bool paces_loop() const noexcept { return false; }
};

}  // namespace rrr::hardware
