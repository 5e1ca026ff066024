// The planner's model (controller/planner), without its solvers: the
// symbolic inverse dynamics and frame origins against core's double-precision
// models, the plan's exact interpolation, and the capsule clearance against
// sampling. (The solves are in test_nmpc_planner.cpp.)
#include <catch2/catch.hpp>

#include <random>

#include "core/arm_model.hpp"
#include "core/robot_description.hpp"
#include "core/rrr_dynamics.hpp"
#include "planner/capsule_clearance.hpp"
#include "planner/plan.hpp"
#include "planner/symbolic_arm.hpp"
#include "random_chain.hpp"
#include "sampled_clearance.hpp"

using namespace rrr;
using namespace rrr::planner;
using rrr::test::sampled_clearance;
using casadi::DM;
using casadi::SX;

namespace {

JointVector random_vector(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  JointVector v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

DM dm(const JointVector& v) { return DM(std::vector<double>(v.data(), v.data() + v.size())); }

/// tau from the symbolic model, evaluated numerically.
JointVector symbolic_tau(const RobotDescription& arm, const JointVector& q, const JointVector& qd,
                         const JointVector& qdd) {
  const int n = arm.dof();
  const SX qs = SX::sym("q", n), qds = SX::sym("qd", n), qdds = SX::sym("qdd", n);
  const casadi::Function f("id", {qs, qds, qdds}, {symbolic_inverse_dynamics(arm, qs, qds, qdds)});
  const std::vector<double> tau = static_cast<std::vector<double>>(f(std::vector<DM>{dm(q), dm(qd), dm(qdd)})[0]);
  return Eigen::Map<const Eigen::VectorXd>(tau.data(), n);
}


}  // namespace

TEST_CASE("symbolic inverse dynamics of the RRR equals core's closed form, friction included", "[planner_model]") {
  RrrParameters p;
  p.b1 = 0.3;
  p.b2 = 0.2;
  p.b3 = 0.05;
  const RobotDescription arm = rrr_description(p);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = random_vector(rng, 3, 3.0), qd = random_vector(rng, 3, 4.0), qdd = random_vector(rng, 3, 10.0);
    const Vector3 expected = inverse_dynamics(p, Vector3(q[0], q[1], q[2]), Vector3(qd[0], qd[1], qd[2]),
                                              Vector3(qdd[0], qdd[1], qdd[2]));
    const JointVector got = symbolic_tau(arm, q, qd, qdd);
    for (int j = 0; j < 3; ++j) CHECK(got[j] == Approx(expected[j]).epsilon(1e-12).margin(1e-12));
  }
}

TEST_CASE("symbolic inverse dynamics of a chain equals core's recursive Newton-Euler (PUMA 560, a random 7-joint arm)",
          "[planner_model]") {
  std::mt19937_64 rng(11);
  RobotDescription random_arm = dh_description("random7", std::vector<DhLink>(7), std::vector<DhLinkInertia>(7));
  const ChainModel<7> chain = test::random_seven_joint_chain(rng);
  for (int i = 0; i < 7; ++i) {
    random_arm.joints[i].placement = chain.joints[i];
    random_arm.bodies[i] = chain.bodies[i];
  }
  random_arm.gravity = chain.gravity;
  for (const RobotDescription& arm : {puma560_description(true), puma560_description(false), random_arm}) {
    const auto model = make_arm_model(arm);
    for (int trial = 0; trial < 10; ++trial) {
      const int n = arm.dof();
      const JointVector q = random_vector(rng, n, 3.0), qd = random_vector(rng, n, 3.0), qdd = random_vector(rng, n, 8.0);
      const JointVector expected = model->inverse_dynamics(q, qd, qdd);
      const JointVector got = symbolic_tau(arm, q, qd, qdd);
      INFO(arm.name << " trial " << trial);
      for (int j = 0; j < n; ++j) CHECK(got[j] == Approx(expected[j]).epsilon(1e-11).margin(1e-11));
    }
  }
}

TEST_CASE("symbolic frame origins equal ArmModel::frame_origins (RRR, PUMA 560)", "[planner_model]") {
  std::mt19937_64 rng(3);
  for (const RobotDescription& arm : {rrr_description(), puma560_description()}) {
    const auto model = make_arm_model(arm);
    const int n = arm.dof();
    const SX qs = SX::sym("q", n);
    const casadi::Function f("origins", {qs}, symbolic_frame_origins(arm, qs));
    for (int trial = 0; trial < 10; ++trial) {
      const JointVector q = random_vector(rng, n, 3.0);
      const FrameOrigins expected = model->frame_origins(q);
      const std::vector<DM> got = f(std::vector<DM>{dm(q)});
      REQUIRE(static_cast<int>(got.size()) == expected.count);
      for (int i = 0; i < expected.count; ++i)
        for (int a = 0; a < 3; ++a) CHECK(static_cast<double>(got[i](a)) == Approx(expected.p[i][a]).margin(1e-12));
    }
  }
}

TEST_CASE("a plan samples the double integrator exactly, continuous in q and qd, and holds after its end",
          "[planner_model]") {
  // From rest at q = 0: +2 rad/s^2 over interval 0, -2 over interval 1: the
  // analytic motion q = t^2 (t <= 0.5), q = 0.5 - (1 - t)^2 (0.5 <= t <= 1).
  Plan plan;
  plan.dof = 1;
  plan.horizon = 2;
  plan.t0 = 10.0;
  plan.dt = 0.5;
  plan.q.col(0)[0] = 0.0;
  plan.qd.col(0)[0] = 0.0;
  plan.qdd.col(0)[0] = 2.0;
  plan.q.col(1)[0] = 0.25;
  plan.qd.col(1)[0] = 1.0;
  plan.qdd.col(1)[0] = -2.0;
  plan.q.col(2)[0] = 0.5;
  plan.qd.col(2)[0] = 0.0;
  for (double t : {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    const PlanPoint p = plan.sample(10.0 + t);
    const double q = t <= 0.5 ? t * t : 0.5 - (1 - t) * (1 - t);
    const double qd = t <= 0.5 ? 2 * t : 2 * (1 - t);
    INFO("t = " << t);
    CHECK(p.q[0] == Approx(q).margin(1e-14));
    CHECK(p.qd[0] == Approx(qd).margin(1e-14));
  }
  // Continuity at the node from both sides.
  const PlanPoint before = plan.sample(10.5 - 1e-9), after = plan.sample(10.5 + 1e-9);
  CHECK(after.q[0] - before.q[0] == Approx(0.0).margin(1e-8));
  CHECK(after.qd[0] - before.qd[0] == Approx(0.0).margin(1e-8));
  CHECK(before.qdd[0] == 2.0);
  CHECK(after.qdd[0] == -2.0);
  const PlanPoint late = plan.sample(12.0);
  CHECK(late.q[0] == 0.5);
  CHECK(late.qd[0] == 0.0);
  CHECK(late.qdd[0] == 0.0);
}

TEST_CASE("the capsule clearance equals dense sampling of the links (PUMA 560, random poses and spheres)",
          "[planner_model]") {
  const RobotDescription arm = puma560_description();
  const auto model = make_arm_model(arm);
  // The segments between consecutive frame origins that have a length.
  std::vector<std::pair<int, int>> segments;
  const FrameOrigins zero = model->frame_origins(JointVector::Zero(6));
  double longest = 0.0;
  for (int i = 0; i + 1 < zero.count; ++i) {
    const double L = (zero.p[i + 1] - zero.p[i]).norm();
    if (L > 1e-9) segments.emplace_back(i, i + 1);
    longest = std::max(longest, L);
  }
  REQUIRE(segments.size() >= 3);
  const std::vector<double> radii(segments.size(), 0.08);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.6, 0.6), r(0.05, 0.3);
  int overlapping = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = random_vector(rng, 6, 2.5);
    SphereObstacle s;
    s.center = Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.radius = r(rng);
    const double exact = min_clearance(model->frame_origins(q), segments, radii, 0.05, {s});
    const double sampled = sampled_clearance(*model, q, s.center, s.radius, segments, radii, 0.05);
    if (exact < 0) ++overlapping;
    // Sampling at 200 points can only overestimate, by at most half a step.
    CHECK(exact <= sampled + 1e-12);
    CHECK(sampled - exact <= longest / 400 + 1e-12);
  }
  INFO(overlapping << " of 200 overlap");
  CHECK(overlapping > 12);  // both sides of zero were tried (25 with this seed)
  CHECK(overlapping < 180);
  // A sphere moving at v is checked at centre + v t.
  SphereObstacle moving;
  moving.center = Eigen::Vector3d(5, 0, 0);
  moving.velocity = Eigen::Vector3d(-1, 0, 0);
  moving.radius = 0.1;
  SphereObstacle there;  // where it is at t = 5 s
  there.center = Eigen::Vector3d::Zero();
  there.radius = 0.1;
  const FrameOrigins home = model->frame_origins(JointVector::Zero(6));
  CHECK(min_clearance(home, segments, radii, 0.05, {moving}, 5.0) ==
        Approx(min_clearance(home, segments, radii, 0.05, {there})));
}
