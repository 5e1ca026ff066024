// The Slotine-Li adaptive law (controller/adaptive.hpp) on its own, against
// the plant integrated here: the law is the model's inverse dynamics on the
// reference, and its Lyapunov function V = 1/2 s^T M s + 1/2 theta~^T
// Gamma^-1 theta~ falls as fast as -s^T (K_D + B) s says (to 1 %), on the
// RRR and on a 7-joint chain, with masses the controller does not know.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>

#include "controller/adaptive.hpp"
#include "core/chain_arm_model.hpp"
#include "core/robot_description.hpp"
#include "core/rrr_arm_model.hpp"
#include "random_chain.hpp"

using namespace rrr;

namespace {

// q_d = A sin(w t + phase) per joint: smooth, with exact derivatives.
DesiredState sinusoid(int n, double t) {
  DesiredState d{JointVector(n), JointVector(n), JointVector(n)};
  for (int i = 0; i < n; ++i) {
    const double A = 0.6 / (1.0 + 0.3 * i), w = 2.0 + 0.7 * i, ph = 0.4 * i;
    d.q[i] = A * std::sin(w * t + ph);
    d.qd[i] = A * w * std::cos(w * t + ph);
    d.qdd[i] = -A * w * w * std::sin(w * t + ph);
  }
  return d;
}

// One RK4 step of the plant's qdd = M^-1 (tau - c - g - F) with tau held.
PlantState rk4(const ArmModel& plant, const PlantState& x, const JointVector& tau, double h) {
  auto f = [&](const JointVector& q, const JointVector& qd) { return plant.forward_dynamics(q, qd, tau); };
  const JointVector k1v = x.qd, k1a = f(x.q, x.qd);
  const JointVector k2v = x.qd + 0.5 * h * k1a, k2a = f(x.q + 0.5 * h * k1v, k2v);
  const JointVector k3v = x.qd + 0.5 * h * k2a, k3a = f(x.q + 0.5 * h * k2v, k3v);
  const JointVector k4v = x.qd + h * k3a, k4a = f(x.q + h * k3v, k4v);
  PlantState y = x;
  y.q = x.q + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  y.qd = x.qd + h / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a);
  return y;
}


struct Balance {
  double v0, v_end, dissipated, worst_rise;
  long projections;
};

// Runs the law against `plant` for T s at step dt from an off-reference
// start, and returns V(0), V(T) and the integral of s^T (K_D + B) s
// (trapezoid), B the plant's viscous friction: with it the closed loop is
// M s' + C s = Y theta~ - (K_D + B) s, so V' = -s^T (K_D + B) s.
Balance lyapunov_balance(const ArmModel& plant, const ArmModel& model, const AdaptiveGains& g, double dt, double T) {
  const int n = plant.dof();
  AdaptiveController law(model, g, dt);
  const ParameterVector theta = plant.dynamic_parameters();  // the truth the law does not know
  const JointVector B = theta.tail(n);                        // b_i, the last n entries of both layouts
  PlantState x(n);
  x.q = sinusoid(n, 0.0).q + JointVector::Constant(n, 0.05);
  x.qd = sinusoid(n, 0.0).qd - JointVector::Constant(n, 0.1);
  auto V = [&](const PlantState& xs, const DesiredState& d, const ParameterVector& est) {
    const JointVector s = (xs.qd - d.qd) + g.lambda.cwiseProduct(xs.q - d.q);
    double v = 0.5 * s.dot(plant.mass_matrix(xs.q) * s);
    for (int k = 0; k < est.size(); ++k) {
      if (g.gamma[k] > 0) v += 0.5 * (est[k] - theta[k]) * (est[k] - theta[k]) / g.gamma[k];
    }
    return std::pair<double, double>(v, s.dot((g.damping + B).cwiseProduct(s)));
  };
  Balance b{0, 0, 0, 0, 0};
  auto [v, p] = V(x, sinusoid(n, 0.0), law.parameter_estimate());
  b.v0 = v;
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const JointVector tau = law.compute(sinusoid(n, t), x);
    x = rk4(plant, x, tau, dt);
    const auto [v1, p1] = V(x, sinusoid(n, t + dt), law.parameter_estimate());
    b.dissipated += 0.5 * (p + p1) * dt;
    b.worst_rise = std::max(b.worst_rise, v1 - v);
    v = v1;
    p = p1;
  }
  b.v_end = v;
  b.projections = law.projection_count();
  return b;
}

}  // namespace

TEST_CASE("on the reference with its own parameters the adaptive law is the model's inverse dynamics, and does not adapt",
          "[controller][adaptive]") {
  std::mt19937_64 rng(3);
  std::unique_ptr<ArmModel> arms[2] = {std::make_unique<RrrArmModel>(RrrParameters{}),
                                       make_arm_model(puma560_description())};
  for (const auto& arm : arms) {
    const int n = arm->dof();
    AdaptiveGains g{JointVector::Constant(n, 20.0), JointVector::Constant(n, 3.0),
                    ParameterVector::Constant(arm->parameter_count(), 5.0)};
    AdaptiveController law(*arm, g, 1e-3);
    for (int trial = 0; trial < 20; ++trial) {
      DesiredState d{test::random_joints(rng, n, 2.0), test::random_joints(rng, n, 1.5), test::random_joints(rng, n, 4.0)};
      const PlantState x{d.q, d.qd};  // e = e' = 0: s = 0, v_r = qd, a_r = qdd_d
      const ParameterVector before = law.parameter_estimate();
      const JointVector tau = law.compute(d, x);
      INFO(arm->name());
      // Newton-Euler (the PUMA) or the seed's closed form (the RRR): not the regressor.
      CHECK((tau - arm->inverse_dynamics(x.q, x.qd, d.qdd)).cwiseAbs().maxCoeff() < 1e-11);
      CHECK((law.parameter_estimate() - before).cwiseAbs().maxCoeff() == 0.0);
    }
    CHECK(law.projection_count() == 0);
  }
}

TEST_CASE("the adaptive law's Lyapunov function falls as -s^T (K_D + B) s, to 1 % of its integral, under mass error",
          "[controller][adaptive]") {
  SECTION("RRR, plant masses 20 % above the controller's") {
    // Viscous friction known to both (b not adapted), a fifth to a quarter
    // of K_D: the balance must count it.
    RrrParameters nominal;
    nominal.b1 = 0.5, nominal.b2 = 0.15, nominal.b3 = 0.02;  // N m s/rad
    RrrParameters truth = nominal;
    truth.m2 *= 1.2;
    truth.m3 *= 1.2;
    truth.I1 *= 1.2;
    const RrrArmModel plant(truth), model(nominal);
    AdaptiveGains g{JointVector::Constant(3, 10.0), JointVector(3), ParameterVector()};
    g.damping << 2.0, 0.6, 0.1;  // N m s/rad
    // Gamma_k = c theta_k^2, c 1/(N m rad): each estimate moves in proportion
    // to its own size (b1..b3, the same in both: not adapted, left out of V); c
    // = 20 moves them well within the run and none leaves the physical set
    // (the projection, not a move in Gamma's metric, stays idle).
    g.gamma = 20.0 * model.dynamic_parameters().cwiseAbs2();
    g.gamma.tail(3).setZero();
    const Balance b = lyapunov_balance(plant, model, g, 1e-4, 3.0);
    WARN("RRR: V(0) " << b.v0 << ", V(T) " << b.v_end << ", dissipated " << b.dissipated << ", imbalance "
         << std::abs(b.v_end - b.v0 + b.dissipated) / b.dissipated << " of it, worst rise " << b.worst_rise);
    REQUIRE(b.projections == 0);         // the argument is for the law without projection (adaptive.hpp)
    CHECK(b.v_end < 0.5 * b.v0);         // it did decrease: measured 0.015 V(0) after 3 s
    // Measured 4.5e-3 of the integral here and 2.4e-3 on the chain at dt =
    // 1e-4 s (the Euler step of theta^ and the held tau; at 5e-5 s it halved,
    // measured once without B): the bound is 1e-2, twice the larger. Leaving
    // B out of the balance gives 0.24 on both; a sign error in the adaptation
    // makes V grow a thousandfold.
    CHECK(std::abs(b.v_end - b.v0 + b.dissipated) < 1e-2 * b.dissipated);
    CHECK(b.worst_rise < 1e-6 * b.v0);   // never rises: measured 0 (no step of 30000 raised V)
  }
  SECTION("7-joint chain with random placements, every link 20 % heavier than the controller's") {
    std::mt19937_64 rng(11);
    const ChainModel<7> nominal = test::random_seven_joint_chain(rng);
    ChainModel<7> nominal_b = nominal;
    for (auto& body : nominal_b.bodies) body.B = 0.5;  // N m s/rad: a fifth of the dissipation, known to both
    ChainModel<7> heavy = nominal_b;
    for (auto& body : heavy.bodies) {
      body.m *= 1.2;
      body.I *= 1.2;
    }
    const ChainArmModel<7> plant(heavy, "heavy"), model(nominal_b, "nominal");
    AdaptiveGains g{JointVector::Constant(7, 10.0), JointVector::Constant(7, 2.0), ParameterVector()};
    g.gamma = 1.0 * model.dynamic_parameters().cwiseAbs2();  // c = 20 here leaves the set (8027 projections)
    g.gamma.tail(14).setZero();  // G^2 Jm and B: the same in both, left out of V
    const Balance b = lyapunov_balance(plant, model, g, 1e-4, 1.5);
    WARN("7-joint chain: V(0) " << b.v0 << ", V(T) " << b.v_end << ", dissipated " << b.dissipated << ", imbalance "
         << std::abs(b.v_end - b.v0 + b.dissipated) / b.dissipated << " of it, worst rise " << b.worst_rise);
    REQUIRE(b.projections == 0);
    CHECK(b.v_end < 0.8 * b.v0);  // measured 0.62 V(0) after 1.5 s
    CHECK(std::abs(b.v_end - b.v0 + b.dissipated) < 1e-2 * b.dissipated);
    CHECK(b.worst_rise < 1e-6 * b.v0);  // measured 0
  }
}
