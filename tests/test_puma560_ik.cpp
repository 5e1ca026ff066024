// PUMA 560 closed-form inverse kinematics: every branch reproduces the pose
// through forward kinematics (an independent computation: the DH chain), the
// original joints are among the branches, near the singularities too;
// unreachable and out-of-limit goals are rejected with the reason.
#include <catch2/catch.hpp>

#include <random>

#include "controller/puma560_ik.hpp"
#include "core/puma560.hpp"

using namespace rrr;
using V6 = Puma560Model::JointVector;

namespace {

double pose_error(const Transform& a, const Transform& b) { return (a - b).cwiseAbs().maxCoeff(); }

double angle_distance(const V6& a, const V6& b) {
  double worst = 0;
  for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(std::remainder(a[j] - b[j], 2 * M_PI)));
  return worst;
}

// All branches for the pose of q (expected_count < 0: any number); returns
// how far the nearest branch is from q.
double check_round_trip(const V6& q, int expected_count) {
  const auto chain = puma560_chain();
  const Transform pose = chain.forward_kinematics(q).back();
  const Puma560IkSolutions s = puma560_inverse_kinematics(pose, q);
  INFO("q = " << q.transpose() << "; " << s.error);
  if (expected_count > 0) {
    REQUIRE(s.count == expected_count);
  } else {
    REQUIRE(s.count >= 1);
  }
  double nearest = 1e9;
  for (int k = 0; k < s.count; ++k) {
    INFO("branch " << k << ": " << s.q[k].transpose());
    CHECK(pose_error(chain.forward_kinematics(s.q[k]).back(), pose) < 1e-9);
    nearest = std::min(nearest, angle_distance(s.q[k], q));
  }
  return nearest;
}

}  // namespace

TEST_CASE("every one of the 8 branches reproduces the pose, and the original joints are among them", "[controller][ik]") {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int trial = 0; trial < 500; ++trial) {
    V6 q;
    for (int j = 0; j < 6; ++j) q[j] = u(rng);
    if (std::abs(std::sin(q[4])) < 1e-3) continue;  // the wrist singularity has its own test
    CHECK(check_round_trip(q, 8) < 1e-7);
  }
}

TEST_CASE("near the singularities the branches still reproduce the pose", "[controller][ik]") {
  V6 q;
  // Wrist: q5 = 0 exactly. That branch gives one solution, with q4 kept from
  // the hint (0.7), so the same joints come back; the other shoulder and
  // elbow branches have their wrists elsewhere and two solutions each (7).
  q << 0.3, -0.4, 0.5, 0.7, 0.0, -0.2;
  CHECK(check_round_trip(q, 7) < 1e-9);
  q[4] = 1e-7;
  check_round_trip(q, 8);
  // Elbow stretched: q3 + phi = pi / 2 puts K at its bound (both elbows meet).
  const Puma560Chain chain = puma560_chain();
  const auto& L = chain.links();
  const double phi = std::atan2(L[3].a, L[3].d);
  q << 0.3, -0.4, M_PI / 2 - phi, 0.7, 0.6, -0.2;
  CHECK(check_round_trip(q, 8) < 1e-6);
  // Shoulder: the wrist centre on the cylinder of radius |d2 + d3| about the
  // base axis, where both shoulder branches meet. In frame {1} its x is
  // c2 u - s2 v (u, v as in puma560_ik.hpp), zero for q2 = atan2(u, v); 1e-6
  // rad more keeps it just outside.
  const double q3 = 0.1, u = L[2].a + L[3].a * std::cos(q3) + L[3].d * std::sin(q3);
  const double v = L[3].a * std::sin(q3) - L[3].d * std::cos(q3);
  q << 0.2, std::atan2(u, v) + 1e-6, q3, 0.3, 0.8, 0.4;
  CHECK(check_round_trip(q, 8) < 1e-5);
}

TEST_CASE("an unreachable pose and an out-of-limits goal are rejected with the reason, never clamped", "[controller][ik]") {
  Transform far = Transform::Identity();
  far.topRightCorner<3, 1>() = Vector3(2.0, 0.0, 0.0);  // beyond the 0.86 m reach
  const Puma560IkSolutions s = puma560_inverse_kinematics(far, V6::Zero());
  CHECK(s.count == 0);
  CHECK(s.error.find("unreachable") != std::string::npos);
  Transform inside = Transform::Identity();
  inside.topRightCorner<3, 1>() = Vector3(0.01, 0.0, 0.3);  // inside the shoulder-offset cylinder
  CHECK(puma560_inverse_kinematics(inside, V6::Zero()).error.find("shoulder offset") != std::string::npos);

  const auto limits = puma560_joint_limits();
  V6 q;
  q << 0.3, 0.4, -0.5, 0.2, 0.6, 0.1;
  const Transform pose = puma560_chain().forward_kinematics(q).back();
  const Puma560IkResult r = puma560_nearest_solution(pose, q + V6::Constant(0.01), limits);
  REQUIRE(r.q);
  CHECK(angle_distance(*r.q, q) < 1e-7);  // the branch nearest the current joints
  CHECK((*r.q - q).cwiseAbs().maxCoeff() < 1e-7);
  // Limits that exclude joint 5's every branch (|q5| = 0.6 rad either way).
  auto tight = limits;
  tight[0][4] = -0.1;
  tight[1][4] = 0.1;
  const Puma560IkResult none = puma560_nearest_solution(pose, q, tight);
  CHECK_FALSE(none.q);
  CHECK(none.error.find("out of limits") != std::string::npos);
  CHECK(none.error.find("joint 5") != std::string::npos);
}

TEST_CASE("the nearest solution takes the whole turn of an angle nearest the current one, or the one the limits allow",
          "[controller][ik]") {
  // The branches come in (-pi, pi]; joint 6 may turn +-266 deg and joint 3
  // from -225 to 45 deg, so the same pose has joints a whole turn away.
  const auto limits = puma560_joint_limits();
  const auto chain = puma560_chain();
  V6 q;
  q << 0.3, 0.4, -0.5, 0.2, 0.6, 2.5;
  const Transform pose = chain.forward_kinematics(q).back();
  // Current joint 6 at 2.5 - 2 pi + 0.01: the equivalent q6 - 2 pi is 0.01
  // away, q6 itself 6.27; both inside the limits.
  V6 current = q;
  current[5] = 2.5 - 2 * M_PI + 0.01;
  Puma560IkResult r = puma560_nearest_solution(pose, current, limits);
  REQUIRE(r.q);
  INFO("chosen " << r.q->transpose());
  CHECK((*r.q).head<5>().isApprox(q.head<5>(), 1e-7));
  CHECK((*r.q)[5] == Approx(2.5 - 2 * M_PI).margin(1e-7));
  CHECK(pose_error(chain.forward_kinematics(*r.q).back(), pose) < 1e-9);
  // The mirror image: q6 = -2.5 with the current one at -2.5 + 2 pi - 0.01
  // takes q6 + 2 pi.
  q[5] = -2.5;
  const Transform mirrored = chain.forward_kinematics(q).back();
  current[5] = -2.5 + 2 * M_PI - 0.01;
  r = puma560_nearest_solution(mirrored, current, limits);
  REQUIRE(r.q);
  INFO("chosen " << r.q->transpose());
  CHECK((*r.q).head<5>().isApprox(q.head<5>(), 1e-7));
  CHECK((*r.q)[5] == Approx(-2.5 + 2 * M_PI).margin(1e-7));
  // Joint 3 at -3.5 rad (-200.5 deg): its branch comes back as -3.5 + 2 pi =
  // 2.78 rad, above the 45 deg limit; only -3.5 itself is inside, though the
  // current joints (0) are nearer 2.78.
  q << 0.3, 0.4, -3.5, 0.2, 0.6, 0.1;
  const Transform pose3 = chain.forward_kinematics(q).back();
  current = q;
  current[2] = 0.0;
  r = puma560_nearest_solution(pose3, current, limits);
  REQUIRE(r.q);
  INFO("chosen " << r.q->transpose());
  CHECK((*r.q).isApprox(q, 1e-7));
  CHECK((*r.q)[2] == Approx(-3.5).margin(1e-7));
}

TEST_CASE("when the nearest branch is outside the limits a farther one within them is chosen", "[controller][ik]") {
  // The wrist's other branch reaches the same pose: (q4 +- pi, -q5, q6 +- pi),
  // since Ry(pi) Rz(-q5) Ry(pi) = Rz(q5) in W = Ry(-q4) Rz(q5) Ry(-q6)
  // (puma560_ik.hpp). With joint 5 limited to [-1.0, 0.3] rad its own branch
  // (q5 = 0.6) is out, the flipped one (q5 = -0.6) in; joint 4's only
  // equivalent inside [-110, 170] deg is 1.5 - pi, and the current q6 + 0.2
  // makes q6 + pi the nearer of joint 6's two.
  auto limits = puma560_joint_limits();
  limits[0][4] = -1.0;
  limits[1][4] = 0.3;
  const auto chain = puma560_chain();
  V6 q;
  q << 0.3, 0.4, -0.5, 1.5, 0.6, 0.3;
  const Transform pose = chain.forward_kinematics(q).back();
  V6 current = q;
  current[5] += 0.2;
  V6 flipped = q;
  flipped[3] = 1.5 - M_PI;
  flipped[4] = -0.6;
  flipped[5] = 0.3 + M_PI;
  REQUIRE(pose_error(chain.forward_kinematics(flipped).back(), pose) < 1e-12);  // the identity above
  const Puma560IkResult r = puma560_nearest_solution(pose, current, limits);
  REQUIRE(r.q);
  INFO("chosen " << r.q->transpose());
  CHECK((*r.q).isApprox(flipped, 1e-7));
  for (int j = 0; j < 6; ++j) {
    CHECK((*r.q)[j] >= limits[0][j]);
    CHECK((*r.q)[j] <= limits[1][j]);
  }
  // The limits as shipped: the nearest branch, q itself, wins.
  const Puma560IkResult free = puma560_nearest_solution(pose, current, puma560_joint_limits());
  REQUIRE(free.q);
  CHECK((*free.q).isApprox(q, 1e-7));
}
