// The arm readers of controller/description: a URDF's chain (liburdfdom),
// a DH table in JSON, the shipped names. Checked against derivations of the
// test's own, never the reader's formula:
//   - forward kinematics: the URDF walked here with liburdfdom, each joint
//     composed as T_origin Rodrigues(axis, q) (the URDF's own definition),
//     against the chain's tip pose and frame origins;
//   - gravity torque: the gradient of U = -sum_links m g . c (every URDF link,
//     by the test's own kinematics), by central differences;
//   - mass matrix: sum_links m Jv^T Jv + Jw^T R I R^T Jw with the test's
//     kinematics and finite-difference Jacobians;
//   - total mass: the URDF's links downstream of the first moving joint.
// The UR5 and the Panda need example-robot-data (tools/install_deps.sh):
// these tests fail, not skip, without it.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "core/arm_model.hpp"
#include "core/puma560_arm.hpp"
#include "core/robot_description.hpp"
#include "description/load_robot.hpp"

using namespace rrr;

namespace {

const std::string kFixtures = RRR_URDF_FIXTURES;

struct UrdfCase {
  std::string name, path, base, tip;
};

std::string erd_dir() {
  const std::string dir = example_robot_data_dir();
  INFO("example-robot-data is missing: run tools/install_deps.sh, then re-run cmake");
  REQUIRE(!dir.empty());
  return dir;
}

std::vector<UrdfCase> cases() {
  const std::string erd = erd_dir();
  return {{"ur5", erd + "/ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"},
          {"panda", erd + "/panda_description/urdf/panda.urdf", "panda_link0", "panda_link8"},
          {"offaxis", kFixtures + "/two_joint_offaxis.urdf", "base", "flange"}};
}

// ---- The test's own kinematics of a URDF ---------------------------------

Matrix3 skew(const Vector3& v) {
  Matrix3 K;
  K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return K;
}

// Rotation by q about the unit axis u: E + sin q [u]x + (1 - cos q) [u]x^2.
Matrix3 rodrigues(const Vector3& u, double q) {
  const Matrix3 K = skew(u);
  return Matrix3::Identity() + std::sin(q) * K + (1.0 - std::cos(q)) * K * K;
}

// The quaternion (x, y, z, w) of a urdf::Rotation as a matrix, written out.
Matrix3 matrix_of(const urdf::Rotation& r) {
  const double n = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
  const double x = r.x / n, y = r.y / n, z = r.z / n, w = r.w / n;
  Matrix3 R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),  //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return R;
}

Transform pose(const urdf::Pose& p) {
  Transform T = Transform::Identity();
  T.topLeftCorner<3, 3>() = matrix_of(p.rotation);
  T.topRightCorner<3, 1>() = Vector3(p.position.x, p.position.y, p.position.z);
  return T;
}

struct Urdf {
  urdf::ModelInterfaceSharedPtr model;
  std::string base, tip;
  std::vector<std::string> moving;  // revolute/continuous joints from base to tip

  Urdf(const UrdfCase& c) : base(c.base), tip(c.tip) {
    model = urdf::parseURDFFile(c.path);
    REQUIRE(model);
    for (auto l = model->getLink(tip); l->name != base; l = l->getParent()) {
      if (l->parent_joint->type != urdf::Joint::FIXED) moving.insert(moving.begin(), l->parent_joint->name);
    }
  }

  // Every link's frame in the base link's frame at joint values q (the
  // moving joints of the chain; every other joint at 0):
  //   ^B T_child = ^B T_parent T_origin Rot(axis, q_joint).
  std::map<std::string, Transform> link_frames(const JointVector& q) const {
    std::map<std::string, double> value;
    for (std::size_t i = 0; i < moving.size(); ++i) value[moving[i]] = q[static_cast<int>(i)];
    std::map<std::string, Transform> frames;
    std::function<void(const urdf::Link&, const Transform&)> walk = [&](const urdf::Link& l, const Transform& T) {
      frames[l.name] = T;
      for (const auto& j : l.child_joints) {
        Transform M = T * pose(j->parent_to_joint_origin_transform);
        if (value.count(j->name)) {
          const Vector3 a = Vector3(j->axis.x, j->axis.y, j->axis.z).normalized();
          Transform Rq = Transform::Identity();
          Rq.topLeftCorner<3, 3>() = rodrigues(a, value.at(j->name));
          M = M * Rq;
        }
        walk(*model->getLink(j->child_link_name), M);
      }
    };
    walk(*model->getLink(base), Transform::Identity());
    return frames;
  }

  // Each link's inertial frame in the base frame, with its mass and inertia.
  struct Mass {
    double m;
    Matrix3 I;      // about the COM, inertial-frame axes
    Transform T;    // inertial frame in the base frame
  };
  std::vector<Mass> masses(const JointVector& q) const {
    std::vector<Mass> out;
    for (const auto& [name, T] : link_frames(q)) {
      const auto in = model->getLink(name)->inertial;
      if (!in) continue;
      Matrix3 I;
      I << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
      out.push_back({in->mass, I, T * pose(in->origin)});
    }
    return out;
  }

  double potential(const JointVector& q) const {
    const Vector3 g(0, 0, -9.81);
    double u = 0;
    for (const Mass& b : masses(q)) u -= b.m * g.dot(b.T.topRightCorner<3, 1>());
    return u;
  }

  // Sum of the masses of the links that move: the subtree of the first
  // moving joint's child.
  double moving_mass() const {
    const auto first = model->getJoint(moving.front());
    double m = 0;
    std::function<void(const urdf::Link&)> walk = [&](const urdf::Link& l) {
      if (l.inertial) m += l.inertial->mass;
      for (const auto& c : l.child_links) walk(*c);
    };
    walk(*model->getLink(first->child_link_name));
    return m;
  }
};

JointVector random_q(std::mt19937_64& rng, const RobotDescription& d) {
  JointVector q(d.dof());
  for (int i = 0; i < d.dof(); ++i) {
    const double lo = std::isfinite(d.joints[i].q_min) ? d.joints[i].q_min : -M_PI;
    const double hi = std::isfinite(d.joints[i].q_max) ? d.joints[i].q_max : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("example-robot-data is installed (tools/install_deps.sh)", "[description]") {
  const std::string dir = erd_dir();
  CHECK(urdf::parseURDFFile(dir + "/ur_description/urdf/ur5_robot.urdf"));
  CHECK(urdf::parseURDFFile(dir + "/panda_description/urdf/panda.urdf"));
}

TEST_CASE("a URDF chain's tool pose and frame origins are the URDF's own forward kinematics", "[description]") {
  std::mt19937_64 rng(20);
  double worst = 0;
  for (const UrdfCase& c : cases()) {
    INFO(c.name);
    const Urdf u(c);
    const RobotDescription d = load_urdf_description(c.path, c.base, c.tip);
    REQUIRE(d.dof() == static_cast<int>(u.moving.size()));
    const auto arm = make_arm_model(d);
    for (int trial = 0; trial < 50; ++trial) {
      const JointVector q = random_q(rng, d);
      const auto frames = u.link_frames(q);
      const Transform& T_tip = frames.at(c.tip);
      const TipPose tp = arm->tip_pose(q);
      const double e_p = (tp.position - T_tip.topRightCorner<3, 1>()).cwiseAbs().maxCoeff();
      const double e_R = (tp.orientation.toRotationMatrix() - T_tip.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff();
      CHECK(e_p < 1e-12);
      CHECK(e_R < 1e-12);
      worst = std::max({worst, e_p, e_R});
      const FrameOrigins f = arm->frame_origins(q);
      REQUIRE(f.count == d.dof() + 2);
      CHECK(f.p[0].norm() == 0.0);
      for (int i = 0; i < d.dof(); ++i) {
        const std::string child = u.model->getJoint(u.moving[i])->child_link_name;
        const double e = (f.p[i + 1] - frames.at(child).topRightCorner<3, 1>()).cwiseAbs().maxCoeff();
        CHECK(e < 1e-12);
        worst = std::max(worst, e);
      }
      CHECK((f.p[d.dof() + 1] - T_tip.topRightCorner<3, 1>()).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
  // Measured: 5.6e-16 (m, and rotation entries) worst over 150 states; the
  // bound 1e-12 leaves a factor ~2000 for rounding on other machines.
  WARN("forward kinematics, worst difference: " << worst);
}

TEST_CASE("a URDF chain's gravity torque is the gradient of the URDF links' potential energy", "[description]") {
  std::mt19937_64 rng(21);
  double worst = 0;
  for (const UrdfCase& c : cases()) {
    INFO(c.name);
    const Urdf u(c);
    const RobotDescription d = load_urdf_description(c.path, c.base, c.tip);
    const auto arm = make_arm_model(d);
    for (int trial = 0; trial < 10; ++trial) {
      const JointVector q = random_q(rng, d);
      const JointVector g = arm->gravity_terms(q);
      JointVector g_fd(d.dof());
      const double h = 1e-5;
      for (int i = 0; i < d.dof(); ++i) {
        JointVector qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        g_fd[i] = (u.potential(qp) - u.potential(qm)) / (2 * h);
      }
      const double rel = (g - g_fd).norm() / std::max(1.0, g_fd.norm());
      CHECK(rel < 1e-6);
      worst = std::max(worst, rel);
    }
  }
  // Measured: 1.4e-10 relative (the central difference's h^2 and rounding
  // eps U / h terms); the bound 1e-6 leaves a factor ~7000.
  WARN("gravity torque, worst relative difference: " << worst);
}

TEST_CASE("a URDF chain's mass matrix is the sum over the URDF links of m Jv'Jv + Jw' R I R' Jw", "[description]") {
  std::mt19937_64 rng(22);
  double worst = 0;
  for (const UrdfCase& c : cases()) {
    INFO(c.name);
    const Urdf u(c);
    const RobotDescription d = load_urdf_description(c.path, c.base, c.tip);
    const auto arm = make_arm_model(d);
    const int n = d.dof();
    for (int trial = 0; trial < 10; ++trial) {
      const JointVector q = random_q(rng, d);
      const auto at_q = u.masses(q);
      std::vector<std::vector<Urdf::Mass>> plus(n), minus(n);
      const double h = 1e-6;
      for (int j = 0; j < n; ++j) {
        JointVector qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        plus[j] = u.masses(qp);
        minus[j] = u.masses(qm);
      }
      JointMatrix M_ref = JointMatrix::Zero(n, n);
      for (std::size_t k = 0; k < at_q.size(); ++k) {
        Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints> Jv(3, n), Jw(3, n);
        const Matrix3 R = at_q[k].T.topLeftCorner<3, 3>();
        for (int j = 0; j < n; ++j) {
          Jv.col(j) = (plus[j][k].T.topRightCorner<3, 1>() - minus[j][k].T.topRightCorner<3, 1>()) / (2 * h);
          // dR/dq_j R^T = [w_j]x.
          const Matrix3 W = (plus[j][k].T.topLeftCorner<3, 3>() - minus[j][k].T.topLeftCorner<3, 3>()) / (2 * h) *
                            R.transpose();
          Jw.col(j) = Vector3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
        }
        M_ref += at_q[k].m * Jv.transpose() * Jv + Jw.transpose() * R * at_q[k].I * R.transpose() * Jw;
      }
      const JointMatrix M = arm->mass_matrix(q);
      const double rel = (M - M_ref).cwiseAbs().maxCoeff() / M_ref.cwiseAbs().maxCoeff();
      CHECK(rel < 1e-6);
      worst = std::max(worst, rel);
    }
  }
  // Measured: 4.3e-10 relative (finite-difference Jacobians, h = 1e-6); the
  // bound 1e-6 leaves a factor ~2000.
  WARN("mass matrix, worst relative difference: " << worst);
}

TEST_CASE("a URDF chain keeps the mass of every link downstream of its first moving joint", "[description]") {
  for (const UrdfCase& c : cases()) {
    INFO(c.name);
    const Urdf u(c);
    const RobotDescription d = load_urdf_description(c.path, c.base, c.tip);
    double m = 0;
    for (const DhLinkInertia& b : d.bodies) m += b.m;
    CHECK(m == Approx(u.moving_mass()).epsilon(1e-14));
  }
  // The fixture's moving links: upper 2.0, mid 0.4, side 0.3, fore 1.2, gripper 0.5, finger 0.05 kg.
  const RobotDescription d = load_urdf_description(kFixtures + "/two_joint_offaxis.urdf", "base", "flange");
  CHECK(d.bodies[0].m + d.bodies[1].m == Approx(4.45).epsilon(1e-14));
  CHECK(d.bodies[1].m == Approx(1.75).epsilon(1e-14));
}

TEST_CASE("a URDF chain takes the joints' names, limits and damping from the URDF", "[description]") {
  const RobotDescription f = load_urdf_description(kFixtures + "/two_joint_offaxis.urdf", "base", "flange");
  REQUIRE(f.dof() == 2);
  CHECK(f.name == "offaxis");
  CHECK(f.joints[0].name == "shoulder");
  CHECK(f.joints[0].q_min == -2.5);
  CHECK(f.joints[0].q_max == 2.0);
  CHECK(f.joints[0].qd_max == 3.0);
  CHECK(f.joints[0].tau_max == 40.0);
  CHECK(f.bodies[0].B == 0.25);
  CHECK(f.joints[1].name == "elbow");  // continuous, effort="0": none given
  CHECK(f.joints[1].q_min == -std::numeric_limits<double>::infinity());
  CHECK(f.joints[1].q_max == std::numeric_limits<double>::infinity());
  CHECK(f.joints[1].qd_max == 5.0);
  CHECK(f.joints[1].tau_max == std::numeric_limits<double>::infinity());
  CHECK(f.gravity == Vector3(0, 0, -9.81));

  const RobotDescription ur5 = shipped_description("ur5");
  REQUIRE(ur5.dof() == 6);
  CHECK(ur5.name == "ur5");
  const char* names[6] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                          "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  for (int i = 0; i < 6; ++i) CHECK(ur5.joints[i].name == names[i]);
  CHECK(ur5.joints[0].q_max == 6.28318530718);
  CHECK(ur5.joints[2].q_min == -3.14159265359);
  CHECK(ur5.joints[0].tau_max == 150.0);
  CHECK(ur5.joints[5].qd_max == 3.2);

  const RobotDescription panda = shipped_description("panda");
  REQUIRE(panda.dof() == 7);
  CHECK(panda.joints[3].name == "panda_joint4");
  CHECK(panda.joints[3].q_min == -3.0718);
  CHECK(panda.joints[3].q_max == -0.0698);
  CHECK(panda.joints[6].tau_max == 12.0);
  CHECK(panda.bodies[0].B == 0.003);
}

TEST_CASE("a URDF that cannot be used is refused, naming the file, link or joint", "[description]") {
  const std::string offaxis = kFixtures + "/two_joint_offaxis.urdf";
  const std::string missing = kFixtures + "/no_such_arm.urdf";
  std::string e = error_of([&] { load_urdf_description(missing, "base", "tip"); });
  CHECK_THAT(e, Catch::Contains("no_such_arm.urdf") && Catch::Contains("cannot read"));

  e = error_of([&] { load_urdf_description(offaxis, "plinth", "flange"); });
  CHECK_THAT(e, Catch::Contains("base_link \"plinth\"") && Catch::Contains("base, finger, flange"));
  e = error_of([&] { load_urdf_description(offaxis, "base", "hand"); });
  CHECK_THAT(e, Catch::Contains("tip_link \"hand\"") && Catch::Contains("flange"));

  e = error_of([&] { load_urdf_description(offaxis, "fore", "upper"); });  // upper is fore's ancestor
  CHECK_THAT(e, Catch::Contains("no chain from \"fore\" to \"upper\""));
  e = error_of([&] { load_urdf_description(offaxis, "side", "flange"); });  // a branch that misses the tip
  CHECK_THAT(e, Catch::Contains("no chain from \"side\" to \"flange\""));

  e = error_of([&] { load_urdf_description(kFixtures + "/eight_joints.urdf", "l0", "l8"); });
  CHECK_THAT(e, Catch::Contains("8 revolute joints") && Catch::Contains("1..7"));
  CHECK_NOTHROW(load_urdf_description(kFixtures + "/eight_joints.urdf", "l1", "l8"));  // 7 is fine

  e = error_of([&] { load_urdf_description(kFixtures + "/prismatic_on_path.urdf", "base", "l2"); });
  CHECK_THAT(e, Catch::Contains("joint \"slider\" is prismatic"));
  // Off the path (the fixture's finger, the Panda's fingers) a prismatic joint is held at 0.
  CHECK_NOTHROW(load_urdf_description(kFixtures + "/prismatic_on_path.urdf", "base", "l1"));

  e = error_of([&] { load_urdf_description(kFixtures + "/bad_inertia.urdf", "base", "bad_link"); });
  CHECK_THAT(e, Catch::Contains("link \"bad_link\"") && Catch::Contains("not positive semi-definite"));

  e = error_of([] { shipped_description("kuka"); });
  CHECK_THAT(e, Catch::Contains("\"kuka\"") && Catch::Contains("\"ur5\"") && Catch::Contains("\"panda\""));
}

// ---- The DH table in JSON -------------------------------------------------

namespace {

// The PUMA 560 as the seed writes it: Craig's modified DH (Corke's
// mdl_puma560akb) and Armstrong, Khatib and Burdick's inertial parameters,
// with link 1's Ixx = Iyy = Izz / 2 instead of 0 (the reader refuses an
// unphysical inertia; link 1 turns about the base z only, so they never enter).
nlohmann::json puma_json() {
  const double deg = M_PI / 180.0;
  nlohmann::json j;
  j["name"] = "puma_from_json";
  j["dh"] = nlohmann::json::array();
  const double dh[6][3] = {{0, 0, 0}, {-90, 0, 0.2435}, {0, 0.4318, -0.0934},
                           {90, -0.0203, 0.4331}, {-90, 0, 0}, {90, 0, 0}};
  for (const auto& r : dh) j["dh"].push_back({{"alpha", r[0] * deg}, {"a", r[1]}, {"d", r[2]}, {"offset", 0.0}});
  const double m[6] = {0.0, 17.4, 4.8, 0.82, 0.34, 0.09};
  const double r[6][3] = {{0, 0, 0}, {0.068, 0.006, -0.016}, {0, -0.070, 0.014},
                          {0, 0, -0.019}, {0, 0, 0}, {0, 0, 0.032}};
  const double I[6][3] = {{0.175, 0.175, 0.35}, {0.13, 0.524, 0.539}, {0.066, 0.0125, 0.066},
                          {1.8e-3, 1.8e-3, 1.3e-3}, {0.3e-3, 0.3e-3, 0.4e-3}, {0.15e-3, 0.15e-3, 0.04e-3}};
  const double Jm[6] = {291e-6, 409e-6, 299e-6, 35e-6, 35e-6, 35e-6};
  const double G[6] = {-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686};
  for (int i = 0; i < 6; ++i) {
    j["links"].push_back({{"m", m[i]},
                          {"r", {r[i][0], r[i][1], r[i][2]}},
                          {"I", {{I[i][0], 0, 0}, {0, I[i][1], 0}, {0, 0, I[i][2]}}},
                          {"Jm", Jm[i]},
                          {"G", G[i]}});
  }
  return j;
}

}  // namespace

TEST_CASE("the PUMA's DH table in JSON gives the PUMA's mass matrix and gravity torque", "[description]") {
  const RobotDescription d = dh_description_from_json(puma_json(), "robot");
  CHECK(d.name == "puma_from_json");
  REQUIRE(d.dof() == 6);
  const auto arm = make_arm_model(d);
  const auto puma = make_arm_model(puma560_description());
  const auto reference = make_puma560_arm();  // core's PUMA, Armstrong's link 1 as published (Izz only)
  std::mt19937_64 rng(23);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(6), qd(6), qdd(6);
    for (int i = 0; i < 6; ++i) {
      q[i] = std::uniform_real_distribution<double>(-3, 3)(rng);
      qd[i] = std::uniform_real_distribution<double>(-2, 2)(rng);
      qdd[i] = std::uniform_real_distribution<double>(-5, 5)(rng);
    }
    for (const ArmModel* other : {puma.get(), reference.get()}) {
      const double eM = (arm->mass_matrix(q) - other->mass_matrix(q)).cwiseAbs().maxCoeff();
      const double eg = (arm->gravity_terms(q) - other->gravity_terms(q)).cwiseAbs().maxCoeff();
      const double et = (arm->inverse_dynamics(q, qd, qdd) - other->inverse_dynamics(q, qd, qdd)).cwiseAbs().maxCoeff();
      CHECK(eM < 1e-12);
      CHECK(eg < 1e-12);
      CHECK(et < 1e-12);
      worst = std::max({worst, eM, eg, et});
    }
  }
  // Measured: 7.1e-15 (N m, kg m^2) with torques up to ~100 N m: the same
  // arithmetic up to rounding; the bound 1e-12 leaves a factor ~100.
  WARN("PUMA from JSON vs built-in, worst difference: " << worst);
}

TEST_CASE("a DH table in JSON that cannot be used is refused, naming the key", "[description]") {
  const auto err = [](const nlohmann::json& j) { return error_of([&] { dh_description_from_json(j, "robot"); }); };
  nlohmann::json j = puma_json();
  j["links"][2]["I"][0][1] = 0.5;  // symmetric? no: I[0][1] != I[1][0]
  CHECK_THAT(err(j), Catch::StartsWith("robot.links[2].I: ") && Catch::Contains("not symmetric"));
  j = puma_json();
  j["links"][2]["I"] = {{0.066, 0.2, 0}, {0.2, 0.0125, 0}, {0, 0, 0.066}};
  CHECK_THAT(err(j), Catch::StartsWith("robot.links[2].I: ") && Catch::Contains("not positive semi-definite"));
  j = puma_json();
  j["links"][1]["I"][2] = {0, 0};
  CHECK_THAT(err(j), Catch::StartsWith("robot.links[1].I[2]: "));
  j = puma_json();
  j["dh"][1].erase("alpha");
  CHECK_THAT(err(j), Catch::StartsWith("robot.dh[1].alpha: required"));
  j = puma_json();
  j["dh"][3]["theta"] = 0.1;
  CHECK_THAT(err(j), Catch::StartsWith("robot.dh[3].theta: unknown key"));
  j = puma_json();
  j["links"][4]["m"] = -1.0;
  CHECK_THAT(err(j), Catch::StartsWith("robot.links[4].m: "));
  j = puma_json();
  j["links"][4]["G"] = 0.0;
  CHECK_THAT(err(j), Catch::StartsWith("robot.links[4].G: "));
  j = puma_json();
  j["links"].erase(5);
  CHECK_THAT(err(j), Catch::StartsWith("robot.links: ") && Catch::Contains("one entry per dh row (6)"));
  j = puma_json();
  j["dh"][0]["a"] = "0";
  CHECK_THAT(err(j), Catch::StartsWith("robot.dh[0].a: must be a number"));
  j = puma_json();
  for (int i = 0; i < 2; ++i) {
    j["dh"].push_back(j["dh"][5]);
    j["links"].push_back(j["links"][5]);
  }
  CHECK_THAT(err(j), Catch::StartsWith("robot.dh: ") && Catch::Contains("1..7"));
  j = puma_json();
  j["gravity"] = {0, 0};
  CHECK_THAT(err(j), Catch::StartsWith("robot.gravity: "));
}
