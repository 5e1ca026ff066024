// DH links and chains: closed forms against their elementary factors,
// Jacobian against finite differences of forward kinematics.
#include <catch2/catch.hpp>
#include <random>

#include "core/dh_chain.hpp"
#include "fk_finite_difference.hpp"

using namespace rrr;

TEST_CASE("a modified DH link equals Rx(alpha) Dx(a) Rz(theta) Dz(d)", "[dh]") {
  const DhLink link{-0.7, 0.25, 0.4, 0.3, JointType::kRevolute};
  for (double q : {-2.0, 0.0, 0.9}) {
    const Transform expected = screw_rx(link.alpha) * screw_dx(link.a) * screw_rz(q + link.offset) * screw_dz(link.d);
    CHECK((dh_transform(link, q, DhConvention::kModified) - expected).norm() < 1e-15);
  }
}

TEST_CASE("a standard DH link equals Rz(theta) Dz(d) Dx(a) Rx(alpha)", "[dh]") {
  const DhLink link{1.1, -0.3, 0.2, -0.5, JointType::kRevolute};
  for (double q : {-2.0, 0.0, 0.9}) {
    const Transform expected = screw_rz(q + link.offset) * screw_dz(link.d) * screw_dx(link.a) * screw_rx(link.alpha);
    CHECK((dh_transform(link, q, DhConvention::kStandard) - expected).norm() < 1e-15);
  }
}

TEST_CASE("a prismatic joint adds q to d_i and keeps theta at its offset", "[dh]") {
  const DhLink link{0.4, 0.1, 0.2, 0.6, JointType::kPrismatic};
  const Transform expected = screw_rx(0.4) * screw_dx(0.1) * screw_rz(0.6) * screw_dz(0.2 + 0.35);
  CHECK((dh_transform(link, 0.35, DhConvention::kModified) - expected).norm() < 1e-15);
}

TEST_CASE("forward kinematics multiplies the link transforms in order", "[dh]") {
  const DhChain<3> chain({{{0, 0, 0.1, 0, JointType::kRevolute},
                           {-M_PI / 2, 0.2, 0, 0, JointType::kRevolute},
                           {0, 0.3, 0.05, 0, JointType::kPrismatic}}},
                         DhConvention::kModified);
  const Eigen::Vector3d q(0.3, -0.8, 0.12);
  const auto frames = chain.forward_kinematics(q);
  CHECK(frames[0] == Transform::Identity());
  Transform T = Transform::Identity();
  for (int i = 0; i < 3; ++i) {
    T = T * dh_transform(chain.links()[i], q[i], chain.convention());
    CHECK((frames[i + 1] - T).norm() < 1e-15);
  }
}

TEMPLATE_TEST_CASE_SIG("the geometric Jacobian equals the finite-difference derivative of forward kinematics",
                       "[dh][jacobian]", ((int Convention), Convention), 0, 1) {
  const DhConvention convention = Convention == 0 ? DhConvention::kModified : DhConvention::kStandard;
  // A chain with offsets, twists, and a prismatic joint in the middle.
  const DhChain<4> chain({{{0, 0, 0.3, 0.1, JointType::kRevolute},
                           {-M_PI / 2, 0.1, 0.05, -0.2, JointType::kRevolute},
                           {M_PI / 3, 0.4, 0.1, 0.3, JointType::kPrismatic},
                           {M_PI / 2, -0.05, 0.2, 0, JointType::kRevolute}}},
                         convention);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Vector4d q;
    for (int i = 0; i < 4; ++i) q[i] = u(rng);
    const auto J = chain.geometric_jacobian(q);
    const auto J_fd = test::fk_finite_difference_jacobian(chain, q, 1e-6);
    CHECK((J - J_fd).cwiseAbs().maxCoeff() < 1e-8);
  }
}
