// The arm as data (core/robot_description.hpp): the modified-DH placement
// against Craig's closed form, the shipped descriptions against the models
// they replace, the frame origins against the arms' geometry, and every
// validation error naming what is wrong.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>

#include "core/puma560_arm.hpp"
#include "core/robot_description.hpp"
#include "core/rrr_arm_model.hpp"
#include "random_chain.hpp"

using namespace rrr;
using Catch::Contains;

namespace {

using test::random_joints;

// A 7-joint description from a DH table with plausible bodies.
RobotDescription seven_joint_arm() {
  std::vector<DhLink> links;
  std::vector<DhLinkInertia> bodies;
  for (int i = 0; i < 7; ++i) {
    links.push_back({(i % 2 ? -1.0 : 1.0) * M_PI / 2, i == 0 ? 0.0 : 0.05, 0.3, 0.0, JointType::kRevolute});
    DhLinkInertia b;
    b.m = 3.0 - 0.3 * i;
    b.r = Vector3(0.0, 0.02, 0.1);
    b.I = Vector3(0.02, 0.02, 0.01).asDiagonal();
    bodies.push_back(b);
  }
  return dh_description("seven", links, bodies);
}

}  // namespace

TEST_CASE("a modified-DH row as a placement then Rz(q) is Craig's link transform", "[kinematics]") {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const DhLink l{u(rng), u(rng), u(rng), u(rng), JointType::kRevolute};
    const double q = u(rng);
    const JointPlacement x = placement_from_modified_dh(l);
    Transform T = Transform::Identity();
    T.topLeftCorner<3, 3>() = x.E * Eigen::AngleAxisd(q, Vector3::UnitZ()).toRotationMatrix();
    T.topRightCorner<3, 1>() = x.p;
    CHECK((T - dh_transform(l, q, DhConvention::kModified)).cwiseAbs().maxCoeff() < 1e-14);
  }
}

TEST_CASE("the PUMA's description gives the PUMA's model, torques bit for bit", "[dynamics]") {
  const auto from_description = make_arm_model(puma560_description());
  const auto reference = make_puma560_arm();
  CHECK(std::string(from_description->name()) == "puma560");
  std::mt19937_64 rng(37);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = random_joints(rng, 6, M_PI), qd = random_joints(rng, 6, 2), qdd = random_joints(rng, 6, 5);
    CHECK(from_description->inverse_dynamics(q, qd, qdd) == reference->inverse_dynamics(q, qd, qdd));
    CHECK(from_description->mass_matrix(q) == reference->mass_matrix(q));
  }
  const RobotDescription d = puma560_description();
  // Armstrong, Khatib and Burdick's Table 7 torque of joint 2, and the qlim of joint 2 (-45..225 deg).
  CHECK(d.joints[1].tau_max == 186.4);
  CHECK(d.joints[1].q_min == Approx(-45 * M_PI / 180).epsilon(1e-15));
  CHECK(d.joints[1].q_max == Approx(225 * M_PI / 180).epsilon(1e-15));
}

TEST_CASE("the RRR's description is its closed form, with the shipped limits", "[dynamics]") {
  const RrrParameters p;
  const auto arm = make_arm_model(rrr_description(p));
  CHECK(std::string(arm->name()) == "rrr");
  REQUIRE(dynamic_cast<const RrrArmModel*>(arm.get()) != nullptr);
  const RobotDescription d = rrr_description(p);
  CHECK(d.joints[0].q_max == 3.2);
  CHECK(d.joints[2].qd_max == 30.0);
  CHECK(d.joints[1].tau_max == 10.0);
}

TEST_CASE("frame origins: the PUMA's at q = 0 from its table, the RRR's from its lengths, the tool last",
          "[kinematics]") {
  // PUMA at q = 0, typed from the DH table (mm): {2} is d2 = 243.5 along y0
  // (alpha1 = -90 deg turns z2 onto -y0... and d along z2 lands on +y0), {3}
  // adds a2 = 431.8 along x and d3 = -93.4 along y, {4} adds a3 = -20.3
  // along x and d4 = 433.1 up; {5}, {6} and the tool share {4}'s origin.
  const auto puma = make_arm_model(puma560_description());
  const FrameOrigins f = puma->frame_origins(JointVector::Zero(6));
  REQUIRE(f.count == 8);
  const Vector3 expected[8] = {{0, 0, 0},           {0, 0, 0},           {0, 0.2435, 0},      {0.4318, 0.1501, 0},
                               {0.4115, 0.1501, 0.4331}, {0.4115, 0.1501, 0.4331}, {0.4115, 0.1501, 0.4331},
                               {0.4115, 0.1501, 0.4331}};
  for (int i = 0; i < 8; ++i) {
    INFO("point " << i << ": " << f.p[i].transpose());
    CHECK((f.p[i] - expected[i]).norm() < 1e-12);
  }
  // Anywhere, the last point is the tool pose's position.
  std::mt19937_64 rng(41);
  const JointVector q = random_joints(rng, 6, M_PI);
  CHECK((puma->frame_origins(q).p[7] - puma->tip_pose(q).position).norm() < 1e-15);

  const RrrParameters p;  // L2 = 0.4, L3 = 0.35
  const auto rrr = make_arm_model(rrr_description(p));
  const JointVector qr = Vector3(0.3, 1.1, 0.5);
  const FrameOrigins r = rrr->frame_origins(qr);
  REQUIRE(r.count == 3);
  CHECK(r.p[0].norm() == 0.0);
  CHECK((r.p[1] - Vector3(0.4 * std::cos(0.3), 0.4 * std::sin(0.3), 0)).norm() < 1e-15);
  CHECK((r.p[2] - Vector3(0.4 * std::cos(0.3) + 0.35 * std::cos(1.1), 0.4 * std::sin(0.3) + 0.35 * std::sin(1.1), 0))
            .norm() < 1e-15);
}

TEST_CASE("a 7-joint description builds a 7-joint model whose tool is its last frame", "[dynamics]") {
  const auto arm = make_arm_model(seven_joint_arm());
  REQUIRE(arm->dof() == 7);
  std::mt19937_64 rng(43);
  const JointVector q = random_joints(rng, 7, M_PI), qd = random_joints(rng, 7, 1), qdd = random_joints(rng, 7, 3);
  const JointVector tau = arm->inverse_dynamics(q, qd, qdd);
  CHECK((arm->forward_dynamics(q, qd, tau) - qdd).cwiseAbs().maxCoeff() < 1e-10);
  const FrameOrigins f = arm->frame_origins(q);
  CHECK(f.count == 9);
  CHECK((f.p[8] - arm->tip_pose(q).position).norm() < 1e-15);
}

TEST_CASE("a tool transform moves and turns the tool pose by ^N T_tool", "[kinematics]") {
  RobotDescription d = seven_joint_arm();
  const auto plain = make_arm_model(d);
  d.tool.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.7, Vector3::UnitX()).toRotationMatrix();
  d.tool.topRightCorner<3, 1>() = Vector3(0.0, 0.0, 0.1);
  const auto tooled = make_arm_model(d);
  const JointVector q = JointVector::Constant(7, 0.2);
  const TipPose a = plain->tip_pose(q), b = tooled->tip_pose(q);
  const Matrix3 Ra = a.orientation.toRotationMatrix();
  // 0.1 m along the last frame's z, and a turn of 0.7 rad about its x.
  CHECK((b.position - (a.position + 0.1 * Ra.col(2))).norm() < 1e-15);
  CHECK((b.orientation.toRotationMatrix() - Ra * Eigen::AngleAxisd(0.7, Vector3::UnitX()).toRotationMatrix())
            .cwiseAbs()
            .maxCoeff() < 1e-14);
  // The drawn tool point is the tool's origin, not the last frame's.
  const FrameOrigins f = tooled->frame_origins(q);
  CHECK((f.p[f.count - 1] - b.position).norm() < 1e-15);
}

TEST_CASE("a one-link pendulum from a DH table holds against m g l cos(q) under the description's gravity",
          "[dynamics]") {
  // Joint axis z0 horizontal, gravity -9.81 along y0, a 2 kg point-like link
  // with its centre 0.5 m along x1: g(q) = m g l cos q, M = I_zz + m l^2.
  DhLinkInertia b;
  b.m = 2.0;
  b.r = Vector3(0.5, 0, 0);
  b.I = Vector3(0.01, 0.01, 0.02).asDiagonal();
  RobotDescription d = dh_description("pendulum", {{0, 0, 0, 0, JointType::kRevolute}}, {b});
  d.gravity = Vector3(0, -9.81, 0);
  const auto arm = make_arm_model(d);
  for (double q : {-1.0, 0.0, 0.4, 2.5}) {
    const JointVector qv = JointVector::Constant(1, q);
    CHECK(arm->gravity_terms(qv)[0] == Approx(2.0 * 9.81 * 0.5 * std::cos(q)).epsilon(1e-14));
    CHECK(arm->mass_matrix(qv)(0, 0) == Approx(0.02 + 2.0 * 0.25).epsilon(1e-14));
  }
}

TEST_CASE("an invalid description is refused, naming the joint and the rule", "[dynamics]") {
  auto refused = [](const RobotDescription& d) {
    const auto err = validate(d);
    std::string via_model;
    try {
      make_arm_model(d);
    } catch (const std::invalid_argument& e) {
      via_model = e.what();
    }
    CHECK(err.has_value());
    CHECK(via_model == err.value_or("(accepted)"));
    return err.value_or("(accepted)");
  };
  CHECK(!validate(seven_joint_arm()));
  {
    RobotDescription d = seven_joint_arm();
    d.joints.push_back(d.joints.back());
    d.bodies.push_back(d.bodies.back());
    CHECK_THAT(refused(d), Contains("8 joints") && Contains("1..7"));
    d.joints.clear();
    d.bodies.clear();
    CHECK_THAT(refused(d), Contains("0 joints"));
  }
  {
    RobotDescription d = seven_joint_arm();
    d.bodies.pop_back();
    CHECK_THAT(refused(d), Contains("6 bodies for 7 joints"));
  }
  {
    RobotDescription d = seven_joint_arm();
    d.bodies[3].I(0, 0) = -0.01;
    CHECK_THAT(refused(d), Contains("joint 4 (\"joint4\")") && Contains("not positive semi-definite"));
  }
  {
    RobotDescription d = seven_joint_arm();
    d.bodies[2].I = Vector3(0.01, 0.01, 0.05).asDiagonal();  // 0.05 > 0.01 + 0.01: no rigid body has it
    CHECK_THAT(refused(d), Contains("joint 3") && Contains("not physical"));
  }
  {
    RobotDescription d = seven_joint_arm();
    d.bodies[1].m = -1.0;
    CHECK_THAT(refused(d), Contains("joint 2") && Contains("mass"));
  }
  {
    RobotDescription d = seven_joint_arm();
    d.joints[5].placement.E(0, 0) = 2.0;
    CHECK_THAT(refused(d), Contains("joint 6") && Contains("proper rotation"));
  }
  {
    RobotDescription d = seven_joint_arm();
    d.joints[0].q_min = 1.0;
    d.joints[0].q_max = -1.0;
    CHECK_THAT(refused(d), Contains("joint 1") && Contains("q_min < q_max"));
    d = seven_joint_arm();
    d.joints[6].tau_max = std::nan("");
    CHECK_THAT(refused(d), Contains("joint 7") && Contains("effort limit"));
  }
}

TEST_CASE("a joint that moves no inertia is refused: M is singular", "[dynamics]") {
  // A 2-joint arm whose second joint's body is a point mass on its axis.
  std::vector<DhLink> links{{0, 0, 0, 0, JointType::kRevolute}, {0, 0.5, 0, 0, JointType::kRevolute}};
  std::vector<DhLinkInertia> bodies(2);
  bodies[0].m = 1.0;
  bodies[0].r = Vector3(0.25, 0, 0);
  bodies[0].I = Vector3(0.01, 0.01, 0.01).asDiagonal();
  bodies[1].m = 1.0;  // at the joint 2 axis: no inertia about z2
  const RobotDescription d = dh_description("point_on_axis", links, bodies);
  CHECK(!validate(d));
  CHECK_THROWS_WITH(make_arm_model(d), Contains("not positive definite") && Contains("joint 2"));
}
