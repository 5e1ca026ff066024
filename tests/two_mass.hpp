#pragma once
// The closed-form answer for one elastic joint (Spong's model, n = 1, no
// gravity): link inertia J, motor inertia B, spring K, damper D (under-
// damped), constant torque tau on the motor, from rest with theta = q = 0.
//
// The centre of inertia x_c = (J q + B theta) / (J + B) accelerates as
// tau / (J + B); the stretch r = theta - q obeys mu r'' + D r' + K r =
// mu tau / B with mu = J B / (J + B): a damped oscillator from r = r' = 0,
//   r(t) = r_ss (1 - e^(-zeta wn t) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t)),
//   r_ss = mu tau / (B K), wn = sqrt(K / mu), zeta = D / (2 sqrt(K mu)).
// Then q = x_c - B r / (J + B) and theta = x_c + J r / (J + B).
#include <cmath>

namespace rrr::test {

struct TwoMassState {
  double q = 0, theta = 0;  ///< rad
};

inline TwoMassState two_mass_response(double J, double B, double K, double D, double tau, double t) {
  const double mu = J * B / (J + B), wn = std::sqrt(K / mu), zeta = D / (2 * std::sqrt(K * mu));
  const double wd = wn * std::sqrt(1 - zeta * zeta), r_ss = mu * tau / (B * K);
  const double r =
      r_ss * (1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  const double xc = 0.5 * tau / (J + B) * t * t;
  return {xc - B / (J + B) * r, xc + J / (J + B) * r};
}

}  // namespace rrr::test
