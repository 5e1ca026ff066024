// The ArmModel implementations (core/arm_model.hpp) beyond the rigid-body
// algorithms they wrap: the PUMA's potential energy, tool pose and payload,
// and the RRR arm's tool pose, each against a derivation of its own here
// (finite differences, the seed's chain, point-mass mechanics).
#include <catch2/catch.hpp>

#include <array>
#include <random>

#include "core/motor_inertia_arm.hpp"
#include "core/puma560.hpp"
#include "core/puma560_arm.hpp"
#include "core/robot_description.hpp"
#include "core/rotation.hpp"
#include "core/rrr_arm_model.hpp"
#include "random_chain.hpp"

using namespace rrr;

namespace {

using test::random_joints;

// Position in {0} of a point fixed at r in frame {6}, by the seed's chain.
Vector3 point_on_link6(const JointVector& q, const Vector3& r) {
  const Transform T = puma560_chain().forward_kinematics(Puma560Chain::JointVector(q))[6];
  return rotation_of(T) * r + translation_of(T);
}

// The tool's Jacobian by central differences of tip_pose alone (step h, rad):
// rows 0-2 dp/dq_i, rows 3-5 w_i from dR/dq_i R^T = [w_i]x (its skew part).
ToolJacobian tip_pose_difference_jacobian(const ArmModel& arm, const JointVector& q, double h) {
  const int n = arm.dof();
  ToolJacobian J(6, n);
  const Matrix3 R = arm.tip_pose(q).orientation.toRotationMatrix();
  for (int i = 0; i < n; ++i) {
    JointVector qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const TipPose pp = arm.tip_pose(qp), pm = arm.tip_pose(qm);
    J.block<3, 1>(0, i) = (pp.position - pm.position) / (2 * h);
    const Matrix3 W =
        (pp.orientation.toRotationMatrix() - pm.orientation.toRotationMatrix()) / (2 * h) * R.transpose();
    J.block<3, 1>(3, i) = Vector3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
  }
  return J;
}

// A 7-joint arm from a DH table with random rows and a random tool offset
// (so that o_tool is not frame {7}'s origin).
RobotDescription random_seven_joint_description(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<DhLink> links;
  std::vector<DhLinkInertia> bodies;
  for (int i = 0; i < 7; ++i) {
    links.push_back({M_PI * u(rng), 0.4 * u(rng), 0.4 * u(rng), M_PI * u(rng), JointType::kRevolute});
    DhLinkInertia b;
    b.m = 2.0;
    b.r = Vector3(0.0, 0.02, 0.1);
    b.I = Vector3(0.02, 0.02, 0.01).asDiagonal();
    bodies.push_back(b);
  }
  RobotDescription d = dh_description("random7", links, bodies);
  d.tool = Transform::Identity();
  d.tool.topLeftCorner<3, 3>() = Eigen::AngleAxisd(1.0, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  d.tool.topRightCorner<3, 1>() = Vector3(0.05, -0.1, 0.15);
  return d;
}

}  // namespace

TEST_CASE("the tool Jacobian is the derivative of tip_pose: PUMA, a random 7-joint chain, the RRR", "[kinematics]") {
  // Central differences with h = 1e-6 rad: truncation ~ h^2 |p'''| ~ 1e-12 m,
  // rounding ~ eps |p| / h ~ 1e-10. Measured worst |J - J_fd| 3.3e-10 over
  // the 4 x 20 trials; bound 1e-8 (x30). A wrong column is O(0.1).
  std::mt19937_64 rng(41);
  const auto puma = make_puma560_arm();
  const RrrArmModel rrr_arm{RrrParameters{}};
  const MotorInertiaArm puma_b(*puma, JointVector::Constant(6, 0.5));  // forwards to the PUMA's
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto seven = make_arm_model(random_seven_joint_description(rng));
    const std::array<const ArmModel*, 4> arms{puma.get(), seven.get(), &rrr_arm, &puma_b};
    for (const ArmModel* arm : arms) {
      const JointVector q = random_joints(rng, arm->dof(), 3.0);
      ToolJacobian J;
      arm->tool_jacobian(q, J);
      REQUIRE(J.rows() == 6);
      REQUIRE(J.cols() == arm->dof());
      const ToolJacobian J_fd = tip_pose_difference_jacobian(*arm, q, 1e-6);
      const double err = (J - J_fd).cwiseAbs().maxCoeff();
      worst = std::max(worst, err);
      INFO(arm->name() << " trial " << trial << "\nJ =\n" << J << "\nJ_fd =\n" << J_fd);
      CHECK(err < 1e-8);
    }
  }
  WARN("worst |J - J_fd| = " << worst);
}

TEST_CASE("the PUMA's potential energy has the gravity torques as its gradient", "[dynamics]") {
  const auto arm = make_puma560_arm();
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = random_joints(rng, 6, 2.5);
    const JointVector g = arm->gravity_terms(q);
    JointVector dU(6);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      dU[i] = (arm->potential_energy(qp) - arm->potential_energy(qm)) / (2 * h);
    }
    INFO("trial " << trial << "\ng  = " << g.transpose() << "\ndU = " << dU.transpose());
    CHECK((g - dU).norm() < 1e-7 * (1.0 + g.norm()));
  }
}

TEST_CASE("the PUMA's tool pose is frame {6} of the seed's chain", "[kinematics]") {
  const auto arm = make_puma560_arm();
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = random_joints(rng, 6, 3.0);
    const Transform T = puma560_chain().forward_kinematics(Puma560Chain::JointVector(q))[6];
    const TipPose pose = arm->tip_pose(q);
    CHECK((pose.position - translation_of(T)).norm() < 1e-14);
    CHECK((pose.orientation.toRotationMatrix() - rotation_of(T)).norm() < 1e-14);
    CHECK(std::abs(pose.orientation.norm() - 1.0) < 1e-14);
  }
}

TEST_CASE("a payload on link 6 adds J^T m g0 to g and m J^T J to M, as a point mass does", "[dynamics]") {
  // A point mass m at r in frame {6}, with p(q) its position in {0} and
  // J = dp/dq (finite differences of the chain's kinematics): it adds
  // m 9.81 J^T z0 to the holding torques and m J^T J to the mass matrix.
  const double m = 2.5;
  const Vector3 r(0.01, -0.02, 0.12);
  Puma560Options loaded;
  loaded.payload_kg = m;
  loaded.payload_com_m = r;
  const auto bare = make_puma560_arm();
  const auto arm = make_puma560_arm(loaded);
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    const JointVector q = random_joints(rng, 6, 2.5);
    Eigen::Matrix<double, 3, 6> J;
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      J.col(i) = (point_on_link6(qp, r) - point_on_link6(qm, r)) / (2 * h);
    }
    const JointVector dg = arm->gravity_terms(q) - bare->gravity_terms(q);
    const JointVector dg_point = m * 9.81 * J.transpose() * Vector3::UnitZ();
    const JointMatrix dM = arm->mass_matrix(q) - bare->mass_matrix(q);
    const JointMatrix dM_point = m * J.transpose() * J;
    INFO("trial " << trial << "\ndg = " << dg.transpose() << "\npoint: " << dg_point.transpose());
    CHECK((dg - dg_point).norm() < 1e-7);
    CHECK((dM - dM_point).norm() < 1e-7);
  }
}

TEST_CASE("a negative or non-finite payload is refused with its name", "[dynamics]") {
  Puma560Options o;
  o.payload_kg = -1.0;
  CHECK_THROWS_WITH(make_puma560_arm(o), Catch::Contains("payload mass"));
  o.payload_kg = 1.0;
  o.payload_com_m = Vector3(0, std::nan(""), 0);
  CHECK_THROWS_WITH(make_puma560_arm(o), Catch::Contains("payload position"));
}

TEST_CASE("the RRR arm's tool frame lies along the forearm and rolls with q3", "[kinematics]") {
  const RrrParameters p;
  const RrrArmModel arm(p);
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = random_joints(rng, 3, 3.0);
    const TipPose pose = arm.tip_pose(q);
    // The tip: elbow L2 (cos q1, sin q1) plus the forearm L3 (cos q2, sin q2) (q2 absolute).
    const Vector3 tip(p.L2 * std::cos(q[0]) + p.L3 * std::cos(q[1]), p.L2 * std::sin(q[0]) + p.L3 * std::sin(q[1]), 0);
    CHECK((pose.position - tip).norm() < 1e-15);
    const Matrix3 R = pose.orientation.toRotationMatrix();
    CHECK((R.col(0) - Vector3(std::cos(q[1]), std::sin(q[1]), 0)).norm() < 1e-14);  // x along the forearm
    CHECK((R - Rz(q[1]) * Rx(q[2])).norm() < 1e-14);
  }
}

TEST_CASE("a PUMA model with its link masses scaled has M and g scaled alike, the motors' inertia not", "[dynamics]") {
  // The dynamics are linear in the links' masses and inertias: scaling all of
  // them by s scales the links' M and g by s; G^2 Jm on M's diagonal stays.
  Puma560Options heavy, rigid_links, heavy_links;
  heavy.mass_scale = 1.3;
  rigid_links.motor_inertia = heavy_links.motor_inertia = false;
  heavy_links.mass_scale = 1.3;
  const auto nominal = make_puma560_arm(), scaled = make_puma560_arm(heavy);
  const auto links = make_puma560_arm(rigid_links), scaled_links = make_puma560_arm(heavy_links);
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const JointVector q = random_joints(rng, 6, 2.5);
    CHECK((scaled->gravity_terms(q) - 1.3 * nominal->gravity_terms(q)).norm() < 1e-12);
    CHECK((scaled_links->mass_matrix(q) - 1.3 * links->mass_matrix(q)).norm() < 1e-12);
    const JointMatrix motors = nominal->mass_matrix(q) - links->mass_matrix(q);
    CHECK((scaled->mass_matrix(q) - scaled_links->mass_matrix(q) - motors).norm() < 1e-12);
  }
  Puma560Options bad;
  bad.mass_scale = 0.0;
  CHECK_THROWS_WITH(make_puma560_arm(bad), Catch::Contains("mass_scale"));
}
