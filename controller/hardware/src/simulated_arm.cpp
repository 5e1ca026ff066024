#include "hardware/simulated_arm.hpp"

#include <limits>

namespace rrr::hardware {
namespace {

// dst = src, without memcpy (copy_joints; the loop's tick measured the
// memcpy calls at 7 % of the RRR's).
void assign(JointVector& dst, const JointVector& src) noexcept {
  dst.resize(src.size());
  copy_joints(dst.data(), src.data(), static_cast<int>(src.size()));
}

}  // namespace

SimulatedArm::SimulatedArm(std::unique_ptr<Plant> plant, const SensorSettings& sensing, double period_s,
                           std::int64_t nan_state_tick)
    : plant_(std::move(plant)),
      sensors_(sensing, plant_->model().dof(), period_s),
      ideal_sensors_(sensing.ideal()),
      nan_state_tick_(nan_state_tick),
      truth_(plant_->state()),
      measured_(plant_->state()) {}

ArmReading SimulatedArm::read(std::int64_t k, const std::atomic<bool>& /*stop*/) noexcept {
  const PlantState& x = plant_->state();
  assign(truth_.q, x.q);
  assign(truth_.qd, x.qd);
  assign(truth_.theta, x.theta);
  assign(truth_.thetad, x.thetad);
  if (k == nan_state_tick_ && !nan_injected_) {  // once: the safe stop may read tick k again
    truth_.q[0] = std::numeric_limits<double>::quiet_NaN();
    plant_->set_state(truth_);
    nan_injected_ = true;
  }
  // The controller sees the sensors' reading, never the true state.
  if (!ideal_sensors_) measured_ = sensors_.measure(truth_);
  return ArmReading{ArmReading::kOk, k, &truth_, ideal_sensors_ ? &truth_ : &measured_};
}

StepResult SimulatedArm::write(const JointVector& tau, double t_next) noexcept {
  return plant_->step_to(tau, t_next);
}

}  // namespace rrr::hardware
