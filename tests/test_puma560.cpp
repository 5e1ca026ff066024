// PUMA 560 (Armstrong's modified DH table from the seed) at hand-checked poses.
#include <catch2/catch.hpp>
#include <random>

#include "core/puma560.hpp"
#include "fk_finite_difference.hpp"

using namespace rrr;
using Q = Puma560Chain::JointVector;

namespace {
double deg(double d) { return d * M_PI / 180.0; }
}  // namespace

TEST_CASE("PUMA 560 table is stored in SI units", "[puma560]") {
  const auto chain = puma560_chain();
  const auto& L = chain.links();
  CHECK(L[1].alpha == Approx(-M_PI / 2));
  CHECK(L[1].d == Approx(0.2435));
  CHECK(L[2].a == Approx(0.4318));
  CHECK(L[2].d == Approx(-0.0934));
  CHECK(L[3].alpha == Approx(M_PI / 2));
  CHECK(L[3].a == Approx(-0.0203));
  CHECK(L[3].d == Approx(0.4331));
  CHECK(puma560_chain().convention() == DhConvention::kModified);
}

TEST_CASE("PUMA 560 forward kinematics at the zero pose", "[puma560]") {
  // By hand, all theta = 0, R0_2 = Rx(-90) maps (x,y,z) -> (x, z, -y):
  //   o2 = Rx(-90) (0,0,d2)                 = (0, 0.2435, 0)
  //   o3 = o2 + R0_2 (a2, 0, d3)            = (0.4318, 0.2435 - 0.0934, 0) = (0.4318, 0.1501, 0)
  //   o4 = o3 + R0_3 [(a3,0,0) + Rx(90)(0,0,d4)] = o3 + Rx(-90)(-0.0203, -0.4331, 0)
  //      = (0.4318 - 0.0203, 0.1501, 0.4331) = (0.4115, 0.1501, 0.4331)
  //   o5 = o6 = o4; R0_6 = Rx(-90) Rx(90) Rx(-90) Rx(90) = I.
  const auto frames = puma560_chain().forward_kinematics(Q::Zero());
  CHECK((translation_of(frames[2]) - Vector3(0, 0.2435, 0)).norm() < 1e-12);
  CHECK((translation_of(frames[3]) - Vector3(0.4318, 0.1501, 0)).norm() < 1e-12);
  CHECK((translation_of(frames[4]) - Vector3(0.4115, 0.1501, 0.4331)).norm() < 1e-12);
  CHECK((translation_of(frames[6]) - Vector3(0.4115, 0.1501, 0.4331)).norm() < 1e-12);
  CHECK((rotation_of(frames[6]) - Matrix3::Identity()).norm() < 1e-12);
}

TEST_CASE("PUMA 560 forward kinematics with the waist turned 90 degrees", "[puma560]") {
  // q1 = 90 deg rotates the whole zero-pose arm about z0:
  //   (x, y, z) -> (-y, x, z): tip (0.4115, 0.1501, 0.4331) -> (-0.1501, 0.4115, 0.4331), R0_6 = Rz(90).
  Q q = Q::Zero();
  q[0] = deg(90);
  const Transform T = puma560_chain().forward_kinematics(q)[6];
  CHECK((translation_of(T) - Vector3(-0.1501, 0.4115, 0.4331)).norm() < 1e-12);
  CHECK((rotation_of(T) - Rz(deg(90))).norm() < 1e-12);
}

TEST_CASE("PUMA 560 forward kinematics with the shoulder at -90 degrees", "[puma560]") {
  // q2 = -90 deg. R0_2 = Rx(-90) Rz(-90): Rz(-90) maps (x,y,z) -> (y,-x,z), then Rx(-90) -> (x, z, -y).
  //   o3 = o2 + R0_2 (0.4318, 0, -0.0934) = (0,0.2435,0) + Rx(-90)(0, -0.4318, -0.0934)
  //      = (0, 0.2435 - 0.0934, 0.4318) = (0, 0.1501, 0.4318)            (upper arm vertical)
  //   o4 = o3 + R0_3 (-0.0203, -0.4331, 0) = o3 + Rx(-90)(-0.4331, 0.0203, 0)
  //      = o3 + (-0.4331, 0, -0.0203) = (-0.4331, 0.1501, 0.4115)        (forearm along -x)
  Q q = Q::Zero();
  q[1] = deg(-90);
  const auto frames = puma560_chain().forward_kinematics(q);
  CHECK((translation_of(frames[3]) - Vector3(0, 0.1501, 0.4318)).norm() < 1e-12);
  CHECK((translation_of(frames[6]) - Vector3(-0.4331, 0.1501, 0.4115)).norm() < 1e-12);
}

TEST_CASE("PUMA 560 wrist joints move no frame origin (spherical wrist)", "[puma560]") {
  Q q;
  q << 0.3, -0.4, 0.5, 0, 0, 0;
  const Vector3 o6 = translation_of(puma560_chain().forward_kinematics(q)[6]);
  q.tail<3>() << 1.0, -2.0, 0.7;
  CHECK((translation_of(puma560_chain().forward_kinematics(q)[6]) - o6).norm() < 1e-14);
}

TEST_CASE("PUMA 560 Jacobian equals finite differences at random poses", "[puma560][jacobian]") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  const auto chain = puma560_chain();
  for (int trial = 0; trial < 100; ++trial) {
    Q q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    CHECK((chain.geometric_jacobian(q) - test::fk_finite_difference_jacobian(chain, q, 1e-6)).cwiseAbs().maxCoeff() <
          1e-8);
  }
}
