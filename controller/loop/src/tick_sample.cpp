#include "loop/tick_sample.hpp"

namespace rrr {
namespace {

using Map = Eigen::Map<const JointVector>;

}  // namespace

TickDerivation::TickDerivation(const ArmModel& plant_model, const PlantOptions& options)
    : acc_(plant_model, options) {}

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
  const TipPose tip = finite ? acc_.model().tip_pose(x.q) : TipPose{};
  for (int i = 0; i < 3; ++i) s.tip_position[i] = tip.position[i];
  s.tip_orientation[0] = tip.orientation.w();
  s.tip_orientation[1] = tip.orientation.x();
  s.tip_orientation[2] = tip.orientation.y();
  s.tip_orientation[3] = tip.orientation.z();
}

}  // namespace rrr
