#pragma once
/// \file joint_friction.hpp
/// Joint friction of the plant, on top of the arm model's own F(qd):
///
///   f(v) = b v + f_c(v)        b viscous (N m s/rad), f_c Coulomb (N m)
///
/// where v is the velocity of the coordinate the friction acts on: the joint
/// rate qd for a rigid arm, the motor rate thetad (reflected to the joint)
/// for flexible joints. Three models:
///
///   - kNone:      f = 0 (the ideal plant).
///   - kSmooth:    f_c(v) = c(v) tanh(v / v_eps), c(v) = c+ for v >= 0 and
///                 c- below. Continuous, so any integrator can step over it;
///                 below |v| ~ v_eps it is a steep viscous law, so the plant
///                 creeps under a torque that should hold it, and a small
///                 v_eps makes the plant stiff.
///   - kStickSlip: f_c(v) = c+ sign(v) while slipping; at v = 0 the joint
///                 sticks while the torque needed to hold it stays within
///                 its breakaway level s c (s = static_ratio >= 1), and
///                 breaks away, in the direction of that torque, when it
///                 exceeds it. CVODE's root finding locates both events
///                 inside a tick (cvode_plant.cpp); fixed-step RK4 only sees
///                 them at its step boundaries.
///
/// Coulomb levels are magnitudes, one per direction of the joint's motion
/// (for the Robotics Toolbox's motor-side Tc = [Tc+, Tc-]: puma560_friction).

#include <optional>
#include <string>

#include "core/joint_vector.hpp"

namespace rrr {

enum class FrictionModel { kNone, kSmooth, kStickSlip };

/// Parses "none", "smooth", "stick_slip".
std::optional<FrictionModel> parse_friction_model(const std::string& name);
const char* friction_model_name(FrictionModel m) noexcept;

struct JointFriction {
  FrictionModel model = FrictionModel::kNone;
  JointVector viscous;           ///< b, N m s/rad per joint (empty: zeros)
  JointVector coulomb_positive;  ///< c+, N m, magnitude while v > 0 (empty: zeros)
  JointVector coulomb_negative;  ///< c-, N m, magnitude while v < 0 (empty: zeros)
  double static_ratio = 1.0;     ///< breakaway level / Coulomb level, >= 1 (stick-slip)
  double smooth_velocity = 1e-3; ///< v_eps of the smooth model, rad/s

  bool active() const noexcept { return model != FrictionModel::kNone; }

  /// The same friction, n joints, every vector filled (zeros where empty).
  JointFriction resized(int n) const;

  /// Coulomb level in direction `direction` (+1 or -1) of joint i, N m (>= 0).
  double coulomb(int i, int direction) const noexcept {
    return direction > 0 ? coulomb_positive[i] : coulomb_negative[i];
  }
  /// Breakaway level in direction `direction` of joint i, N m (>= 0).
  double breakaway(int i, int direction) const noexcept { return static_ratio * coulomb(i, direction); }

  /// Smooth model: f_i(v), N m.
  double smooth_torque(int i, double v) const noexcept;
  /// Smooth model: df_i/dv, N m s/rad.
  double smooth_slope(int i, double v) const noexcept;
  /// Stick-slip model while slipping in `direction` (+1 / -1): b v + direction c, N m.
  double sliding_torque(int i, double v, int direction) const noexcept {
    return viscous[i] * v + direction * coulomb(i, direction);
  }
};

/// Checks n entries per vector (or empty), values finite and >= 0,
/// static_ratio in [1, 100], smooth_velocity in (0, 10] rad/s. The message
/// names the field.
std::optional<std::string> validate(const JointFriction& f, int n);

/// The PUMA 560's joint friction: Corke and Armstrong-Helouvry, "A search for
/// consensus among model parameters reported for the PUMA 560 robot", ICRA
/// 1994, as tabulated (motor-referenced) in the Robotics Toolbox's standard-DH
/// Puma560 (B, Tc = [Tc+, Tc-], G). Reflected to the joint through the gear
/// ratio: b = G^2 B; the motor turns at G qd, so c+ = |G| Tc+ and c- = |G| |Tc-|
/// where G > 0, and the pair is swapped where G < 0 (joints 1 and 3: the
/// joint's positive direction is the motor's negative one). Joint values, rounded:
///
///   joint |  b (N m s/rad) | c+ (N m) | c- (N m)
///     1   |   5.80         |  27.2    |  24.7
///     2   |   9.50         |  13.6    |   7.66
///     3   |   3.98         |   5.64   |   7.09
///     4   |   0.412        |   0.852  |   1.29
///     5   |   0.427        |   0.666  |   1.04
///     6   |   0.216        |   0.304  |   0.805
///
/// (The Toolbox indexes Tc by the motor's direction; here c+ applies while
/// the joint moves in its positive direction.) `model` selects smooth or stick-slip.
JointFriction puma560_friction(FrictionModel model = FrictionModel::kStickSlip);

}  // namespace rrr
