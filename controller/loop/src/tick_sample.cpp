#include "loop/tick_sample.hpp"

#include <limits>

namespace rrr {
namespace {

using Map = Eigen::Map<const JointVector>;

}  // namespace

TickDerivation::TickDerivation(const ArmModel& plant_model, const PlantOptions& options)
    : acc_(plant_model, options) {}

void TickDerivation::set_observer_model(const ArmModel& controller_model, const JointFriction* friction) {
  observer_model_ = controller_model.clone();
  if (friction) observer_friction_ = *friction;
}

void TickDerivation::fill(TickSample& s) noexcept {
  const int n = s.joints;
  PlantState x(Map(s.q_true, n), Map(s.qd_true, n));
  if (s.motors == n) {
    x.theta = Map(s.theta, n);
    x.thetad = Map(s.thetad, n);
  }
  const bool finite = x.q.allFinite() && x.qd.allFinite();
  const JointVector qdd = acc_.at_tick_start(x, Map(s.tau, n), s.friction_modes);
  for (int i = 0; i < n; ++i) s.qdd[i] = qdd[i];
  if (observer_model_ && s.observer_joints == n) {
    // tau_ext = M^ qdd + C^ qd + g^ + F^ (+ f^) - tau: what the observer's
    // model lacks to explain the plant's true motion under the applied tau.
    JointVector ext = finite ? observer_model_->inverse_dynamics(x.q, x.qd, qdd)
                             : JointVector::Constant(n, std::numeric_limits<double>::quiet_NaN());
    for (int i = 0; i < n; ++i) {
      if (observer_friction_) ext[i] += observer_friction_->smooth_torque(i, x.qd[i]);
      s.disturbance_true[i] = ext[i] - s.tau[i];
    }
  }
  const TipPose tip = finite ? acc_.model().tip_pose(x.q) : TipPose{};
  for (int i = 0; i < 3; ++i) s.tip_position[i] = tip.position[i];
  s.tip_orientation[0] = tip.orientation.w();
  s.tip_orientation[1] = tip.orientation.x();
  s.tip_orientation[2] = tip.orientation.y();
  s.tip_orientation[3] = tip.orientation.z();
}

}  // namespace rrr

namespace rrr {

void TickDerivation::frames(const TickSample& s, TickFrames& out) noexcept {
  const int n = s.joints;
  const ArmModel& model = acc_.model();
  const Map q_true(s.q_true, n), q(s.q, n), q_d(s.q_d, n);
  out.at_true = q_true.allFinite() ? model.frame_origins(JointVector(q_true)) : FrameOrigins{};
  bool same = true;
  for (int i = 0; i < n; ++i) same = same && s.q[i] == s.q_true[i];
  out.measured = !same && q.allFinite() ? model.frame_origins(JointVector(q)) : FrameOrigins{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d tip = q_d.allFinite() ? model.tip_pose(JointVector(q_d)).position : Eigen::Vector3d::Constant(nan);
  for (int i = 0; i < 3; ++i) out.tip_position_des[i] = tip[i];
}

}  // namespace rrr
