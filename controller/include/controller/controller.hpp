#pragma once
/// \file controller.hpp
/// The control-law interface shared by computed torque and PD + gravity.
/// compute() is real-time safe: no allocation, no exceptions, no I/O.
///
/// Units: q rad, qd rad/s, qdd rad/s^2, tau N m.

#include <Eigen/Core>

#include "core/plant.hpp"

namespace rrr {

/// A point of the desired motion.
struct DesiredState {
  Vector3 q = Vector3::Zero();    ///< q_d, rad
  Vector3 qd = Vector3::Zero();   ///< qd_d, rad/s
  Vector3 qdd = Vector3::Zero();  ///< qdd_d, rad/s^2
};

/// Per-joint PD gains of the error dynamics e'' + Kd e' + Kp e = 0.
struct JointGains {
  Vector3 kp = Vector3::Constant(100.0);  ///< 1/s^2 for computed torque
  Vector3 kd = Vector3::Constant(20.0);   ///< 1/s for computed torque

  /// Kp = wn^2, Kd = 2 zeta wn per joint (wn rad/s, zeta dimensionless).
  static JointGains from_natural_frequency(const Vector3& wn, const Vector3& zeta) noexcept {
    JointGains g;
    g.kp = wn.cwiseProduct(wn);
    g.kd = 2.0 * zeta.cwiseProduct(wn);
    return g;
  }
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The commanded joint torque (N m), before saturation.
  virtual Vector3 compute(const DesiredState& desired, const PlantState& measured) const noexcept = 0;
  virtual const char* name() const noexcept = 0;
};

}  // namespace rrr
