#pragma once
/// \file sliding_surface.hpp
/// The sliding surface of the sliding-mode and adaptive laws (Slotine and
/// Li, Applied Nonlinear Control, 1991, ch. 7 and 9), per joint:
///
///   e   = q - q_d
///   s   = e' + Lambda e         sliding variable, rad/s
///   v_r = qd_d - Lambda e       reference velocity, rad/s   (qd - v_r = s)
///   a_r = qdd_d - Lambda e'     reference acceleration, rad/s^2
///
/// Lambda, 1/s, > 0 per joint. One place for the formula: the laws use it
/// and the loop's telemetry publishes the same s.

#include "controller/controller.hpp"

namespace rrr {

struct SlidingSurface {
  JointVector s;    ///< rad/s
  JointVector v_r;  ///< rad/s
  JointVector a_r;  ///< rad/s^2

  /// At the desired point d and the (measured) state x. Real-time safe.
  static SlidingSurface at(const JointVector& lambda, const DesiredState& d, const PlantState& x) noexcept {
    const JointVector e = x.q - d.q;
    const JointVector ed = x.qd - d.qd;
    return {ed + lambda.cwiseProduct(e), d.qd - lambda.cwiseProduct(e), d.qdd - lambda.cwiseProduct(ed)};
  }
};

}  // namespace rrr
