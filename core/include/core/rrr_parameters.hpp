#pragma once
/// \file rrr_parameters.hpp
/// Physical parameters of the seed's RRR arm (see rrr_dynamics.hpp for the
/// geometry). Every quantity in SI units.

#include <optional>
#include <string>

namespace rrr {

struct RrrParameters {
  double m1 = 1.0;    ///< mass of link 1, the fixed pedestal, kg (no role in the dynamics)
  double m2 = 0.8;    ///< mass of link 2 (upper arm, driven by q1), kg
  double m3 = 0.5;    ///< mass of link 3 (forearm, driven by q2), kg
  double L1 = 0.3;    ///< height of the pedestal, m (no role in the dynamics)
  double L2 = 0.4;    ///< length of link 2, m (centre of mass at L2/2)
  double L3 = 0.35;   ///< length of link 3, m (centre of mass at L3/2)
  double I1 = 0.02;   ///< inertia about the centre of mass of link 2, turned by q1, kg m^2
  double I2 = 0.015;  ///< inertia about the centre of mass of link 3, turned by q2, kg m^2
  double I3 = 0.005;  ///< inertia of the tool roll about the forearm axis, turned by q3, kg m^2
  double g = 9.81;    ///< gravitational acceleration, m/s^2 (along -y of frame {0})
  double b1 = 0.0;    ///< viscous friction of joint 1, N m s/rad
  double b2 = 0.0;    ///< viscous friction of joint 2, N m s/rad
  double b3 = 0.0;    ///< viscous friction of joint 3, N m s/rad
};

/// Checks that masses, lengths and inertias are finite and > 0, g is finite
/// and >= 0, and friction coefficients are finite and >= 0.
/// Returns the first violation as a message naming the field, e.g.
/// "m2 must be finite and > 0 (got -1)", or nothing when valid.
std::optional<std::string> validate(const RrrParameters& p);

}  // namespace rrr
