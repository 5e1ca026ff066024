// The closed-form RRR dynamics against independent derivations and physical
// laws: the seed's scalar equations, the mass matrix rebuilt from the
// geometry of the centres of mass, gravity as the gradient of the potential,
// positive definiteness, Mdot - 2C skew-symmetry, and the power balance.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/rrr_dynamics.hpp"

using namespace rrr;

namespace {

struct RandomStates {
  std::mt19937 rng{1234};
  std::uniform_real_distribution<double> angle{-M_PI, M_PI};
  std::uniform_real_distribution<double> rate{-5.0, 5.0};
  Vector3 q() { return Vector3(angle(rng), angle(rng), angle(rng)); }
  Vector3 qd() { return Vector3(rate(rng), rate(rng), rate(rng)); }
};

RrrParameters with_friction() {
  RrrParameters p;
  p.b1 = 0.3;
  p.b2 = 0.2;
  p.b3 = 0.1;
  return p;
}

// Jacobian of a position function of q by central differences.
template <typename F>
Eigen::Matrix<double, 3, 3> fd_jacobian(F position, const Vector3& q, double h = 1e-6) {
  Eigen::Matrix<double, 3, 3> J;
  for (int i = 0; i < 3; ++i) {
    Vector3 qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    J.col(i) = (position(qp) - position(qm)) / (2 * h);
  }
  return J;
}

double total_energy(const RrrParameters& p, const Vector3& q, const Vector3& qd) {
  return kinetic_energy(p, q, qd) + potential_energy(p, q);
}

}  // namespace

TEST_CASE("inverse dynamics matches the seed's scalar Equations 1-3", "[dynamics]") {
  // Typed from the seed (q2 absolute); Equation 2 with its g, b = 0.
  const RrrParameters p;
  RandomStates rs;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 q = rs.q(), qd = rs.qd(), qdd = rs.qd();
    const double q1 = q[0], q2 = q[1];
    const double L2 = p.L2, L3 = p.L3, m2 = p.m2, m3 = p.m3, g = p.g;
    const double eq1 = 1.0 * p.I1 * qdd[0] + 0.25 * L2 * L2 * m2 * qdd[0] + 1.0 * L2 * L2 * m3 * qdd[0] +
                       0.5 * L2 * L3 * m3 * std::sin(q1 - q2) * qd[1] * qd[1] +
                       0.5 * L2 * L3 * m3 * std::cos(q1 - q2) * qdd[1] + 0.5 * L2 * g * m2 * std::cos(q1) +
                       1.0 * L2 * g * m3 * std::cos(q1);
    const double eq2 = 1.0 * p.I2 * qdd[1] - 0.5 * L2 * L3 * m3 * std::sin(q1 - q2) * qd[0] * qd[0] +
                       0.5 * L2 * L3 * m3 * std::cos(q1 - q2) * qdd[0] + 0.25 * L3 * L3 * m3 * qdd[1] +
                       0.5 * L3 * g * m3 * std::cos(q2);
    const double eq3 = 1.0 * p.I3 * qdd[2];
    const Vector3 tau = inverse_dynamics(p, q, qd, qdd);
    CHECK(tau[0] == Approx(eq1).margin(1e-12));
    CHECK(tau[1] == Approx(eq2).margin(1e-12));
    CHECK(tau[2] == Approx(eq3).margin(1e-12));
  }
}

TEST_CASE("the mass matrix equals the one rebuilt from centre-of-mass velocities", "[dynamics]") {
  // T = sum_i 0.5 m_i |v_ci|^2 + 0.5 (I1 q1d^2 + I2 q2d^2 + I3 q3d^2), v_ci = Jc_i qd,
  // so M = sum_i m_i Jc_i^T Jc_i + diag(I1, I2, I3), with Jc_i by finite differences.
  RrrParameters p;
  p.m2 = 1.7;
  p.L3 = 0.6;  // non-default values, so a swapped symbol shows
  RandomStates rs;
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3 q = rs.q();
    Matrix3 M = Vector3(p.I1, p.I2, p.I3).asDiagonal();
    const double masses[3] = {p.m1, p.m2, p.m3};
    for (int i = 0; i < 3; ++i) {
      const auto Jc = fd_jacobian([&](const Vector3& x) { return com_positions(p, x)[i]; }, q);
      M += masses[i] * Jc.transpose() * Jc;
    }
    CHECK((mass_matrix(p, q) - M).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("potential energy is g times the mass-weighted heights of the centres of mass", "[dynamics]") {
  const RrrParameters p;
  RandomStates rs;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 q = rs.q();
    const auto c = com_positions(p, q);
    // Measured from the shoulder height; the fixed pedestal (m1) is a constant left out.
    const double U = p.g * (p.m2 * c[1].y() + p.m3 * c[2].y());
    CHECK(potential_energy(p, q) == Approx(U).margin(1e-12));
  }
}

TEST_CASE("gravity torque K is the gradient of the potential energy (catches the seed's erratum)", "[dynamics]") {
  const RrrParameters p;
  RandomStates rs;
  const double h = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3 q = rs.q();
    Vector3 grad;
    for (int i = 0; i < 3; ++i) {
      Vector3 qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      grad[i] = (potential_energy(p, qp) - potential_energy(p, qm)) / (2 * h);
    }
    CHECK((gravity_terms(p, q) - grad).cwiseAbs().maxCoeff() < 1e-7);
  }
  // The second row carries g: 0.5 L3 g m3 cos q2, at q2 = 0.
  CHECK(gravity_terms(p, Vector3(0.3, 0.0, 0.0))[1] == Approx(0.5 * p.L3 * p.g * p.m3));
}

TEST_CASE("the mass matrix is symmetric positive definite over many random states", "[dynamics]") {
  RandomStates rs;
  for (const RrrParameters& p : {RrrParameters{}, with_friction()}) {
    for (int trial = 0; trial < 1000; ++trial) {
      const Matrix3 M = mass_matrix(p, rs.q());
      CHECK((M - M.transpose()).norm() == 0.0);
      const Eigen::SelfAdjointEigenSolver<Matrix3> eig(M);
      CHECK(eig.eigenvalues().minCoeff() > 0.0);
    }
  }
}

TEST_CASE("inverse dynamics undoes forward dynamics", "[dynamics]") {
  const RrrParameters p = with_friction();
  RandomStates rs;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vector3 q = rs.q(), qd = rs.qd(), tau = 3.0 * rs.qd();
    const Vector3 qdd = forward_dynamics(p, q, qd, tau);
    CHECK((inverse_dynamics(p, q, qd, qdd) - tau).cwiseAbs().maxCoeff() < 1e-11);
    // and the block solve agrees with a general LU solve of M qdd = tau - V - K - F
    const Vector3 rhs = tau - velocity_terms(p, q, qd) - gravity_terms(p, q) - friction_terms(p, qd);
    CHECK((mass_matrix(p, q).partialPivLu().solve(rhs) - qdd).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("V equals C qd and Mdot - 2C is skew-symmetric", "[dynamics]") {
  const RrrParameters p;
  RandomStates rs;
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 q = rs.q(), qd = rs.qd();
    const Matrix3 C = coriolis_matrix(p, q, qd);
    CHECK((C * qd - velocity_terms(p, q, qd)).cwiseAbs().maxCoeff() < 1e-12);
    const Matrix3 Mdot = (mass_matrix(p, q + h * qd) - mass_matrix(p, q - h * qd)) / (2 * h);
    const Matrix3 N = Mdot - 2 * C;
    CHECK((N + N.transpose()).cwiseAbs().maxCoeff() < 1e-7);
  }
}

TEST_CASE("power balance dE/dt = qd . (tau - F) along the dynamics", "[dynamics]") {
  // Integrate the dynamics short steps forward and back in time with RK4 and
  // difference the total energy (fourth-order central difference, truncation
  // error O(h^4), about 1e-8 here); a wrong V, K or M breaks the balance.
  const RrrParameters p = with_friction();
  RandomStates rs;
  const double h = 2e-4;
  auto step = [&](Vector3 q, Vector3 qd, const Vector3& tau, double dt, Vector3& q_out, Vector3& qd_out) {
    auto f = [&](const Vector3& x, const Vector3& v) { return forward_dynamics(p, x, v, tau); };
    const Vector3 k1q = qd, k1v = f(q, qd);
    const Vector3 k2q = qd + 0.5 * dt * k1v, k2v = f(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v);
    const Vector3 k3q = qd + 0.5 * dt * k2v, k3v = f(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v);
    const Vector3 k4q = qd + dt * k3v, k4v = f(q + dt * k3q, qd + dt * k3v);
    q_out = q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd_out = qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  };
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 q = rs.q(), qd = rs.qd(), tau = rs.qd();
    double E[4];
    const double offsets[4] = {-2 * h, -h, h, 2 * h};
    for (int k = 0; k < 4; ++k) {
      Vector3 qk, qdk;
      step(q, qd, tau, offsets[k], qk, qdk);
      E[k] = total_energy(p, qk, qdk);
    }
    const double dEdt = (E[0] - 8 * E[1] + 8 * E[2] - E[3]) / (12 * h);
    const double power = qd.dot(tau - friction_terms(p, qd));
    CHECK(dEdt == Approx(power).epsilon(1e-6).margin(1e-6));
  }
}

TEST_CASE("q3 is decoupled: I3 q3dd = tau3 - b3 q3d", "[dynamics]") {
  const RrrParameters p = with_friction();
  RandomStates rs;
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3 q = rs.q(), qd = rs.qd(), tau = rs.qd();
    const Vector3 qdd = forward_dynamics(p, q, qd, tau);
    CHECK(qdd[2] == Approx((tau[2] - p.b3 * qd[2]) / p.I3).epsilon(1e-14));
    // moving q3 changes nothing in joints 1 and 2
    Vector3 q_other = q, qd_other = qd;
    q_other[2] += 1.0;
    qd_other[2] -= 2.0;
    const Vector3 qdd_other = forward_dynamics(p, q_other, qd_other, tau);
    CHECK(qdd_other.head<2>() == qdd.head<2>());
  }
}

TEST_CASE("the arm tip is at the end of both links: at rest in the horizontal pose it reaches L2 + L3",
          "[dynamics][kinematics]") {
  const RrrParameters p;
  CHECK((tip_position(p, Vector3::Zero()) - Vector3(p.L2 + p.L3, 0, 0)).norm() < 1e-15);
  CHECK((tip_position(p, Vector3(M_PI / 2, 0, 0)) - Vector3(p.L3, p.L2, 0)).norm() < 1e-15);
  RandomStates rs;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 q = rs.q();
    const auto J_fd = fd_jacobian([&](const Vector3& x) { return tip_position(p, x); }, q);
    CHECK((tip_jacobian(p, q) - J_fd.topRows<2>()).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("kinetic energy is zero at rest and gravity torque vanishes with the links vertical", "[dynamics]") {
  const RrrParameters p;
  CHECK(kinetic_energy(p, Vector3(0.4, -1.0, 2.0), Vector3::Zero()) == 0.0);
  CHECK(gravity_terms(p, Vector3(M_PI / 2, -M_PI / 2, 0)).norm() < 1e-14);
}

TEST_CASE("the analytic derivatives of the forward dynamics equal finite differences", "[dynamics]") {
  const RrrParameters p = with_friction();
  RandomStates rs;
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 q = rs.q(), qd = rs.qd(), tau = rs.qd();
    Matrix3 A, B;
    forward_dynamics_derivatives(p, q, qd, tau, A, B);
    for (int j = 0; j < 3; ++j) {
      Vector3 e = Vector3::Zero();
      e[j] = h;
      const Vector3 dq = (forward_dynamics(p, q + e, qd, tau) - forward_dynamics(p, q - e, qd, tau)) / (2 * h);
      const Vector3 dqd = (forward_dynamics(p, q, qd + e, tau) - forward_dynamics(p, q, qd - e, tau)) / (2 * h);
      CHECK((A.col(j) - dq).cwiseAbs().maxCoeff() < 1e-5 * (1 + dq.norm()));
      CHECK((B.col(j) - dqd).cwiseAbs().maxCoeff() < 1e-5 * (1 + dqd.norm()));
    }
  }
}
