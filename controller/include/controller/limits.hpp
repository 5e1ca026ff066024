#pragma once
/// \file limits.hpp
/// Joint limits: torque saturation (counted), and position / velocity
/// envelopes whose violation is a fault. Real-time safe.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "core/plant.hpp"

namespace rrr {

/// One entry per joint; the defaults are the RRR arm's (3 joints).
struct JointLimits {
  JointVector tau_max = Vector3(20.0, 10.0, 2.0);            ///< |tau_i| <= tau_max_i, N m
  JointVector q_min = JointVector::Constant(3, -2 * M_PI);   ///< rad
  JointVector q_max = JointVector::Constant(3, 2 * M_PI);    ///< rad
  JointVector qd_max = JointVector::Constant(3, 20.0);       ///< |qd_i| <= qd_max_i, rad/s
};

/// Checks tau_max > 0 and qd_max > 0 finite, q_min < q_max (either may be
/// infinite: a continuous joint has no position limit), and that every
/// vector has the same number of joints. Names the field.
std::optional<std::string> validate(const JointLimits& l);

/// Clamps each joint torque to [-tau_max, tau_max]; counts saturated joints.
struct TorqueSaturation {
  JointVector applied;                ///< N m
  int saturated_joints = 0;           ///< joints clamped in this call
};

inline TorqueSaturation saturate(const JointVector& tau, const JointLimits& limits) noexcept {
  TorqueSaturation out;
  out.applied.resize(tau.size());
  for (int i = 0; i < tau.size(); ++i) {
    const double m = limits.tau_max[i];
    out.applied[i] = tau[i] > m ? m : (tau[i] < -m ? -m : tau[i]);
    if (out.applied[i] != tau[i]) ++out.saturated_joints;
  }
  return out;
}

enum class LimitViolation { kNone, kPositionLow, kPositionHigh, kVelocity };

struct LimitCheck {
  LimitViolation violation = LimitViolation::kNone;
  int joint = -1;  ///< 0-based joint index of the first violation
};

/// The first joint outside its position or velocity envelope, if any.
inline LimitCheck check_limits(const PlantState& x, const JointLimits& limits) noexcept {
  for (int i = 0; i < x.q.size(); ++i) {
    if (x.q[i] < limits.q_min[i]) return {LimitViolation::kPositionLow, i};
    if (x.q[i] > limits.q_max[i]) return {LimitViolation::kPositionHigh, i};
    if (std::abs(x.qd[i]) > limits.qd_max[i]) return {LimitViolation::kVelocity, i};
  }
  return {};
}

}  // namespace rrr
