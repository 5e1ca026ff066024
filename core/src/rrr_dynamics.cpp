#include "core/rrr_dynamics.hpp"

#include <cmath>

namespace rrr {

Matrix3 mass_matrix(const RrrParameters& p, const Vector3& q) noexcept {
  const double c = 0.5 * p.L2 * p.L3 * p.m3 * std::cos(q[0] - q[1]);
  Matrix3 M;
  M << p.I1 + 0.25 * p.L2 * p.L2 * p.m2 + p.L2 * p.L2 * p.m3, c, 0,
       c, p.I2 + 0.25 * p.L3 * p.L3 * p.m3, 0,
       0, 0, p.I3;
  return M;
}

Vector3 velocity_terms(const RrrParameters& p, const Vector3& q, const Vector3& qd) noexcept {
  const double s = 0.5 * p.L2 * p.L3 * p.m3 * std::sin(q[0] - q[1]);
  return Vector3(s * qd[1] * qd[1], -s * qd[0] * qd[0], 0.0);
}

Matrix3 coriolis_matrix(const RrrParameters& p, const Vector3& q, const Vector3& qd) noexcept {
  const double s = 0.5 * p.L2 * p.L3 * p.m3 * std::sin(q[0] - q[1]);
  Matrix3 C;
  C << 0, s * qd[1], 0,
       -s * qd[0], 0, 0,
       0, 0, 0;
  return C;
}

Vector3 gravity_terms(const RrrParameters& p, const Vector3& q) noexcept {
  // Second row: 0.5 L3 g m3 cos q2 (the seed's matrix K omits g; erratum).
  return Vector3((0.5 * p.m2 + p.m3) * p.g * p.L2 * std::cos(q[0]),
                 0.5 * p.L3 * p.g * p.m3 * std::cos(q[1]), 0.0);
}

Vector3 friction_terms(const RrrParameters& p, const Vector3& qd) noexcept {
  return Vector3(p.b1 * qd[0], p.b2 * qd[1], p.b3 * qd[2]);
}

Vector3 forward_dynamics(const RrrParameters& p, const Vector3& q, const Vector3& qd,
                         const Vector3& tau) noexcept {
  const double delta = q[0] - q[1];
  const double k = 0.5 * p.L2 * p.L3 * p.m3;
  const double cd = std::cos(delta), sd = std::sin(delta);
  const double m11 = p.I1 + 0.25 * p.L2 * p.L2 * p.m2 + p.L2 * p.L2 * p.m3;
  const double m12 = k * cd;
  const double m22 = p.I2 + 0.25 * p.L3 * p.L3 * p.m3;
  // r = tau - V - K - F
  const double r1 = tau[0] - k * sd * qd[1] * qd[1] - (0.5 * p.m2 + p.m3) * p.g * p.L2 * std::cos(q[0]) -
                    p.b1 * qd[0];
  const double r2 = tau[1] + k * sd * qd[0] * qd[0] - 0.5 * p.L3 * p.g * p.m3 * std::cos(q[1]) - p.b2 * qd[1];
  const double r3 = tau[2] - p.b3 * qd[2];
  // [m11 m12; m12 m22] is positive definite: det = m11 m22 - m12^2 > 0.
  const double inv_det = 1.0 / (m11 * m22 - m12 * m12);
  return Vector3((m22 * r1 - m12 * r2) * inv_det, (m11 * r2 - m12 * r1) * inv_det, r3 / p.I3);
}

void forward_dynamics_derivatives(const RrrParameters& p, const Vector3& q, const Vector3& qd, const Vector3& tau,
                                  Matrix3& dqdd_dq, Matrix3& dqdd_dqd) noexcept {
  const double k = 0.5 * p.L2 * p.L3 * p.m3;
  const double cd = std::cos(q[0] - q[1]), sd = std::sin(q[0] - q[1]);
  const Vector3 qdd = forward_dynamics(p, q, qd, tau);
  // dM/dq1 = -k sd [0 1; 1 0], dM/dq2 = +k sd [0 1; 1 0] (upper 2x2 block).
  // dr/dq, with r1 = tau1 - k sd qd2^2 - (m2/2 + m3) g L2 cos q1 - b1 qd1,
  //             r2 = tau2 + k sd qd1^2 - (L3/2) g m3 cos q2 - b2 qd2.
  Matrix3 rhs_q = Matrix3::Zero();
  rhs_q(0, 0) = -k * cd * qd[1] * qd[1] + (0.5 * p.m2 + p.m3) * p.g * p.L2 * std::sin(q[0]);
  rhs_q(0, 1) = k * cd * qd[1] * qd[1];
  rhs_q(1, 0) = k * cd * qd[0] * qd[0];
  rhs_q(1, 1) = -k * cd * qd[0] * qd[0] + 0.5 * p.L3 * p.g * p.m3 * std::sin(q[1]);
  // - (dM/dq_j) qdd
  rhs_q(0, 0) -= -k * sd * qdd[1];
  rhs_q(1, 0) -= -k * sd * qdd[0];
  rhs_q(0, 1) -= k * sd * qdd[1];
  rhs_q(1, 1) -= k * sd * qdd[0];
  Matrix3 rhs_qd = Matrix3::Zero();
  rhs_qd(0, 0) = -p.b1;
  rhs_qd(0, 1) = -2.0 * k * sd * qd[1];
  rhs_qd(1, 0) = 2.0 * k * sd * qd[0];
  rhs_qd(1, 1) = -p.b2;
  rhs_qd(2, 2) = -p.b3;
  // Apply M^-1 column by column with the same block solve as forward_dynamics.
  const double m11 = p.I1 + 0.25 * p.L2 * p.L2 * p.m2 + p.L2 * p.L2 * p.m3;
  const double m12 = k * cd;
  const double m22 = p.I2 + 0.25 * p.L3 * p.L3 * p.m3;
  const double inv_det = 1.0 / (m11 * m22 - m12 * m12);
  auto solve = [&](const Matrix3& B, Matrix3& X) {
    for (int j = 0; j < 3; ++j) {
      X(0, j) = (m22 * B(0, j) - m12 * B(1, j)) * inv_det;
      X(1, j) = (m11 * B(1, j) - m12 * B(0, j)) * inv_det;
      X(2, j) = B(2, j) / p.I3;
    }
  };
  solve(rhs_q, dqdd_dq);
  solve(rhs_qd, dqdd_dqd);
}

Vector3 inverse_dynamics(const RrrParameters& p, const Vector3& q, const Vector3& qd,
                         const Vector3& qdd) noexcept {
  return mass_matrix(p, q) * qdd + velocity_terms(p, q, qd) + gravity_terms(p, q) + friction_terms(p, qd);
}

double kinetic_energy(const RrrParameters& p, const Vector3& q, const Vector3& qd) noexcept {
  return 0.5 * qd.dot(mass_matrix(p, q) * qd);
}

double potential_energy(const RrrParameters& p, const Vector3& q) noexcept {
  return p.g * (p.m2 * 0.5 * p.L2 * std::sin(q[0]) + p.m3 * (p.L2 * std::sin(q[0]) + 0.5 * p.L3 * std::sin(q[1])));
}

std::array<Vector3, 3> com_positions(const RrrParameters& p, const Vector3& q) noexcept {
  const Vector3 elbow = elbow_position(p, q);
  return {Vector3(0.0, -0.5 * p.L1, 0.0), 0.5 * elbow,
          elbow + 0.5 * p.L3 * Vector3(std::cos(q[1]), std::sin(q[1]), 0.0)};
}

Vector3 elbow_position(const RrrParameters& p, const Vector3& q) noexcept {
  return p.L2 * Vector3(std::cos(q[0]), std::sin(q[0]), 0.0);
}

Vector3 tip_position(const RrrParameters& p, const Vector3& q) noexcept {
  return elbow_position(p, q) + p.L3 * Vector3(std::cos(q[1]), std::sin(q[1]), 0.0);
}

Eigen::Matrix<double, 2, 3> tip_jacobian(const RrrParameters& p, const Vector3& q) noexcept {
  Eigen::Matrix<double, 2, 3> J;
  J << -p.L2 * std::sin(q[0]), -p.L3 * std::sin(q[1]), 0,
        p.L2 * std::cos(q[0]),  p.L3 * std::cos(q[1]), 0;
  return J;
}

}  // namespace rrr
