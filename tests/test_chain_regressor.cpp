// The regressor Y(q, qd, v, a) and the Christoffel C of any serial chain
// (core/rigid_body/regressor.hpp, coriolis_matrix.hpp, through ChainArmModel
// and MotorInertiaArm), on the PUMA 560 and on a 7-joint chain with random
// placements and random physical bodies, at random states. The references are
// other algorithms (CRBA for M, Newton-Euler for tau, c and g), finite
// differences of M (Christoffel symbols, Mdot) and parameters computed here by
// hand.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/chain_arm_model.hpp"
#include "core/motor_inertia_arm.hpp"
#include "core/robot_description.hpp"
#include "random_chain.hpp"

using namespace rrr;

namespace {

using test::random_joints;

using test::random_seven_joint_chain;

// The two arms every property is checked on.
std::vector<std::unique_ptr<ArmModel>> arms() {
  std::vector<std::unique_ptr<ArmModel>> a;
  a.push_back(make_arm_model(puma560_description()));
  std::mt19937_64 rng(17);
  a.push_back(std::make_unique<ChainArmModel<7>>(random_seven_joint_chain(rng), "seven"));
  return a;
}

constexpr int kStates = 50;

// Christoffel symbols of M by central differences of mass_matrix:
//   C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k.
JointMatrix christoffel_by_differences(const ArmModel& arm, const JointVector& q, const JointVector& qd, double h) {
  const int n = arm.dof();
  std::vector<JointMatrix> dM(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    JointVector qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    dM[static_cast<std::size_t>(k)] = (arm.mass_matrix(qp) - arm.mass_matrix(qm)) / (2.0 * h);
  }
  JointMatrix C = JointMatrix::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        C(i, j) += 0.5 *
                   (dM[static_cast<std::size_t>(k)](i, j) + dM[static_cast<std::size_t>(j)](i, k) -
                    dM[static_cast<std::size_t>(i)](j, k)) *
                   qd[k];
  return C;
}

}  // namespace

TEST_CASE("Y theta equals M a + C v + g + B v to 1e-12 (PUMA, 7-joint chain)", "[dynamics][regressor]") {
  std::mt19937_64 rng(1);
  for (const auto& arm : arms()) {
    const int n = arm->dof();
    REQUIRE(arm->parameter_count() == 12 * n);
    const ParameterVector theta = arm->dynamic_parameters();
    REQUIRE(theta.size() == 12 * n);
    Regressor Y;
    double worst = 0.0;
    for (int s = 0; s < kStates; ++s) {
      const JointVector q = random_joints(rng, n, M_PI), qd = random_joints(rng, n, 2.0),
                        v = random_joints(rng, n, 2.0), a = random_joints(rng, n, 5.0);
      arm->regressor(q, qd, v, a, Y);
      REQUIRE(Y.rows() == n);
      REQUIRE(Y.cols() == 12 * n);
      const JointVector Ma = arm->mass_matrix(q) * a, Cv = arm->coriolis_matrix(q, qd) * v,
                        g = arm->gravity_terms(q), Bv = arm->friction_terms(v);
      const JointVector expected = Ma + Cv + g + Bv;
      const double scale = Ma.norm() + Cv.norm() + g.norm() + Bv.norm();
      const double err = (Y * theta - expected).norm() / scale;
      worst = std::max(worst, err);
      CHECK(err < 1e-12);
    }
    INFO(arm->name() << ": worst relative error " << worst);
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("with v = qd and a = qdd, Y theta is Newton-Euler inverse dynamics to 1e-12", "[dynamics][regressor]") {
  std::mt19937_64 rng(2);
  for (const auto& arm : arms()) {
    const int n = arm->dof();
    const ParameterVector theta = arm->dynamic_parameters();
    Regressor Y;
    for (int s = 0; s < kStates; ++s) {
      const JointVector q = random_joints(rng, n, M_PI), qd = random_joints(rng, n, 2.0),
                        qdd = random_joints(rng, n, 5.0);
      arm->regressor(q, qd, qd, qdd, Y);
      const JointVector tau = arm->inverse_dynamics(q, qd, qdd);
      INFO(arm->name() << " state " << s);
      CHECK((Y * theta - tau).norm() < 1e-12 * tau.norm());
    }
  }
}

TEST_CASE("C qd equals the Newton-Euler velocity terms c(q, qd)", "[dynamics][regressor]") {
  std::mt19937_64 rng(3);
  for (const auto& arm : arms()) {
    const int n = arm->dof();
    for (int s = 0; s < kStates; ++s) {
      const JointVector q = random_joints(rng, n, M_PI), qd = random_joints(rng, n, 2.0);
      // c = rnea(q, qd, 0) - g - B qd
      const JointVector c =
          arm->inverse_dynamics(q, qd, JointVector::Zero(n)) - arm->gravity_terms(q) - arm->friction_terms(qd);
      INFO(arm->name() << " state " << s);
      CHECK((arm->coriolis_matrix(q, qd) * qd - c).norm() < 1e-12 * c.norm());
    }
  }
}

TEST_CASE("C equals the Christoffel symbols of M from central differences of mass_matrix", "[dynamics][regressor]") {
  // h = 1e-5: truncation ~ h^2 |M'''| and rounding ~ eps |M| / h. Measured worst
  // |C - C_fd| / |C|: 2.4e-10 (PUMA), 1.5e-10 (7-joint chain); the bound 2e-9
  // is an 8x margin, and a C that only satisfies C qd = c is off by O(1).
  std::mt19937_64 rng(4);
  for (const auto& arm : arms()) {
    const int n = arm->dof();
    double worst = 0.0;
    for (int s = 0; s < 20; ++s) {
      const JointVector q = random_joints(rng, n, M_PI), qd = random_joints(rng, n, 2.0);
      const JointMatrix C = arm->coriolis_matrix(q, qd);
      const JointMatrix Cfd = christoffel_by_differences(*arm, q, qd, 1e-5);
      worst = std::max(worst, (C - Cfd).norm() / C.norm());
    }
    INFO(arm->name() << ": worst relative difference " << worst);
    CHECK(worst < 2e-9);
  }
}

TEST_CASE("Mdot - 2C is skew-symmetric, Mdot by central differences along qd", "[dynamics][regressor]") {
  // Mdot = (M(q + h qd) - M(q - h qd)) / 2h, h = 1e-5 (the best step: 1e-4
  // gives 1.2e-7 by truncation, 1e-6 gives 5.6e-9 by rounding). Measured worst
  // |N + N^T| / |N| (N = Mdot - 2C): 1.23e-9 (PUMA), 1.14e-9 (7-joint chain);
  // bound 1e-8 (an 8x margin). A C that is not Christoffel's gives O(1).
  std::mt19937_64 rng(5);
  const double h = 1e-5;
  for (const auto& arm : arms()) {
    const int n = arm->dof();
    double worst = 0.0;
    for (int s = 0; s < kStates; ++s) {
      const JointVector q = random_joints(rng, n, M_PI), qd = random_joints(rng, n, 2.0);
      const JointMatrix Mdot = (arm->mass_matrix(q + h * qd) - arm->mass_matrix(q - h * qd)) / (2.0 * h);
      const JointMatrix N = Mdot - 2.0 * arm->coriolis_matrix(q, qd);
      worst = std::max(worst, (N + N.transpose()).norm() / N.norm());
    }
    INFO(arm->name() << ": worst |N + N^T| / |N| " << worst);
    CHECK(worst < 1e-8);
  }
}

TEST_CASE("theta of a body: its mass, first moment and inertia about the frame origin, by hand", "[dynamics][regressor]") {
  ChainModel<2> model;
  DhLinkInertia& b = model.bodies[1];
  b.m = 2.0;
  b.r = Vector3(0.1, -0.2, 0.3);
  b.I << 0.01, 0.001, 0.002, 0.001, 0.02, 0.003, 0.002, 0.003, 0.03;
  b.Jm = 2e-4;
  b.G = -50.0;
  b.B = 0.3;
  model.bodies[0].m = 1.0;
  model.bodies[0].I = 0.1 * Matrix3::Identity();
  const ChainArmModel<2> arm(model, "two");
  const ParameterVector t = arm.dynamic_parameters();
  REQUIRE(t.size() == 24);
  // Link 2 starts at 10. m r = (0.2, -0.4, 0.6). r.r = 0.14, so
  // I_O = I_C + m (r.r 1 - r r^T): xx 0.01 + 2 (0.14 - 0.01) = 0.27, xy 0.001 - 2 (0.1)(-0.2) = 0.041,
  // yy 0.02 + 2 (0.14 - 0.04) = 0.22, xz 0.002 - 2 (0.1)(0.3) = -0.058, yz 0.003 - 2 (-0.2)(0.3) = 0.123,
  // zz 0.03 + 2 (0.14 - 0.09) = 0.13.
  const double expected[10] = {2.0, 0.2, -0.4, 0.6, 0.27, 0.041, 0.22, -0.058, 0.123, 0.13};
  for (int k = 0; k < 10; ++k) {
    INFO(arm.parameter_name(10 + k));
    CHECK(t[10 + k] == Approx(expected[k]).margin(1e-15));
  }
  CHECK(t[20 + 1] == Approx(50.0 * 50.0 * 2e-4));  // G^2 Jm of joint 2 = 0.5
  CHECK(t[22 + 1] == 0.3);                         // B_2
  CHECK(std::string(arm.parameter_name(10)) == "m_2 [kg]");
  CHECK(std::string(arm.parameter_name(11)) == "mr_x_2 [kg m]");
  CHECK(std::string(arm.parameter_name(19)) == "Izz_2 [kg m^2]");
  CHECK(std::string(arm.parameter_name(21)) == "G2Jm_2 [kg m^2]");
  CHECK(std::string(arm.parameter_name(23)) == "B_2 [N m s/rad]");
  CHECK(std::string(arm.parameter_name(24)).empty());
  model.motor_inertia = false;
  CHECK(ChainArmModel<2>(model, "two").dynamic_parameters()[21] == 0.0);
}

TEST_CASE("MotorInertiaArm on a chain: B folds into the G^2 Jm entries, Y theta equals its inverse dynamics, C is the arm's",
          "[dynamics][regressor]") {
  const auto puma = make_arm_model(puma560_description());
  JointVector b(6);
  b << 0.3, 0.2, 0.1, 0.05, 0.04, 0.03;
  const MotorInertiaArm arm(*puma, b);
  // No appended diag(a) columns: the chain's column 10n + j is already a_j.
  REQUIRE(arm.parameter_count() == 72);
  CHECK(std::string(arm.parameter_name(0)) == "m_1 [kg]");
  CHECK(std::string(arm.parameter_name(60 + 2)) == puma->parameter_name(60 + 2));
  const ParameterVector theta = arm.dynamic_parameters(), theta_puma = puma->dynamic_parameters();
  CHECK(theta[60 + 5] == theta_puma[60 + 5] + 0.03);
  CHECK((theta.head(60) - theta_puma.head(60)).norm() == 0.0);
  std::mt19937_64 rng(6);
  Regressor Y, Yp;
  for (int s = 0; s < kStates; ++s) {
    const JointVector q = random_joints(rng, 6, M_PI), qd = random_joints(rng, 6, 2.0), qdd = random_joints(rng, 6, 5.0);
    arm.regressor(q, qd, qd, qdd, Y);
    puma->regressor(q, qd, qd, qdd, Yp);
    REQUIRE(Y.cols() == 72);
    CHECK((Y - Yp).norm() == 0.0);
    const JointVector tau = arm.inverse_dynamics(q, qd, qdd);
    CHECK((Y * theta - tau).norm() < 1e-12 * tau.norm());
    CHECK((arm.coriolis_matrix(q, qd) - puma->coriolis_matrix(q, qd)).norm() == 0.0);
  }
  // A 7-joint (Panda-size) chain keeps its regressor: 84 columns, not 84 + 7.
  std::mt19937_64 rng7(7);
  const ChainArmModel<7> seven(random_seven_joint_chain(rng7), "seven");
  const MotorInertiaArm big(seven, JointVector::Constant(7, 0.1));
  REQUIRE(big.parameter_count() == 84);
  const ParameterVector theta7 = big.dynamic_parameters();
  for (int s = 0; s < kStates; ++s) {
    const JointVector q = random_joints(rng7, 7, M_PI), qd = random_joints(rng7, 7, 2.0),
                      v = random_joints(rng7, 7, 2.0), a = random_joints(rng7, 7, 5.0);
    big.regressor(q, qd, qd, a, Y);
    REQUIRE(Y.cols() == 84);
    const JointVector tau = big.inverse_dynamics(q, qd, a);
    CHECK((Y * theta7 - tau).norm() < 1e-12 * tau.norm());
    big.regressor(q, qd, v, a, Y);
    const JointVector expected =
        big.mass_matrix(q) * a + big.coriolis_matrix(q, qd) * v + big.gravity_terms(q) + big.friction_terms(v);
    CHECK((Y * theta7 - expected).norm() < 1e-12 * expected.norm());
  }
}
