// The momentum observer (controller/momentum_observer.hpp): its step
// response in closed form, that it sees nothing when the model is exact, that
// it sees the friction the model lacks, and what feeding it forward buys.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "controller/momentum_observer.hpp"
#include "loop_fixtures.hpp"
#include "one_joint_arm.hpp"

using namespace rrr;

namespace {
// The run's samples; it must complete.
std::vector<TickSample> run_with_samples(const LoopConfig& c, LoopResult* result = nullptr) {
  LoopResult r;
  std::vector<TickSample> samples = test::run_loop_samples(c, &r);
  REQUIRE(r.reason == StopReason::kCompleted);
  if (result) *result = r;
  return samples;
}

LoopConfig puma_with_smooth_friction() {
  LoopConfig c = test::puma_config();
  c.plant_options.friction = puma560_friction(FrictionModel::kSmooth).resized(6);
  return c;
}
}  // namespace

TEST_CASE("a constant torque the model lacks is found as the discrete first-order step d (1 - (1 - K_O dt)^k)",
          "[control][observer]") {
  // One joint, J = 2 kg m^2, no gravity: the plant gets tau + d, the observer
  // is told tau. Under a constant torque the exact solution over a tick is
  // qd_(k+1) = qd_k + dt (tau + d) / J, q_(k+1) = q_k + dt qd_k + dt^2 (tau + d) / (2 J).
  const double J = 2.0, dt = 1e-3, K = 50.0, tau = 0.5, d = 0.3;
  const test::OneJointArm arm(J);
  MomentumObserver obs(arm, JointVector::Constant(1, K), dt);
  PlantState x(1);
  x.qd[0] = 0.1;
  obs.reset(x);
  const JointVector tau_v = JointVector::Constant(1, tau);
  double worst = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const double a = (tau + d) / J;
    x.q[0] += dt * x.qd[0] + 0.5 * dt * dt * a;
    x.qd[0] += dt * a;
    const double r = obs.update(x, tau_v)[0];
    // r_(k+1) = r_k + K dt (d - r_k), r_0 = 0 (derived in the header's comment).
    worst = std::max(worst, std::abs(r - d * (1.0 - std::pow(1.0 - K * dt, k))));
  }
  CHECK(worst < 1e-12);
  // After 200 ticks = 10 time constants: within 1e-4 of d (e^-10 = 4.5e-5).
  CHECK(obs.residual()[0] == Approx(d).margin(1e-4 * d));
}

TEST_CASE("with the exact model and no disturbance the PUMA's residual stays near zero, which C^T qd makes so",
          "[control][observer][loop]") {
  LoopConfig c = test::puma_config();
  c.observer_gain = JointVector::Constant(6, 200.0);
  LoopResult r;
  run_with_samples(c, &r);
  const double r_max = r.observer.r_max.maxCoeff();
  // The largest torque the arm's motion asks for, for scale: the peak torque.
  const double tau_peak = r.peak_torque.maxCoeff();
  WARN("exact model: max |r| " << r_max << " N m, peak torque " << tau_peak << " N m");
  // Measured: max |r| 4.3e-3 N m (the forward-Euler step of the integral) on a
  // 42.7 N m peak. Bound 2e-2 N m (4.6x). With C qd in place of C^T qd the
  // residual is the difference of the two, of the order of c itself.
  CHECK(r_max < 2e-2);
}

TEST_CASE("the observer is fed the torque the arm got: after saturation, and a tick late under the one-tick delay",
          "[control][observer][loop]") {
  // The exact model again, so r should stay near zero, now with joint 2's
  // torque clipped at its peak and the torque applied one tick late: an
  // observer told the commanded torque instead would see the difference as
  // a disturbance.
  LoopConfig c = test::puma_config();
  c.observer_gain = JointVector::Constant(6, 200.0);
  c.limits.tau_max[1] = 40.0;  // N m: the demo's joint 2 peaks at 42.7
  c.torque_delay_ticks = 1;
  LoopResult r;
  run_with_samples(c, &r);
  REQUIRE(r.saturated_ticks > 0);  // the premise: the limit clips
  const double r_max = r.observer.r_max.maxCoeff();
  WARN("exact model, joint 2 clipped at 40 N m (" << r.saturated_ticks << " ticks), one tick of delay: max |r| "
                                                   << r_max << " N m");
  // Measured: 8.2e-3 N m. Bound 2e-2 N m (2.4x), as without clipping and delay.
  CHECK(r_max < 2e-2);
}

TEST_CASE("the observer finds the PUMA's unmodelled friction: r follows -f(qd) within the lag of K_O",
          "[control][observer][loop]") {
  LoopConfig c = puma_with_smooth_friction();
  c.observer_gain = JointVector::Constant(6, 1000.0);
  const std::vector<TickSample> samples = run_with_samples(c);
  // The plant's own friction at its true velocity (core/joint_friction.hpp),
  // the torque the controller's model does not have: tau_ext = -f.
  const JointFriction f = c.plant_options.friction;
  double miss_sq = 0.0, f_sq = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const TickSample& s = samples[k];
    for (int i = 0; i < 6; ++i) {
      const double tau_ext = -f.smooth_torque(i, s.qd_true[i]);
      miss_sq += (s.disturbance[i] - tau_ext) * (s.disturbance[i] - tau_ext);
      f_sq += tau_ext * tau_ext;
    }
  }
  const double relative = std::sqrt(miss_sq / f_sq);
  WARN("RMS of r + f over RMS of f: " << relative);
  // Measured 4.5e-4 (the tanh's steep reversals, seen about 1 ms late).
  // Bound 2e-3 (4.5x); an r of the wrong sign gives 2, none 1.
  CHECK(relative < 2e-3);
}

TEST_CASE("fed forward beside a friction model 20 % off, the observer brings the PUMA within 10x the ideal plant's error",
          "[control][observer][friction_compensation][loop]") {
  const double e_ideal = test::run_loop(test::puma_config()).err_max.maxCoeff();
  for (double scale : {0.8, 1.2}) {
    LoopConfig c = puma_with_smooth_friction();
    LoopConfig::FrictionCompensationSettings fc;
    fc.model = puma560_friction(FrictionModel::kSmooth).resized(6);
    fc.model.viscous *= scale;
    fc.model.coulomb_positive *= scale;
    fc.model.coulomb_negative *= scale;
    fc.scale = scale;
    c.friction_compensation = fc;
    c.observer_gain = JointVector::Constant(6, 1000.0);
    LoopConfig estimated_only = c, no_observer = c;
    no_observer.observer_gain = JointVector();
    c.disturbance_feedforward = true;
    const double e_ff = test::run_loop(c).err_max.maxCoeff();
    const LoopResult r_estimated = test::run_loop(estimated_only), r_none = test::run_loop(no_observer);
    const double e_estimated_only = r_estimated.err_max.maxCoeff();
    WARN("friction model x" << scale << ": max error " << e_ff << " rad fed forward, " << e_estimated_only
                            << " rad estimated only; ideal plant " << e_ideal << " rad");
    // Measured: 4.4e-6 (x0.8) and 5.05e-5 (x1.2) fed forward, 4.5e-3 without,
    // ideal 7.6e-6. The goal: within 10x the ideal (1.5x over the x1.2 figure).
    CHECK(e_ff < 10.0 * e_ideal);
    // Estimating alone changes nothing: the same run, bit for bit.
    CHECK(r_estimated.err_max == r_none.err_max);
    CHECK(r_estimated.final_state.q == r_none.final_state.q);
  }
}

TEST_CASE("the telemetry's true disturbance is the PUMA's friction the model lacks, and a run without an observer has none",
          "[control][observer][loop][telemetry]") {
  LoopConfig c = puma_with_smooth_friction();
  c.observer_gain = JointVector::Constant(6, 1000.0);
  std::vector<TickSample> samples = run_with_samples(c);
  // As the publisher derives it: with the observer's (the controller's) model.
  TickDerivation derive(*c.plant_model(), c.plant_options);
  derive.set_observer_model(*c.controller_arm_model(), nullptr);
  const JointFriction f = c.plant_options.friction;
  double worst = 0.0, f_max = 0.0;
  for (TickSample& s : samples) {
    REQUIRE(s.observer_joints == 6);
    derive.fill(s);
    for (int i = 0; i < 6; ++i) {
      // The model is the plant's but for friction: what it lacks is -f(qd_true) exactly.
      const double tau_ext = -f.smooth_torque(i, s.qd_true[i]);
      worst = std::max(worst, std::abs(s.disturbance_true[i] - tau_ext));
      f_max = std::max(f_max, std::abs(tau_ext));
    }
  }
  WARN("max |disturbance_true + f| " << worst << " N m, max |f| " << f_max << " N m");
  // Measured 3.0e-14 N m (rounding); bound 1e-9 N m. Without the plant's
  // friction (or with its sign wrong) the miss is max |f|, 30.5 N m (or 2x).
  CHECK(f_max > 1.0);
  CHECK(worst < 1e-9);

  LoopConfig none = test::puma_config();
  none.duration_s = 0.1;
  const std::vector<TickSample> plain = run_with_samples(none);
  REQUIRE(!plain.empty());
  CHECK(plain.front().observer_joints == 0);
  CHECK(plain.front().sliding_joints == 0);  // computed torque has no sliding surface
}
