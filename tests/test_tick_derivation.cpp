// The telemetry's derived qdd (TickDerivation, computed off the loop's
// thread) against the closed form of a one-joint system: the RRR's tool roll
// q3 is decoupled from q1, q2 (M33 = I3, no Coriolis, gravity or coupling
// terms: rrr_dynamics.hpp), so with stick-slip friction at x(t_k) under the
// torque tau held over [t_k, t_k+1):
//   sliding in direction d:  I3 qdd3 = tau3 - (b3 + b) qd3 - c_d
//   stuck (qd3 = 0):         qdd3 = 0, unless |tau3| > s c_d (a breakaway at
//                            t_k: it slides in d = sign(tau3) from the start)
// The mode is the one in effect at t_k, right after the tick's start: on a
// tick where the joint comes to rest inside [t_k, t_k+1) it is still sliding.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "loop_fixtures.hpp"

using namespace rrr;

namespace {

struct Sampled {
  std::vector<TickSample> samples;
  LoopResult result;
};

Sampled run_with_samples(const LoopConfig& c) {
  SpscRing<TickSample> ring(static_cast<std::size_t>(c.ticks()) + 16);
  Sampled out;
  out.result = test::run_loop(c, &ring);
  TickDerivation derive(*c.plant_model(), c.plant_options);  // as the publisher does
  TickSample s;
  while (ring.try_pop(s)) {
    derive.fill(s);
    out.samples.push_back(s);
  }
  return out;
}

}  // namespace

TEST_CASE("qdd on stick-slip event ticks is the closed form at x(t_k) with the modes of t_k", "[loop][telemetry]") {
  LoopConfig c = test::default_config();
  c.duration_s = 6.0;  // the tool roll moves 0 -> 1.5 -> -1.0 -> 0.5 rad and stops in between
  JointFriction& f = c.plant_options.friction;
  f.model = FrictionModel::kStickSlip;
  f.viscous = JointVector::Constant(3, 0.05);                  // N m s/rad
  f.coulomb_positive = JointVector::Constant(3, 0.2);          // N m
  f.coulomb_negative = JointVector::Constant(3, 0.12);         // N m: asymmetric, so the direction matters
  f.static_ratio = 1.3;
  const double I3 = c.robot.rrr_closed_form->I3, b3 = c.robot.rrr_closed_form->b3 + f.viscous[2];
  for (IntegratorMethod m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kRk4}) {
    INFO(integrator_method_name(m));
    c.integrator.method = m;
    const Sampled run = run_with_samples(c);
    REQUIRE(run.result.reason == StopReason::kCompleted);
    REQUIRE(run.samples.size() == static_cast<std::size_t>(c.ticks()));
    long sliding = 0, stuck = 0, breakaways = 0, came_to_rest = 0, worst_tick = -1;
    double worst = 0.0;
    for (std::size_t k = 0; k < run.samples.size(); ++k) {
      const TickSample& s = run.samples[k];
      const double v = s.qd_true[2], tau = s.tau[2];
      // The closed form's mode at t_k, from the state and the torque alone.
      int d = v > 0 ? 1 : (v < 0 ? -1 : 0);
      if (d == 0) {
        const int dir = tau >= 0 ? 1 : -1;
        const double level = f.static_ratio * (dir > 0 ? f.coulomb_positive[2] : f.coulomb_negative[2]);
        if (std::abs(tau) > level) {
          d = dir;
          ++breakaways;
        }
      }
      const double c_d = d > 0 ? f.coulomb_positive[2] : f.coulomb_negative[2];
      const double expected = d == 0 ? 0.0 : (tau - b3 * v - d * c_d) / I3;
      d == 0 ? ++stuck : ++sliding;
      // An event inside the tick: sliding at t_k, stuck at t_{k+1} (the next
      // sample's modes are the ones this tick ended with).
      if (d != 0 && k + 1 < run.samples.size() && run.samples[k + 1].friction_modes[2] == 0) ++came_to_rest;
      // The two sides round differently: 1e-12 relative, 1e-9 rad/s^2 at
      // least (|qdd3| reaches ~1e3 rad/s^2 here; measured difference < 1e-12).
      const double err = std::abs(s.qdd[2] - expected);
      if (err > 1e-9 + 1e-12 * std::abs(expected) && err > worst) {
        worst = err;
        worst_tick = s.tick;
      }
    }
    INFO("sliding " << sliding << ", stuck " << stuck << ", breakaways at a tick start " << breakaways
                    << ", comes to rest inside the tick " << came_to_rest << "; worst tick " << worst_tick
                    << " off by " << worst << " rad/s^2");
    CHECK(worst_tick == -1);
    // The case exercises what it claims: all three kinds of tick occur.
    CHECK(stuck > 100);
    CHECK(breakaways >= 2);
    CHECK(came_to_rest >= 2);
  }
}

// The drawing's points (TickDerivation::frames, published in arm_state_t's
// frame fields) against positions typed from each arm's geometry, not from
// the model's code.
namespace {

TickSample sample_at(int n, const std::vector<double>& q_true, const std::vector<double>& q,
                     const std::vector<double>& q_d) {
  TickSample s{};
  s.joints = n;
  for (int i = 0; i < n; ++i) {
    s.q_true[i] = q_true[static_cast<std::size_t>(i)];
    s.q[i] = q[static_cast<std::size_t>(i)];
    s.q_d[i] = q_d[static_cast<std::size_t>(i)];
  }
  return s;
}

double distance(const FrameOrigins& f, const std::vector<Eigen::Vector3d>& want) {
  if (f.count != static_cast<int>(want.size())) return 1e9;
  double worst = 0.0;
  for (int i = 0; i < f.count; ++i) worst = std::max(worst, (f.p[i] - want[static_cast<std::size_t>(i)]).norm());
  return worst;
}

}  // namespace

TEST_CASE("frame origins of the PUMA 560 at q = 0 and with the waist at 90 degrees are the DH table's geometry",
          "[loop][telemetry][frames]") {
  const LoopConfig c = test::puma_config();
  TickDerivation derive(*c.plant_model(), c.plant_options);
  // By hand from the seed's table (alpha_{i-1}, a_{i-1}, d_i; m) at theta = 0,
  // R0_2 = Rx(-90) maps (x, y, z) -> (x, z, -y):
  //   base and o1 at 0; o2 = (0, d2, 0) = (0, 0.2435, 0);
  //   o3 = o2 + (a2, d3, 0) = (0.4318, 0.1501, 0);
  //   o4 = o3 + (a3, 0, d4) = (0.4115, 0.1501, 0.4331) = o5 = o6 = the tool.
  const Eigen::Vector3d o2(0, 0.2435, 0), o3(0.4318, 0.1501, 0), o4(0.4115, 0.1501, 0.4331);
  const std::vector<Eigen::Vector3d> zero_pose = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), o2, o3, o4, o4, o4,
                                                  o4};
  // The waist at 90 degrees turns the whole zero pose about z0: (x, y, z) -> (-y, x, z).
  std::vector<Eigen::Vector3d> waist = zero_pose;
  for (auto& p : waist) p = Eigen::Vector3d(-p.y(), p.x(), p.z());
  const double q1 = std::acos(-1.0) / 2;
  const std::vector<double> zero(6, 0.0), turned = {q1, 0, 0, 0, 0, 0};
  TickFrames f;
  derive.frames(sample_at(6, zero, zero, turned), f);
  CHECK(distance(f.at_true, zero_pose) < 1e-12);
  CHECK(f.measured.count == 0);  // q equals q_true: nothing more to draw
  CHECK((Eigen::Vector3d(f.tip_position_des[0], f.tip_position_des[1], f.tip_position_des[2]) - waist.back()).norm() <
        1e-12);
  derive.frames(sample_at(6, zero, turned, zero), f);  // measured q with the waist turned
  CHECK(distance(f.at_true, zero_pose) < 1e-12);
  CHECK(distance(f.measured, waist) < 1e-12);
}

TEST_CASE("frame origins of the RRR arm are the shoulder, elbow and tip from L2, L3 and the absolute angles",
          "[loop][telemetry][frames]") {
  const LoopConfig c = test::default_config();
  TickDerivation derive(*c.plant_model(), c.plant_options);
  const double L2 = c.robot.rrr_closed_form->L2, L3 = c.robot.rrr_closed_form->L3;
  REQUIRE(L2 > 0.1);
  REQUIRE(L3 > 0.1);
  // q1, q2 absolute from the horizontal in the x-y plane (y up); q3 rolls the tool and moves no point.
  const std::vector<double> q_true = {0.3, 1.1, 0.5}, q = {-0.4, 2.0, -1.0};
  auto arm = [&](const std::vector<double>& a) {
    const Eigen::Vector3d elbow(L2 * std::cos(a[0]), L2 * std::sin(a[0]), 0.0);
    return std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero(), elbow,
                                        elbow + Eigen::Vector3d(L3 * std::cos(a[1]), L3 * std::sin(a[1]), 0.0)};
  };
  TickFrames f;
  derive.frames(sample_at(3, q_true, q, q), f);
  CHECK(distance(f.at_true, arm(q_true)) < 1e-15);
  CHECK(distance(f.measured, arm(q)) < 1e-15);
  CHECK((Eigen::Vector3d(f.tip_position_des[0], f.tip_position_des[1], f.tip_position_des[2]) - arm(q)[2]).norm() <
        1e-15);
  // A non-finite state has nothing to draw; a non-finite q_d no desired tip.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  derive.frames(sample_at(3, {nan, 0, 0}, {0, 0, 0}, {0, nan, 0}), f);
  CHECK(f.at_true.count == 0);
  CHECK(f.measured.count == 3);
  CHECK(std::isnan(f.tip_position_des[0]));
}
