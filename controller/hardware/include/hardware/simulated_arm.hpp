#pragma once
/// \file simulated_arm.hpp
/// The in-process arm: the plant (core/plant.hpp: the arm model with its
/// friction and flexible joints, integrated by RK4 or CVODE) read through the
/// joint sensors (quantized, noisy, estimated rates). The loop's default
/// arm; rrr_robot runs the same plant and sensors behind the wire.
///
/// read(k): x_true = plant state at t_k; x_meas = sensors(x_true).
/// write(tau, t_next): the plant integrates [t_k, t_next) under tau held.
/// Allocation-free after construction. Units: s, rad, rad/s, N m.

#include <memory>

#include "core/joint_sensors.hpp"
#include "hardware/arm_interface.hpp"

namespace rrr::hardware {

class SimulatedArm final : public ArmInterface {
 public:
  /// `plant` (owned) with `sensing` for its n joints sampled every
  /// `period_s`. `nan_state_tick` >= 0 is a fault injection for tests: the
  /// true q_1 becomes NaN at that tick (faults.nan_state_tick).
  SimulatedArm(std::unique_ptr<Plant> plant, const SensorSettings& sensing, double period_s,
               std::int64_t nan_state_tick = -1);

  /// Never waits: always kOk (a non-finite state is the loop's check).
  ArmReading read(std::int64_t k, const std::atomic<bool>& stop) noexcept override;
  StepResult write(const JointVector& tau, double t_next) noexcept override;
  const PlantState& state() const noexcept override { return plant_->state(); }
  int friction_mode(int joint) const noexcept override { return plant_->friction_mode(joint); }

 private:
  std::unique_ptr<Plant> plant_;
  JointSensors sensors_;
  bool ideal_sensors_;  // the sensors read the true state exactly: no copy
  std::int64_t nan_state_tick_;
  bool nan_injected_ = false;
  PlantState truth_, measured_;  // members: assigned, not built, per tick
};

}  // namespace rrr::hardware
