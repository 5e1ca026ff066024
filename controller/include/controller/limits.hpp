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

struct JointLimits {
  Vector3 tau_max = Vector3(20.0, 10.0, 2.0);     ///< |tau_i| <= tau_max_i, N m
  Vector3 q_min = Vector3::Constant(-2 * M_PI);   ///< rad
  Vector3 q_max = Vector3::Constant(2 * M_PI);    ///< rad
  Vector3 qd_max = Vector3::Constant(20.0);       ///< |qd_i| <= qd_max_i, rad/s
};

/// Checks tau_max > 0, q_min < q_max, qd_max > 0, all finite. Names the field.
std::optional<std::string> validate(const JointLimits& l);

/// Clamps each joint torque to [-tau_max, tau_max]; counts saturated joints.
struct TorqueSaturation {
  Vector3 applied = Vector3::Zero();  ///< N m
  int saturated_joints = 0;           ///< joints clamped in this call
};

inline TorqueSaturation saturate(const Vector3& tau, const JointLimits& limits) noexcept {
  TorqueSaturation out;
  for (int i = 0; i < 3; ++i) {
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
  for (int i = 0; i < 3; ++i) {
    if (x.q[i] < limits.q_min[i]) return {LimitViolation::kPositionLow, i};
    if (x.q[i] > limits.q_max[i]) return {LimitViolation::kPositionHigh, i};
    if (std::abs(x.qd[i]) > limits.qd_max[i]) return {LimitViolation::kVelocity, i};
  }
  return {};
}

}  // namespace rrr
