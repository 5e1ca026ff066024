#pragma once
/// \file controller.hpp
/// The control-law interface shared by every law (computed torque, PD +
/// gravity, sliding mode, adaptive). compute() is real-time safe: no
/// allocation, no exceptions, no I/O. It is called once per tick, in tick
/// order, and is not const: a law that carries state from tick to tick (the
/// adaptive law's parameter estimate) owns it and advances it there.
///
/// Units: q rad, qd rad/s, qdd rad/s^2, tau N m.

#include <Eigen/Core>

#include "core/plant.hpp"

namespace rrr {

/// A point of the desired motion (n entries each).
struct DesiredState {
  JointVector q;    ///< q_d, rad
  JointVector qd;   ///< qd_d, rad/s
  JointVector qdd;  ///< qdd_d, rad/s^2
};

/// Per-joint PD gains of the error dynamics e'' + Kd e' + Kp e = 0.
struct JointGains {
  JointVector kp = JointVector::Constant(3, 100.0);  ///< 1/s^2 for computed torque (default: 3 joints)
  JointVector kd = JointVector::Constant(3, 20.0);   ///< 1/s for computed torque

  /// The same gains on every one of n joints.
  static JointGains uniform(int n, double kp, double kd) noexcept {
    JointGains g;
    g.kp = JointVector::Constant(n, kp);
    g.kd = JointVector::Constant(n, kd);
    return g;
  }
  /// Kp = wn^2, Kd = 2 zeta wn per joint (wn rad/s, zeta dimensionless).
  static JointGains from_natural_frequency(const JointVector& wn, const JointVector& zeta) noexcept {
    JointGains g;
    g.kp = wn.cwiseProduct(wn);
    g.kd = 2.0 * zeta.cwiseProduct(wn);
    return g;
  }
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The commanded joint torque (N m), before saturation, for this tick.
  virtual JointVector compute(const DesiredState& desired, const PlantState& measured) noexcept = 0;
  virtual const char* name() const noexcept = 0;
};

}  // namespace rrr
