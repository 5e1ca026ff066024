// The RRR closed form's base-parameter regressor (core/rrr_regressor.hpp):
// Y theta against the seed's M, C, K, F, against inverse dynamics, against an
// independent Newton-Euler chain of the same arm, theta by hand, minimality
// (rank) of the 8 columns, the skew property of its C, and no allocation.
#include <catch2/catch.hpp>

#include <Eigen/SVD>
#include <cmath>
#include <cstring>
#include <random>

#include "core/motor_inertia_arm.hpp"
#include "core/rigid_body/inverse_dynamics.hpp"
#include "core/rrr_arm_model.hpp"
#include "core/rrr_dh_chain.hpp"
#include "core/rrr_dynamics.hpp"
#include "core/rrr_regressor.hpp"

// The malloc-counting replacement (tools/common) clashes with the sanitizers'
// own allocators: tests/CMakeLists.txt defines RRR_COUNT_ALLOCATIONS only
// without RRR_SANITIZE, and the allocation case is compiled only then.
#ifdef RRR_COUNT_ALLOCATIONS
#include "alloc_counter.hpp"
#endif

using namespace rrr;

namespace {

Vector3 random3(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vector3(u(rng), u(rng), u(rng));
}

// Not the shipped values: every parameter distinct and friction non-zero, so
// that a swapped or dropped term shows.
RrrParameters test_parameters() {
  RrrParameters p;
  p.m2 = 1.3;
  p.m3 = 0.7;
  p.L2 = 0.45;
  p.L3 = 0.38;
  p.I1 = 0.031;
  p.I2 = 0.017;
  p.I3 = 0.006;
  p.g = 9.81;
  p.b1 = 0.11;
  p.b2 = 0.23;
  p.b3 = 0.07;
  return p;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("RRR regressor: Y theta equals M a + C v + K + F(v) of the closed form to 1e-12", "[dynamics][regressor]") {
  const RrrParameters p = test_parameters();
  const RrrParameterVector theta = rrr_base_parameters(p);
  const RrrArmModel arm(p);
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 500; ++trial) {
    const Vector3 q = random3(rng, M_PI), qd = random3(rng, 3.0), v = random3(rng, 3.0), a = random3(rng, 10.0);
    const Vector3 expected = mass_matrix(p, q) * a + coriolis_matrix(p, q, qd) * v + gravity_terms(p, q) +
                             friction_terms(p, v);
    INFO("q = " << q.transpose() << ", qd = " << qd.transpose() << ", v = " << v.transpose() << ", a = " << a.transpose());
    CHECK(max_abs(rrr_regressor(p, q, qd, v, a) * theta - expected) < 1e-12);
    // The same through the ArmModel interface.
    Regressor Y;
    arm.regressor(q, qd, v, a, Y);
    REQUIRE(Y.rows() == 3);
    REQUIRE(Y.cols() == arm.parameter_count());
    CHECK(max_abs(Y * arm.dynamic_parameters() - expected) < 1e-12);
    CHECK(max_abs(arm.coriolis_matrix(q, qd) - coriolis_matrix(p, q, qd)) == 0.0);
  }
}

TEST_CASE("RRR regressor: with v = qd and a = qdd, Y theta is the inverse dynamics", "[dynamics][regressor]") {
  const RrrParameters p = test_parameters();
  const RrrParameterVector theta = rrr_base_parameters(p);
  std::mt19937_64 rng(18);
  for (int trial = 0; trial < 500; ++trial) {
    const Vector3 q = random3(rng, M_PI), qd = random3(rng, 3.0), qdd = random3(rng, 10.0);
    INFO("q = " << q.transpose() << ", qd = " << qd.transpose() << ", qdd = " << qdd.transpose());
    CHECK(max_abs(rrr_regressor(p, q, qd, qd, qdd) * theta - inverse_dynamics(p, q, qd, qdd)) < 1e-12);
  }
}

TEST_CASE("RRR regressor: Y theta equals Newton-Euler on the arm's DH chain (relative angles)", "[dynamics][regressor]") {
  // An independent model: the recursive Newton-Euler algorithm on the chain
  // of core/rrr_dh_chain.hpp (link frames, masses, COMs, inertias), which
  // knows nothing of the lumped constants. Its angles are relative: the
  // seed's q = A theta with A = [1 0 0; 1 1 0; 0 0 1] (typed here from that
  // definition), and power tau_chain . thetad = tau_seed . qd gives
  // tau_chain = A^T tau_seed. The chain has no friction: b = 0 here.
  RrrParameters p = test_parameters();
  p.b1 = p.b2 = p.b3 = 0.0;
  const ChainModel<3> chain = rrr_dh_chain(p);
  ChainData<3> data;
  Matrix3 A;
  A << 1, 0, 0, 1, 1, 0, 0, 0, 1;
  const Matrix3 A_inv = A.inverse();
  const RrrParameterVector theta = rrr_base_parameters(p);
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3 q = random3(rng, M_PI), qd = random3(rng, 3.0), qdd = random3(rng, 10.0);
    const Vector3 tau_chain = inverse_dynamics(chain, data, A_inv * q, A_inv * qd, A_inv * qdd);
    const Vector3 tau_seed = rrr_regressor(p, q, qd, qd, qdd) * theta;
    INFO("q = " << q.transpose() << ", qd = " << qd.transpose() << ", qdd = " << qdd.transpose());
    CHECK(max_abs(A.transpose() * tau_seed - tau_chain) < 1e-12);  // measured worst 1.8e-15
  }
}

TEST_CASE("RRR regressor: theta of the shipped parameters is the hand-computed lumped constants", "[dynamics][regressor]") {
  // Shipped RrrParameters: m2 = 0.8, m3 = 0.5 kg; L2 = 0.4, L3 = 0.35 m;
  // I1 = 0.02, I2 = 0.015, I3 = 0.005 kg m^2; b = 0.
  //   theta1 = 0.02 + 0.4^2 (0.8/4 + 0.5) = 0.02 + 0.16 * 0.7       = 0.132     kg m^2
  //   theta2 = 0.35 * 0.5 / 2                                     = 0.0875    kg m
  //   theta3 = 0.015 + 0.35^2 * 0.5 / 4 = 0.015 + 0.1225 * 0.125  = 0.0303125 kg m^2
  //   theta4 = 0.005                                                          kg m^2
  //   theta5 = (0.8/2 + 0.5) * 0.4 = 0.9 * 0.4                    = 0.36      kg m
  //   theta6..8 = 0, 0, 0                                                     N m s/rad
  const RrrParameters shipped;
  const RrrParameterVector theta = rrr_base_parameters(shipped);
  const double expected[kRrrParameterCount] = {0.132, 0.0875, 0.0303125, 0.005, 0.36, 0.0, 0.0, 0.0};
  for (int k = 0; k < kRrrParameterCount; ++k) {
    INFO("theta" << k + 1);
    CHECK(theta[k] == Approx(expected[k]).epsilon(1e-14).margin(1e-16));
  }
  // Friction enters as itself.
  RrrParameters b = shipped;
  b.b1 = 0.1;
  b.b2 = 0.2;
  b.b3 = 0.3;
  CHECK(rrr_base_parameters(b).tail<3>() == Vector3(0.1, 0.2, 0.3));
  // Names with units, through the interface; none past the end.
  const RrrArmModel arm(shipped);
  REQUIRE(arm.parameter_count() == 8);
  CHECK(std::strcmp(arm.parameter_name(0), "theta1 = I1 + L2^2 (m2/4 + m3) [kg m^2]") == 0);
  CHECK(std::strcmp(arm.parameter_name(1), "theta2 = L3 m3 / 2 [kg m]") == 0);
  CHECK(std::strcmp(arm.parameter_name(4), "theta5 = (m2/2 + m3) L2 [kg m]") == 0);
  CHECK(std::strcmp(arm.parameter_name(7), "theta8 = b3 [N m s/rad]") == 0);
  for (int k = 0; k < 8; ++k) CHECK(std::strchr(arm.parameter_name(k), '[') != nullptr);
  CHECK(std::strcmp(arm.parameter_name(8), "") == 0);
  CHECK(std::strcmp(arm.parameter_name(-1), "") == 0);
}

TEST_CASE("RRR regressor: motor inertia B adds into theta1, theta3, theta4 and Y theta is the inverse dynamics of M + B",
          "[dynamics][regressor]") {
  // B a is a_j times B_j in row j: the columns of theta1 (a1 e1), theta3 (a2 e2), theta4 (a3 e3).
  const RrrArmModel rrr_arm{RrrParameters{}};
  JointVector b(3);
  b << 0.05, 0.02, 0.002;
  const MotorInertiaArm arm(rrr_arm, b);
  REQUIRE(arm.parameter_count() == 8);
  const ParameterVector theta = arm.dynamic_parameters();
  // Shipped: theta1 0.132, theta3 0.0303125, theta4 0.005 (see the hand-computed case above).
  CHECK(theta[0] == Approx(0.132 + 0.05).epsilon(1e-14));
  CHECK(theta[2] == Approx(0.0303125 + 0.02).epsilon(1e-14));
  CHECK(theta[3] == Approx(0.005 + 0.002).epsilon(1e-14));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Regressor Y;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(3), qd(3), qdd(3);
    for (int i = 0; i < 3; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
    arm.regressor(q, qd, qd, qdd, Y);
    const JointVector id = arm.inverse_dynamics(q, qd, qdd);  // rrr closed form + B qdd
    CHECK((Y * theta - id).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + id.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("RRR regressor: the 8 base parameters are minimal (Y stacked over random states has full column rank)",
          "[dynamics][regressor]") {
  // 50 random states -> a 150 x 8 matrix. Measured: sigma_min / sigma_max =
  // 0.22 with these ranges (sigma_min 11.7, sigma_max 52.6); a dependent
  // column gives ~1e-16. Bound 1e-3: 220x under the figure, 1e12 over round-off.
  const RrrParameters p = test_parameters();
  std::mt19937_64 rng(20);
  constexpr int kStates = 50;
  Eigen::Matrix<double, 3 * kStates, kRrrParameterCount> W;
  for (int s = 0; s < kStates; ++s) {
    const Vector3 q = random3(rng, M_PI), qd = random3(rng, 3.0), v = random3(rng, 3.0), a = random3(rng, 10.0);
    W.middleRows<3>(3 * s) = rrr_regressor(p, q, qd, v, a);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(W);
  const auto& sv = svd.singularValues();
  const double ratio = sv[kRrrParameterCount - 1] / sv[0];
  INFO("singular values " << sv.transpose());
  CHECK(ratio > 1e-3);
  // Every column matters: none is (close to) a combination of the others.
  // Relative residual of column k least-squares fitted by the other 7 (1 if
  // orthogonal to them, 0 if a combination); measured smallest 0.94
  // (theta1's column); bound 0.1, 9x under it.
  for (int k = 0; k < kRrrParameterCount; ++k) {
    Eigen::MatrixXd others(W.rows(), kRrrParameterCount - 1);
    for (int j = 0, c = 0; j < kRrrParameterCount; ++j) {
      if (j != k) others.col(c++) = W.col(j);
    }
    const Eigen::VectorXd col = W.col(k);
    const Eigen::VectorXd fit = others * others.colPivHouseholderQr().solve(col);
    INFO("column " << k + 1);
    CHECK((col - fit).norm() / col.norm() > 0.1);
  }
}

TEST_CASE("RRR regressor: Mdot - 2C is skew-symmetric for the closed form's C", "[dynamics][regressor]") {
  // Mdot along the motion, by central differences: (M(q + h qd) - M(q - h qd)) / 2h,
  // truncation ~ h^2 |qd|^3 |M'''| / 6 ~ 1e-10, round-off ~ eps |M| / h ~ 4e-12: measured worst
  // |N + N^T| 3.6e-10 over these states; bound 1e-8 (28x margin).
  const RrrParameters p = test_parameters();
  const RrrArmModel arm(p);
  std::mt19937_64 rng(21);
  const double h = 1e-5;
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3 q = random3(rng, M_PI), qd = random3(rng, 3.0);
    const Matrix3 Mdot = (mass_matrix(p, q + h * qd) - mass_matrix(p, q - h * qd)) / (2 * h);
    const Matrix3 N = Mdot - 2.0 * Matrix3(arm.coriolis_matrix(q, qd));
    INFO("q = " << q.transpose() << ", qd = " << qd.transpose());
    CHECK(max_abs(N + N.transpose()) < 1e-8);
    // And C qd is the seed's V.
    CHECK(max_abs(coriolis_matrix(p, q, qd) * qd - velocity_terms(p, q, qd)) < 1e-14);
  }
}

#ifdef RRR_COUNT_ALLOCATIONS
TEST_CASE("RRR regressor: regressor, coriolis_matrix and dynamic_parameters allocate nothing", "[dynamics][regressor]") {
  const RrrArmModel arm(test_parameters());
  const ArmModel& model = arm;
  JointVector q(3), qd(3), v(3), a(3);
  q << 0.3, -0.4, 1.0;
  qd << 0.5, 1.5, -2.0;
  v << 0.4, 1.2, -1.0;
  a << 2.0, -3.0, 1.0;
  Regressor Y;
  JointMatrix C;
  ParameterVector theta;
  double sink = 0;
  long n = 0;
  {
    test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) {
      q[0] += 1e-3;
      model.regressor(q, qd, v, a, Y);
      C = model.coriolis_matrix(q, qd);
      theta = model.dynamic_parameters();
      sink += (Y * theta)[0] + C(0, 1);
    }
    n = scope.count();
  }
  CHECK(std::isfinite(sink));
  CHECK(n == 0);
}
#endif
