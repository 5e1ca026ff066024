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

#include <cmath>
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
