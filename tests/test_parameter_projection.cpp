// The projection of an estimate onto the physically consistent parameters
// (core/rigid_body/parameter_projection.hpp, ArmModel::project_parameters):
// physical arms are left alone, unphysical estimates come back with a
// positive-semidefinite pseudo-inertia and a positive-definite M, and the
// PUMA's nominal link 1 (Izz alone, no rigid body has it) moves only in what
// no joint feels. References: eigenvalues and Cholesky factorisations of the
// results, hand-computed values, and the regressor's torques.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "core/chain_arm_model.hpp"
#include "core/robot_description.hpp"
#include "core/rrr_arm_model.hpp"
#include "random_chain.hpp"

using namespace rrr;

namespace {
double min_eigenvalue(const Eigen::Matrix4d& J) { return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(J).eigenvalues()[0]; }

// max |Y (a - b)| over 50 random states of `arm`, N m: how much the joints feel a change of theta.
double max_torque_difference(const ArmModel& arm, const ParameterVector& a, const ParameterVector& b,
                             std::mt19937_64& rng) {
  const int n = arm.dof();
  Regressor Y;
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = test::random_joints(rng, n, 3.0), qd = test::random_joints(rng, n, 2.0),
                      v = test::random_joints(rng, n, 2.0), acc = test::random_joints(rng, n, 5.0);
    arm.regressor(q, qd, v, acc, Y);
    worst = std::max(worst, (Y * a - Y * b).cwiseAbs().maxCoeff());
  }
  return worst;
}
}  // namespace

TEST_CASE("a physical chain's parameters are inside the set: the projection leaves them bit for bit",
          "[dynamics][projection]") {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const ChainArmModel<7> arm(test::random_seven_joint_chain(rng), "seven");
    ParameterVector theta = arm.dynamic_parameters();
    const ParameterVector before = theta;
    CHECK(arm.project_parameters(theta) == 0);
    CHECK((theta - before).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("an unphysical link comes back with a positive-semidefinite pseudo-inertia, the others untouched",
          "[dynamics][projection]") {
  std::mt19937_64 rng(6);
  const ChainArmModel<7> arm(test::random_seven_joint_chain(rng), "seven");
  const ParameterVector nominal = arm.dynamic_parameters();
  SECTION("negative mass") {
    ParameterVector theta = nominal;
    theta[10 * 2] = -0.5;  // m_3 < 0, kg
    CHECK(min_eigenvalue(pseudo_inertia(theta.data() + 20)) < 0.0);
    CHECK(arm.project_parameters(theta) == 1);
    CHECK(theta[10 * 2] >= 0.0);
    CHECK(min_eigenvalue(pseudo_inertia(theta.data() + 20)) >= kPseudoInertiaFloor * (1 - 1e-6) - 1e-15);
    theta.segment<10>(20) = nominal.segment<10>(20);
    CHECK((theta - nominal).cwiseAbs().maxCoeff() == 0.0);
  }
  SECTION("moments that break the triangle inequality, and negative motor inertia and friction") {
    ParameterVector theta = nominal;
    theta[10 * 4 + 9] = 3.0 * (theta[10 * 4 + 4] + theta[10 * 4 + 6]);  // Izz_5 > Ixx_5 + Iyy_5
    theta[10 * 7 + 1] = -1e-3;                                          // G2Jm_2 < 0
    theta[11 * 7 + 3] = -0.2;                                           // B_4 < 0
    CHECK(arm.project_parameters(theta) == 3);
    // At the floor (1e-12), up to rounding: above the inside test's floor / 2.
    CHECK(min_eigenvalue(pseudo_inertia(theta.data() + 40)) >= 0.5 * kPseudoInertiaFloor);
    CHECK(theta[10 * 7 + 1] == 0.0);
    CHECK(theta[11 * 7 + 3] == 0.0);
    // Projecting again changes nothing: the result is inside.
    const ParameterVector once = theta;
    CHECK(arm.project_parameters(theta) == 0);
    CHECK((theta - once).cwiseAbs().maxCoeff() == 0.0);
  }
  SECTION("the projected estimate gives a positive-definite M at random configurations") {
    // A thoroughly unphysical estimate: every entry perturbed by up to twice
    // its own size, both signs (mixed-sign pseudo-inertias, negative masses
    // and motor inertias), not only the nominal's mirror image.
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    ParameterVector theta = nominal;
    for (int k = 0; k < theta.size(); ++k) theta[k] += u(rng) * (std::abs(nominal[k]) + 0.01);
    const int moved = arm.project_parameters(theta);
    INFO(moved << " constraints enforced");
    CHECK(moved >= 3);
    // M(q; theta) column j = Y(q, 0, 0, e_j) theta - Y(q, 0, 0, 0) theta.
    Regressor Y0, Yj;
    for (int trial = 0; trial < 20; ++trial) {
      const JointVector q = test::random_joints(rng, 7, 3.0), z = JointVector::Zero(7);
      arm.regressor(q, z, z, z, Y0);
      JointMatrix M(7, 7);
      for (int j = 0; j < 7; ++j) {
        arm.regressor(q, z, z, JointVector::Unit(7, j), Yj);
        M.col(j) = (Yj - Y0) * theta;
      }
      CHECK((M - M.transpose()).cwiseAbs().maxCoeff() < 1e-12);
      CHECK(Eigen::LLT<JointMatrix>(M).info() == Eigen::Success);
      const Eigen::SelfAdjointEigenSolver<JointMatrix> eig(M);
      CHECK(eig.eigenvalues().minCoeff() > 0.0);
    }
  }
}

TEST_CASE("the PUMA's link 1 as Armstrong gives it (Izz alone) moves only in what no joint feels",
          "[dynamics][projection]") {
  const auto puma = make_arm_model(puma560_description());
  ParameterVector theta = puma->dynamic_parameters();
  const ParameterVector nominal = theta;
  // J_1 = diag(Izz/2, Izz/2, -Izz/2, 0): not a body. Clamping the -Izz/2 gives
  // Sigma = diag(0.175, 0.175, 0), so I_O = tr(Sigma) 1 - Sigma = diag(0.175,
  // 0.175, 0.35): Izz_1 = 0.35 kept, Ixx_1 = Iyy_1 = 0.175 kg m^2 added.
  CHECK(puma->project_parameters(theta) == 1);
  // (The eigenvalue floor, 1e-12, adds its share: a margin of 1e-11.)
  CHECK(theta[9] == Approx(0.35).margin(1e-11));
  CHECK(theta[4] == Approx(0.175).margin(1e-11));
  CHECK(theta[6] == Approx(0.175).margin(1e-11));
  // Projected once, it is inside: the next projection leaves it alone.
  const ParameterVector once = theta;
  CHECK(puma->project_parameters(theta) == 0);
  CHECK((theta - once).cwiseAbs().maxCoeff() == 0.0);
  CHECK((theta.segment(10, theta.size() - 10) - nominal.segment(10, theta.size() - 10)).cwiseAbs().maxCoeff() == 0.0);
  // Joint 1's axis is z_1 through frame {1}'s origin and link 1 turns about it
  // alone: the torques are the same at every state.
  std::mt19937_64 rng(7);
  CHECK(max_torque_difference(*puma, theta, nominal, rng) < 1e-12);  // N m
  SECTION("with a margin it goes 10 % inside, still unfelt") {
    // Eigenvalues >= 0.1 lambda_max = 0.0175: J_1 = diag(0.175, 0.175,
    // 0.0175, 0.0175), so m = 0.0175 kg at the origin (on joint 1's axis),
    // I_O = 0.3675 1 - diag(0.175, 0.175, 0.0175) = diag(0.1925, 0.1925, 0.35).
    ParameterVector inner = nominal;
    CHECK(puma->project_parameters(inner, 0.1) == 1);
    CHECK(inner[0] == Approx(0.0175).margin(1e-12));
    CHECK(inner[4] == Approx(0.1925).margin(1e-12));
    CHECK(inner[6] == Approx(0.1925).margin(1e-12));
    CHECK(inner[9] == Approx(0.35).margin(1e-12));
    CHECK(inner.segment(1, 3).cwiseAbs().maxCoeff() < 1e-12);  // h = 0: the mass sits on the axis
    CHECK(max_torque_difference(*puma, inner, nominal, rng) < 1e-12);  // N m
    // Izz_1 can now move 10 % (to Ixx + Iyy = 0.385) before the set's edge.
    inner[9] = 0.38;
    CHECK(puma->project_parameters(inner) == 0);
  }
}

TEST_CASE("a NaN estimate is left as it is, not counted as a projection (its torque is the fault)",
          "[dynamics][projection]") {
  const auto puma = make_arm_model(puma560_description());
  ParameterVector theta = puma->dynamic_parameters();
  (void)puma->project_parameters(theta, 0.1);
  theta[10 * 2 + 4] = std::nan("");  // Ixx_3
  theta[11 * 6 + 1] = std::nan("");  // B_2
  CHECK(puma->project_parameters(theta) == 0);
  CHECK(std::isnan(theta[10 * 2 + 4]));
  CHECK(std::isnan(theta[11 * 6 + 1]));
  const RrrArmModel rrr{RrrParameters{}};
  ParameterVector r = rrr.dynamic_parameters();
  r[0] = std::nan("");
  r[5] = std::nan("");
  CHECK(rrr.project_parameters(r) == 0);
  CHECK(std::isnan(r[0]));
  CHECK(std::isnan(r[5]));
}

TEST_CASE("the RRR's projection keeps theta1 theta3 > (L2 theta2)^2 and every sign, so M stays positive definite",
          "[dynamics][projection]") {
  const RrrParameters p;  // the shipped arm: L2 = 0.4 m
  const RrrArmModel arm(p);
  ParameterVector theta = arm.dynamic_parameters();
  CHECK(arm.project_parameters(theta) == 0);  // the shipped arm is inside
  // theta1 = 0.132, theta3 = 0.0303125: sqrt(0.00400125) / 0.4 = 0.1581386 kg m.
  theta[1] = 0.5;    // L2 theta2 above the bound
  theta[4] = -0.1;   // theta5 < 0
  theta[6] = -0.01;  // b2 < 0
  CHECK(arm.project_parameters(theta) == 3);
  CHECK(theta[1] == Approx(0.15813859).epsilon(1e-7));
  CHECK(theta[4] == 0.0);
  CHECK(theta[6] == 0.0);
  // M at the worst angle, cos(q1 - q2) = 1: [theta1, L2 theta2; L2 theta2, theta3].
  Eigen::Matrix2d M;
  M << theta[0], p.L2 * theta[1], p.L2 * theta[1], theta[2];
  CHECK(M.determinant() > 0.0);
  CHECK(Eigen::LLT<Eigen::Matrix2d>(M).info() == Eigen::Success);
  // A negative inertia is raised to the floor, before theta2's bound is taken.
  theta[0] = -1.0;
  CHECK(arm.project_parameters(theta) == 2);
  CHECK(theta[0] == kRrrInertiaFloor);
  CHECK(theta[1] <= std::sqrt(theta[0] * theta[2]) / p.L2);
}
