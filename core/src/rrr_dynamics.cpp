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
