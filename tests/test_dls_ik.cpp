// Damped least-squares IK (controller/dls_ik.hpp): every solution is checked
// by the arm's forward kinematics at the returned q (for the PUMA also by the
// seed's DH chain and against the closed-form IK's branches), never by the
// solver's own residual; failures name what is left and the joints at a limit.
#include <catch2/catch.hpp>

#include <Eigen/SVD>
#include <random>
#include <regex>

#include "controller/dls_ik.hpp"
#include "controller/puma560_ik.hpp"
#include "core/puma560.hpp"
#include "core/puma560_arm.hpp"
#include "core/robot_description.hpp"
#include "loop/config_error.hpp"
#include "trajectory_config.hpp"  // controller/loop/src: the pose goal of an arm with no closed form

using namespace rrr;
using Catch::Contains;
using V6 = Puma560Model::JointVector;

namespace {

struct Limits {
  JointVector lo, hi;
};

Limits limits_of(const RobotDescription& d) {
  Limits l{JointVector(d.dof()), JointVector(d.dof())};
  for (int i = 0; i < d.dof(); ++i) {
    l.lo[i] = d.joints[i].q_min;
    l.hi[i] = d.joints[i].q_max;
  }
  return l;
}

// A 7-joint arm from a DH table (an anthropomorphic-ish arm, alternating
// twists) with limits +-2.8 rad on every joint.
RobotDescription seven_joint_arm() {
  std::vector<DhLink> links;
  std::vector<DhLinkInertia> bodies;
  for (int i = 0; i < 7; ++i) {
    links.push_back({(i % 2 ? -1.0 : 1.0) * M_PI / 2, i == 0 ? 0.0 : 0.05, i % 2 ? 0.0 : 0.3, 0.0,
                     JointType::kRevolute});
    DhLinkInertia b;
    b.m = 2.0;
    b.I = Vector3(0.02, 0.02, 0.01).asDiagonal();
    bodies.push_back(b);
  }
  RobotDescription d = dh_description("seven", links, bodies);
  for (auto& j : d.joints) {
    j.q_min = -2.8;
    j.q_max = 2.8;
  }
  return d;
}

Transform pose_of(const ArmModel& arm, const JointVector& q) {
  const TipPose t = arm.tip_pose(q);
  return homogeneous(t.orientation.toRotationMatrix(), t.position);
}

// Position (m) and rotation angle (rad) between two poses, by Eigen's own
// angle-axis (not the solver's orientation_error).
std::pair<double, double> pose_distance(const Transform& a, const Transform& b) {
  const double dp = (translation_of(a) - translation_of(b)).norm();
  const double da = Eigen::AngleAxisd(rotation_of(a).transpose() * rotation_of(b)).angle();
  return {dp, std::abs(da)};
}

bool within(const JointVector& q, const Limits& l) {
  for (int i = 0; i < q.size(); ++i) {
    if (q[i] < l.lo[i] || q[i] > l.hi[i]) return false;
  }
  return true;
}

JointVector random_within(std::mt19937_64& rng, const Limits& l, double margin) {
  JointVector q(l.lo.size());
  for (int i = 0; i < q.size(); ++i) {
    std::uniform_real_distribution<double> u(l.lo[i] + margin, l.hi[i] - margin);
    q[i] = u(rng);
  }
  return q;
}

JointVector nearby(std::mt19937_64& rng, const JointVector& q, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  JointVector s = q;
  for (int i = 0; i < s.size(); ++i) s[i] += u(rng);
  return s;
}

double angle_distance(const V6& a, const V6& b) {
  double worst = 0;
  for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(std::remainder(a[j] - b[j], 2 * M_PI)));
  return worst;
}

}  // namespace

TEST_CASE("DLS reaches random reachable poses of the PUMA and a 7-joint chain to 1e-9 from a nearby seed",
          "[controller][ik]") {
  // Seeds within 0.3 rad of q* per joint; targets 0.05 rad inside the limits.
  // Measured: worst 1.5e-11 m / 9.6e-11 rad (the solver stops below its
  // 1e-10 tolerances), at most 13 iterations (PUMA) and 10 (chain) over 2 x 100.
  std::mt19937_64 rng(7);
  const RobotDescription descriptions[] = {puma560_description(), seven_joint_arm()};
  for (const RobotDescription& d : descriptions) {
    const auto arm = make_arm_model(d);
    const Limits lim = limits_of(d);
    double worst_p = 0, worst_o = 0;
    int most_iterations = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const JointVector q_star = random_within(rng, lim, 0.05);
      const Transform target = pose_of(*arm, q_star);
      const DlsIkResult r = dls_inverse_kinematics(*arm, target, nearby(rng, q_star, 0.3), lim.lo, lim.hi);
      INFO(d.name << " trial " << trial << " q* = " << q_star.transpose() << "\n" << r.error);
      REQUIRE(r.converged);
      CHECK(within(r.q, lim));
      const auto [dp, da] = pose_distance(pose_of(*arm, r.q), target);
      CHECK(dp < 1e-9);
      CHECK(da < 1e-9);
      worst_p = std::max(worst_p, dp);
      worst_o = std::max(worst_o, da);
      most_iterations = std::max(most_iterations, r.iterations);
    }
    WARN(d.name << ": worst " << worst_p << " m, " << worst_o << " rad, " << most_iterations << " iterations");
  }
}

TEST_CASE("the PUMA's DLS solution is one of the closed-form IK's branches, and the seed's chain agrees",
          "[controller][ik]") {
  // From seeds up to 0.6 rad away the solver may land on any branch; the
  // closed form lists them all. Measured: nearest branch within 4.7e-11 rad;
  // bound 1e-7: a 1e-10 pose error moves q by up to 1e-10 / sigma_min, and
  // sigma_min is ~1e-2 or more for |sin q5| >= 1e-2.
  std::mt19937_64 rng(8);
  const auto arm = make_puma560_arm();
  const Limits lim = limits_of(puma560_description());
  const Puma560Chain chain = puma560_chain();
  double worst_branch = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q_star = random_within(rng, lim, 0.05);
    if (std::abs(std::sin(q_star[4])) < 1e-2) continue;  // at the wrist singularity only q4 + q6 is fixed
    const Transform target = chain.forward_kinematics(V6(q_star)).back();
    const DlsIkResult r = dls_inverse_kinematics(*arm, target, nearby(rng, q_star, 0.6), lim.lo, lim.hi);
    INFO("trial " << trial << "\n" << r.error);
    REQUIRE(r.converged);
    const auto [dp, da] = pose_distance(chain.forward_kinematics(V6(r.q)).back(), target);
    CHECK(dp < 1e-9);
    CHECK(da < 1e-9);
    const Puma560IkSolutions s = puma560_inverse_kinematics(target, V6(r.q));
    REQUIRE(s.count > 0);
    double nearest = 1e9;
    for (int k = 0; k < s.count; ++k) nearest = std::min(nearest, angle_distance(s.q[k], V6(r.q)));
    CHECK(nearest < 1e-7);
    worst_branch = std::max(worst_branch, nearest);
  }
  WARN("farthest DLS solution from its nearest closed-form branch: " << worst_branch << " rad");
}

TEST_CASE("a target out of reach fails, saying how far the tool is left", "[controller][ik]") {
  // The PUMA reaches at most |d2 + d3| + a2 + |a3| + d4 = 0.150 + 0.4318 + 0.0203 + 0.4331 < 1.04 m from
  // the shoulder axis origin; the target is 3 m away, so >= 1.96 m must be left.
  const auto arm = make_puma560_arm();
  const Limits lim = limits_of(puma560_description());
  const Transform target = homogeneous(Matrix3::Identity(), Vector3(2.0, 2.0, 1.0));
  const DlsIkResult r = dls_inverse_kinematics(*arm, target, JointVector::Constant(6, 0.1), lim.lo, lim.hi);
  INFO(r.error);
  CHECK_FALSE(r.converged);
  CHECK(within(r.q, lim));
  CHECK(r.position_error > 1.96);
  CHECK_THAT(r.error, Contains("unreachable or singular"));
  // The message states the distance left, the same as the tool's distance at the returned q.
  std::smatch m;
  REQUIRE(std::regex_search(r.error, m, std::regex("still ([0-9.e+-]+) m and ([0-9.e+-]+) rad")));
  const double left = std::stod(m[1]);
  CHECK(std::abs(left - (translation_of(target) - arm->tip_pose(r.q).position).norm()) < 1e-4 * left);
}

TEST_CASE("a target reachable only beyond a joint limit fails naming the joint, and q stays within the limits",
          "[controller][ik]") {
  // Limits of +-0.3 rad about q*, except joint k's, which starts 0.2 rad
  // above q*_k: the pose of q* has no closed-form branch inside these limits
  // (checked below), so the solver must stop with joint k at its q_min.
  std::mt19937_64 rng(9);
  const auto arm = make_puma560_arm();
  const Limits wide = limits_of(puma560_description());
  for (int trial = 0; trial < 12; ++trial) {
    const int k = trial % 6;
    const JointVector q_star = random_within(rng, wide, 1.0);
    if (std::abs(std::sin(q_star[4])) < 0.2) continue;
    Limits lim{q_star.array() - 0.3, q_star.array() + 0.3};
    lim.lo[k] = q_star[k] + 0.2;
    lim.hi[k] = q_star[k] + 0.8;
    const Transform target = pose_of(*arm, q_star);
    const Puma560IkSolutions s = puma560_inverse_kinematics(target, V6(q_star));
    REQUIRE(s.count > 0);
    for (int b = 0; b < s.count; ++b) {
      JointVector qb(s.q[b]);
      for (int i = 0; i < 6; ++i) qb[i] = q_star[i] + std::remainder(qb[i] - q_star[i], 2 * M_PI);
      REQUIRE_FALSE(within(qb, lim));
    }
    const DlsIkResult r = dls_inverse_kinematics(*arm, target, q_star, lim.lo, lim.hi);
    INFO("trial " << trial << " joint " << k + 1 << "\n" << r.error);
    CHECK_FALSE(r.converged);
    CHECK(within(r.q, lim));
    CHECK(std::abs(r.q[k] - lim.lo[k]) < 1e-12);
    CHECK_THAT(r.error, Contains("joint " + std::to_string(k + 1) + " (q_min"));
  }
}

TEST_CASE("from the singular stretched PUMA (q = 0) the damped step still converges", "[controller][ik]") {
  const auto arm = make_puma560_arm();
  const Limits lim = limits_of(puma560_description());
  const JointVector q0 = JointVector::Zero(6);
  ToolJacobian J;
  arm->tool_jacobian(q0, J);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(J)};
  INFO("singular values at q = 0: " << svd.singularValues().transpose());
  REQUIRE(svd.singularValues()[5] < 1e-12);  // q5 = 0: axes 4 and 6 aligned
  // Measured: at most 10 iterations over the 20 targets up to 0.8 rad per joint away.
  std::mt19937_64 rng(10);
  int most_iterations = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q_star = nearby(rng, q0, 0.8);
    const Transform target = pose_of(*arm, q_star);
    const DlsIkResult r = dls_inverse_kinematics(*arm, target, q0, lim.lo, lim.hi);
    INFO("trial " << trial << " q* = " << q_star.transpose() << "\n" << r.error);
    REQUIRE(r.converged);
    CHECK(within(r.q, lim));
    const auto [dp, da] = pose_distance(pose_of(*arm, r.q), target);
    CHECK(dp < 1e-9);
    CHECK(da < 1e-9);
    most_iterations = std::max(most_iterations, r.iterations);
  }
  WARN("from q = 0: at most " << most_iterations << " iterations");
}

TEST_CASE("a pose goal of an arm with no closed form is solved by DLS from the previous waypoint, or names the waypoint",
          "[controller][ik]") {
  const RobotDescription d = seven_joint_arm();
  const auto arm = make_arm_model(d);
  const Limits lim = limits_of(d);
  JointVector q_star(7);
  q_star << 0.4, -0.6, 0.3, 1.1, -0.2, 0.7, 0.5;
  const Transform target = pose_of(*arm, q_star);
  const JointVector q_before = q_star + JointVector::Constant(7, 0.2);
  const JointVector q = config::dls_pose_goal(target, "trajectory[2]", *arm, lim.lo, lim.hi, q_before);
  const auto [dp, da] = pose_distance(pose_of(*arm, q), target);
  CHECK(dp < 1e-9);
  CHECK(da < 1e-9);
  CHECK(within(q, lim));
  // Out of reach (the arm spans at most 7 x 0.35 m): a ConfigError naming the waypoint and the solver's failure.
  const Transform far = homogeneous(Matrix3::Identity(), Vector3(3.0, 0.0, 0.5));
  CHECK_THROWS_AS(config::dls_pose_goal(far, "trajectory[2]", *arm, lim.lo, lim.hi, q_before), ConfigError);
  CHECK_THROWS_WITH(config::dls_pose_goal(far, "trajectory[2]", *arm, lim.lo, lim.hi, q_before),
                    Contains("trajectory[2].pose: ") && Contains("unreachable or singular: the tool is still"));
  // Limits in the wrong order reach the solver before the schema checks them: still a ConfigError.
  CHECK_THROWS_WITH(config::dls_pose_goal(target, "trajectory[0]", *arm, lim.hi, lim.lo, q_before),
                    Contains("trajectory[0].pose: ") && Contains("joint 1"));
}
