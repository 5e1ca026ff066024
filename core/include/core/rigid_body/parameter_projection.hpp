#pragma once
/// \file parameter_projection.hpp
/// Projection of a chain's inertial parameters (regressor.hpp's theta) onto
/// the physically consistent set, for adaptive laws and estimators that
/// must keep an estimate physical (Wensing, Kim and Slotine, "Linear matrix
/// inequalities for physically consistent inertial parameter
/// identification", IEEE RA-L 3(1), 2018).
///
/// Link k's 10 parameters pi = (m, h = m r, I_O) are those of a rigid body
/// with a non-negative mass density iff its pseudo-inertia
///   J(pi) = [ Sigma  h ]   Sigma = 1/2 tr(I_O) 1 - I_O  (= integral of p p^T dm), kg m^2
///           [ h^T    m ]
/// is positive semidefinite (their Theorem 1). That gives m >= 0, the
/// triangle inequalities of the principal moments, and m = 0 => h = 0, I_O
/// = 0. The chain's M(q) = sum_k J_k^T I_k J_k + diag(G^2 Jm) is then
/// positive semidefinite at every q, and positive definite once every J
/// is (each joint j's axis is in link j's body Jacobian, so the stacked
/// Jacobian has full column rank).
///
/// The projection: where J has an eigenvalue below `floor`, J <- V
/// max(Lambda, floor) V^T (the nearest matrix in the Frobenius norm with
/// eigenvalues >= floor), and pi is read back: m = J_44, h = J_{1:3,4},
/// I_O = tr(Sigma) 1 - Sigma (from tr Sigma = 1/2 tr I_O). Motor inertias
/// G^2 Jm and viscous coefficients B are clamped at 0.
///
/// The inside test is a Cholesky factorisation of J - floor/2 1 (4 x 4, no
/// allocation); the eigen-decomposition runs only for a link that fails it.

#include <Eigen/Cholesky>
#include <algorithm>

#include "core/rigid_body/regressor.hpp"

namespace rrr {

using PseudoInertia = Eigen::Matrix4d;

/// J(pi) of one link's 10 parameters, in regressor.hpp's order
/// (m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz).
inline PseudoInertia pseudo_inertia(const double* pi) noexcept {
  Matrix3 IO;
  IO << pi[4], pi[5], pi[7],  //
      pi[5], pi[6], pi[8],    //
      pi[7], pi[8], pi[9];
  PseudoInertia J;
  J.topLeftCorner<3, 3>() = 0.5 * IO.trace() * Matrix3::Identity() - IO;
  J.topRightCorner<3, 1>() << pi[1], pi[2], pi[3];
  J.bottomLeftCorner<1, 3>() = J.topRightCorner<3, 1>().transpose();
  J(3, 3) = pi[0];
  return J;
}

/// Moves one link's parameters `pi` (10 entries) onto J(pi) >= floor 1
/// (floor in J's units, >= 0). With `margin` > 0 a link that is outside
/// goes further in, to eigenvalues >= max(floor, margin lambda_max(J)): an
/// interior point, for a starting estimate that must not sit on the
/// boundary. Returns true where pi changed. A non-finite pi is left as it is
/// (not a projection: the torque it gives is the fault).
bool project_link_parameters(double* pi, double floor, double margin = 0.0) noexcept;

/// The eigenvalue floor of J that the chain models use, kg m^2 (and kg m,
/// kg: J mixes them): small against any link a robot has (a 1 g, 1 mm
/// body is 1e-9 kg m^2), so only an unphysical estimate is moved.
inline constexpr double kPseudoInertiaFloor = 1e-12;

/// Projects `theta` (12N entries, regressor.hpp's layout) in place: every
/// link onto J >= floor 1 (with `margin`, to the interior point above),
/// every G^2 Jm and B onto >= 0. Returns the number of constraints it
/// enforced (links moved + entries clamped); 0 = unchanged. NaN entries are
/// left alone (see project_link_parameters).
template <int N, typename Vec>
int project_chain_parameters(Vec& theta, double margin = 0.0, double floor = kPseudoInertiaFloor) noexcept {
  int active = 0;
  for (int k = 0; k < N; ++k) active += project_link_parameters(theta.data() + 10 * k, floor, margin) ? 1 : 0;
  for (int j = 10 * N; j < 12 * N; ++j) {
    if (theta[j] < 0.0) {
      theta[j] = 0.0;
      ++active;
    }
  }
  return active;
}

}  // namespace rrr
