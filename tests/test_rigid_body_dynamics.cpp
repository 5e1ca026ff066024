// Generic rigid-body dynamics of a serial chain (core/rigid_body/):
// Newton-Euler, composite rigid body, c, g and forward dynamics, checked
// against the seed's closed-form RRR model and against physics computed
// here by other means (finite differences of forward kinematics, energy).
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <random>

#include "core/puma560.hpp"
#include "core/puma560_dynamics.hpp"
#include "core/rigid_body/bias_terms.hpp"
#include "core/rigid_body/forward_dynamics.hpp"
#include "core/rigid_body/inverse_dynamics.hpp"
#include "core/rigid_body/mass_matrix.hpp"
#include "core/rotation.hpp"
#include "core/rrr_dh_chain.hpp"
#include "core/rrr_dynamics.hpp"
#include "random_chain.hpp"

using namespace rrr;

namespace {

using V6 = Puma560Model::JointVector;
using M6 = Puma560Model::JointMatrix;
using V3 = ChainModel<3>::JointVector;

template <int N>
Eigen::Matrix<double, N, 1> random_vector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = u(rng);
  return v;
}

// Link i's centre of mass and rotation in frame {0}, by forward kinematics only.
template <int N>
struct LinkPoses {
  std::array<Vector3, N> com;
  std::array<Matrix3, N> R;
};

template <int N>
void link_poses(const ChainModel<N>& m, const typename ChainModel<N>::JointVector& q, LinkPoses<N>& out) {
  auto& com = out.com;
  auto& R = out.R;
  Transform T = Transform::Identity();
  for (int i = 0; i < N; ++i) {
    // ^{i-1}_i T = X_i Rz(q_i), composed here as 4x4 matrices from its definition.
    Transform X = Transform::Identity(), Rz = Transform::Identity();
    X.topLeftCorner<3, 3>() = m.joints[i].E;
    X.topRightCorner<3, 1>() = m.joints[i].p;
    Rz.topLeftCorner<3, 3>() = Eigen::AngleAxisd(q[i], Vector3::UnitZ()).toRotationMatrix();
    T = T * X * Rz;
    R[i] = T.template topLeftCorner<3, 3>();
    com[i] = T.template topRightCorner<3, 1>() + R[i] * m.bodies[i].r;
  }
}

// M = sum_i m_i Jv_i^T Jv_i + Jw_i^T (R_i I_i R_i^T) Jw_i + diag(G^2 Jm), with
// the COM and angular-velocity Jacobians by central differences of the
// forward kinematics (omega from the skew part of dR R^T).
template <int N>
typename ChainModel<N>::JointMatrix mass_matrix_from_jacobians(const ChainModel<N>& m,
                                                                 const typename ChainModel<N>::JointVector& q) {
  const double h = 1e-6;
  std::array<Eigen::Matrix<double, 3, N>, N> Jv, Jw;
  LinkPoses<N> p0, pp, pm;
  link_poses(m, q, p0);
  const auto &com0 = p0.com, &comp = pp.com, &comm = pm.com;
  const auto &R0 = p0.R, &Rp = pp.R, &Rm = pm.R;
  (void)com0;
  for (int j = 0; j < N; ++j) {
    typename ChainModel<N>::JointVector qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    link_poses(m, qp, pp);
    link_poses(m, qm, pm);
    for (int i = 0; i < N; ++i) {
      Jv[i].col(j) = (comp[i] - comm[i]) / (2 * h);
      const Matrix3 W = (Rp[i] - Rm[i]) / (2 * h) * R0[i].transpose();
      Jw[i].col(j) = Vector3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
    }
  }
  Eigen::Matrix<double, N, N> M = Eigen::Matrix<double, N, N>::Zero();
  for (int i = 0; i < N; ++i) {
    const Matrix3 I0 = R0[i] * m.bodies[i].I * R0[i].transpose();
    M += m.bodies[i].m * Jv[i].transpose() * Jv[i] + Jw[i].transpose() * I0 * Jw[i];
  }
  M.diagonal() += m.reflected_motor_inertia();
  return M;
}

// Potential energy U = -sum_i m_i gravity . com_i (J), from forward kinematics.
template <int N>
double potential(const ChainModel<N>& m, const typename ChainModel<N>::JointVector& q) {
  LinkPoses<N> p;
  link_poses(m, q, p);
  double U = 0;
  for (int i = 0; i < N; ++i) U -= m.bodies[i].m * m.gravity.dot(p.com[i]);
  return U;
}

}  // namespace

TEST_CASE("the generic algorithms reproduce the seed's closed-form RRR M, V, K to 1e-12", "[dynamics][rigid_body]") {
  const RrrParameters p;  // m = (1, 0.8, 0.5), L = (0.3, 0.4, 0.35), I = (0.02, 0.015, 0.005)
  const ChainModel<3> chain = rrr_dh_chain(p);  // see core/rrr_dh_chain.hpp for the frames and q = A theta
  ChainData<3> data;
  // q = A theta: the seed's q2 is absolute, the chain's theta2 relative (typed
  // here from that definition, not taken from the code).
  Matrix3 A;
  A << 1, 0, 0, 1, 1, 0, 0, 0, 1;
  CHECK(A == rrr_absolute_from_relative());
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 q = random_vector<3>(rng, 3.0), qd = random_vector<3>(rng, 4.0);
    const V3 theta = A.inverse() * q, thetad = A.inverse() * qd;
    const Matrix3 M_rel = mass_matrix(chain, data, theta);
    const V3 c_rel = velocity_product_terms(chain, data, theta, thetad);
    const V3 g_rel = gravity_terms(chain, data, theta);
    INFO("q = " << q.transpose() << ", qd = " << qd.transpose());
    CHECK((M_rel - A.transpose() * rrr::mass_matrix(p, q) * A).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((c_rel - A.transpose() * velocity_terms(p, q, qd)).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((g_rel - A.transpose() * rrr::gravity_terms(p, q)).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("PUMA 560: M is symmetric positive definite and equals the CRBA of Newton-Euler's columns", "[dynamics][rigid_body]") {
  const Puma560Model model = puma560_model();
  ChainData<6> data;
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const V6 q = random_vector<6>(rng, M_PI);
    const M6 M = mass_matrix(model, data, q);
    CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::SelfAdjointEigenSolver<M6> eig(M);
    CHECK(eig.eigenvalues().minCoeff() > 0.0);
    // Column j of M is the Newton-Euler torque for qdd = e_j, without gravity.
    ChainModel<6> no_gravity = model;
    no_gravity.gravity.setZero();
    for (int j = 0; j < 6; ++j) {
      const V6 col = inverse_dynamics(no_gravity, data, q, V6::Zero(), V6::Unit(j));
      CHECK((col - M.col(j)).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("PUMA 560: M equals a mass matrix rebuilt from finite-difference link Jacobians", "[dynamics][rigid_body]") {
  for (bool motors : {false, true}) {
    const Puma560Model model = puma560_model(motors);
    ChainData<6> data;
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 30; ++trial) {
      const V6 q = random_vector<6>(rng, M_PI);
      const M6 M = mass_matrix(model, data, q);
      const M6 Mfd = mass_matrix_from_jacobians(model, q);
      INFO("motor inertia " << motors << ", q = " << q.transpose());
      CHECK((M - Mfd).cwiseAbs().maxCoeff() < 1e-8);
    }
  }
  // The reflected motor inertia G^2 Jm is on the diagonal: 1.14 kg m^2 for joint 1.
  ChainData<6> data;
  const M6 with = mass_matrix(puma560_model(true), data, V6::Zero());
  const M6 without = mass_matrix(puma560_model(false), data, V6::Zero());
  CHECK(with(0, 0) - without(0, 0) == Approx(62.6111 * 62.6111 * 291e-6).epsilon(1e-14));
  CHECK(with(0, 1) == without(0, 1));
}

TEST_CASE("PUMA 560: g(q) is the gradient of the potential energy", "[dynamics][rigid_body]") {
  const Puma560Model model = puma560_model();
  ChainData<6> data;
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    const V6 q = random_vector<6>(rng, M_PI);
    const V6 g = gravity_terms(model, data, q);
    V6 grad;
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      V6 qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      grad[j] = (potential(model, qp) - potential(model, qm)) / (2 * h);
    }
    CHECK((g - grad).cwiseAbs().maxCoeff() < 1e-7);
  }
  // Stretched out horizontally (q2 = 0), joint 2 holds the whole arm: a large torque.
  CHECK(std::abs(gravity_terms(model, data, V6::Zero())[1]) > 30.0);
}

TEST_CASE("PUMA 560: c = C qd with C from M's Christoffel symbols, and Mdot - 2C is skew-symmetric", "[dynamics][rigid_body]") {
  const Puma560Model model = puma560_model();
  ChainData<6> data;
  std::mt19937_64 rng(17);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const V6 q = random_vector<6>(rng, M_PI), qd = random_vector<6>(rng, 2.0);
    std::array<M6, 6> dM;  // dM[k] = dM/dq_k
    for (int k = 0; k < 6; ++k) {
      V6 qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      dM[k] = (M6(mass_matrix(model, data, qp)) - M6(mass_matrix(model, data, qm))) / (2 * h);
    }
    M6 C = M6::Zero(), Mdot = M6::Zero();
    for (int k = 0; k < 6; ++k) Mdot += dM[k] * qd[k];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[k];
    const V6 c = velocity_product_terms(model, data, q, qd);
    CHECK((C * qd - c).cwiseAbs().maxCoeff() < 1e-7);
    const M6 S = Mdot - 2 * C;
    CHECK((S + S.transpose()).cwiseAbs().maxCoeff() < 1e-7);
  }
}

TEST_CASE("PUMA 560: inverse then forward dynamics round-trips, with friction and motor inertia", "[dynamics][rigid_body]") {
  Puma560Model model = puma560_model();
  for (int i = 0; i < 6; ++i) model.bodies[i].B = 0.1 * (i + 1);
  ChainData<6> data;
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 100; ++trial) {
    const V6 q = random_vector<6>(rng, M_PI), qd = random_vector<6>(rng, 2.0), qdd = random_vector<6>(rng, 5.0);
    const V6 tau = inverse_dynamics(model, data, q, qd, qdd);
    const V6 back = forward_dynamics(model, data, q, qd, tau);
    CHECK((back - qdd).cwiseAbs().maxCoeff() < 1e-9);
    // tau = M qdd + c + g + B qd, term by term.
    const V6 sum = M6(mass_matrix(model, data, q)) * qdd + V6(velocity_product_terms(model, data, q, qd)) +
                   V6(gravity_terms(model, data, q)) + model.viscous_friction().cwiseProduct(qd);
    CHECK((sum - tau).cwiseAbs().maxCoeff() < 1e-10);
  }
}

TEST_CASE("PUMA 560: the power balance dE/dt = qd . (tau - B qd) holds along a trajectory", "[dynamics][rigid_body]") {
  Puma560Model model = puma560_model();
  for (int i = 0; i < 6; ++i) model.bodies[i].B = 0.05;
  ChainData<6> data;
  auto energy = [&](const V6& q, const V6& qd) {
    return 0.5 * qd.dot(M6(mass_matrix(model, data, q)) * qd) + potential(model, q);
  };
  auto tau_at = [](double t) {
    V6 tau;
    for (int i = 0; i < 6; ++i) tau[i] = 5.0 * std::sin(2.0 * t + i);
    return tau;
  };
  // RK4 at 0.1 ms for 0.5 s; compare the energy change over each step with the
  // work done, integrated by Simpson's rule from the stage values.
  V6 q = V6::Constant(0.3), qd = V6::Zero();
  const double h = 1e-4;
  double worst = 0.0, total_work = 0.0;
  double t = 0;
  for (int k = 0; k < 5000; ++k, t += h) {
    auto f = [&](const V6& qq, const V6& vv, double tt) { return forward_dynamics(model, data, qq, vv, tau_at(tt)); };
    const V6 k1v = f(q, qd, t), k1q = qd;
    const V6 k2v = f(q + 0.5 * h * k1q, qd + 0.5 * h * k1v, t + h / 2), k2q = qd + 0.5 * h * k1v;
    const V6 k3v = f(q + 0.5 * h * k2q, qd + 0.5 * h * k2v, t + h / 2), k3q = qd + 0.5 * h * k2v;
    const V6 k4v = f(q + h * k3q, qd + h * k3v, t + h), k4q = qd + h * k3v;
    const V6 q1 = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q), qd1 = qd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    auto power = [&](const V6& v, double tt) { return v.dot(tau_at(tt) - model.viscous_friction().cwiseProduct(v)); };
    const V6 qd_mid = qd + h / 2 * (0.5 * k2v + 0.5 * k3v);  // the midpoint rate, to O(h^2)
    const double work = h / 6 * (power(qd, t) + 4 * power(qd_mid, t + h / 2) + power(qd1, t + h));
    worst = std::max(worst, std::abs(energy(q1, qd1) - energy(q, qd) - work));
    total_work += std::abs(work);
    q = q1;
    qd = qd1;
  }
  INFO("worst per-step energy defect " << worst << " J, total |work| " << total_work << " J");
  CHECK(total_work > 1.0);  // the arm was driven
  CHECK(worst < 1e-7);
}

using test::random_seven_joint_chain;

TEST_CASE("a 7-joint chain with arbitrary placements: M from link Jacobians, g the gradient of U, round trip",
          "[dynamics][rigid_body]") {
  using V7 = ChainModel<7>::JointVector;
  using M7 = ChainModel<7>::JointMatrix;
  std::mt19937_64 rng(23);
  ChainData<7> data;
  for (int arm = 0; arm < 5; ++arm) {
    const ChainModel<7> model = random_seven_joint_chain(rng);
    for (int trial = 0; trial < 10; ++trial) {
      const V7 q = random_vector<7>(rng, M_PI), qd = random_vector<7>(rng, 2.0), qdd = random_vector<7>(rng, 5.0);
      INFO("arm " << arm << ", q = " << q.transpose());
      const M7 M = mass_matrix(model, data, q);
      CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
      CHECK(Eigen::SelfAdjointEigenSolver<M7>(M).eigenvalues().minCoeff() > 0.0);
      // Central differences of the test's own forward kinematics: O(h^2) = 1e-12
      // truncation, 1e-10 roundoff per Jacobian entry; measured worst 2e-9 at h = 1e-6.
      CHECK((M - mass_matrix_from_jacobians(model, q)).cwiseAbs().maxCoeff() < 1e-7);
      const V7 g = gravity_terms(model, data, q);
      V7 grad;
      for (int j = 0; j < 7; ++j) {
        V7 qp = q, qm = q;
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        grad[j] = (potential(model, qp) - potential(model, qm)) / 2e-6;
      }
      CHECK((g - grad).cwiseAbs().maxCoeff() < 1e-6);
      const V7 tau = inverse_dynamics(model, data, q, qd, qdd);
      CHECK((forward_dynamics(model, data, q, qd, tau) - qdd).cwiseAbs().maxCoeff() < 1e-9);
    }
  }
}
