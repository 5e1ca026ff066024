// The adaptive law in closed loop (offline, the shipped RRR configuration,
// through controller.type "adaptive"): steady-state error under a 20 % mass
// error the controller does not know, the gravity parameters' convergence,
// and the summary's account of theta^ and of the projection.
#include <catch2/catch.hpp>

#include <cmath>

#include "loop/summary.hpp"
#include "loop_fixtures.hpp"

using namespace rrr;

namespace {

// The shipped demo (8.5 s of motion, then held to 10 s), the plant's link
// masses 20 % above the controller's nominal.
LoopConfig mismatched_rrr() {
  LoopConfig c = test::default_config();
  c.robot.rrr_closed_form->m2 *= 1.2;
  c.robot.rrr_closed_form->m3 *= 1.2;
  return c;
}

// K_D = 20 M^_ii(0) per joint (M^ diag 0.132, 0.0303, 0.005 kg m^2): the
// same 20 1/s bandwidth in s as the shipped computed torque's wn; Gamma_k =
// 100 theta_k(0)^2.
LoopConfig adaptive(LoopConfig c) {
  c.controller = ControllerType::kAdaptive;
  c.adaptive.lambda = JointVector::Constant(3, 20.0);
  c.adaptive.damping = JointVector(3);
  c.adaptive.damping << 2.6, 0.6, 0.1;  // N m s/rad
  c.adaptive.gamma.clear();
  c.adaptive.gamma_relative = 100.0;
  return c;
}

// max |e_i| over the samples with t >= t0, rad.
JointVector max_error_after(const std::vector<TickSample>& samples, int n, double t0) {
  JointVector m = JointVector::Zero(n);
  for (const TickSample& s : samples) {
    if (s.t < t0) continue;
    for (int i = 0; i < n; ++i) m[i] = std::max(m[i], std::abs(s.error[i]));
  }
  return m;
}

std::vector<TickSample> run(const LoopConfig& c, LoopResult& r) {
  SpscRing<TickSample> ring(static_cast<std::size_t>(c.ticks()) + 2);
  r = test::run_loop(c, &ring);
  std::vector<TickSample> out;
  TickSample s;
  while (ring.try_pop(s)) out.push_back(s);
  return out;
}

}  // namespace

TEST_CASE("under a 20 % mass error it does not know, the adaptive law holds the goal below 1e-5 rad; computed torque misses by 1e-2",
          "[control][adaptive]") {
  const LoopConfig base = mismatched_rrr();
  REQUIRE(base.controller_robot.rrr_closed_form->m2 != base.robot.rrr_closed_form->m2);  // the controller does not know
  LoopResult ad_r, ct_r;
  const auto ad = run(adaptive(base), ad_r);
  const auto ct = run(base, ct_r);
  REQUIRE(ad_r.reason == StopReason::kCompleted);
  REQUIRE(ct_r.reason == StopReason::kCompleted);
  // The hold: the trajectory ends at 8.5 s; the last 0.5 s is the steady state.
  const JointVector ad_ss = max_error_after(ad, 3, 9.5), ct_ss = max_error_after(ct, 3, 9.5);
  WARN("20 % mass error, steady state (t >= 9.5 s) max |e|: adaptive " << ad_ss.transpose() << " rad, computed torque "
       << ct_ss.transpose() << " rad; whole run: adaptive " << ad_r.err_max.transpose() << ", computed torque "
       << ct_r.err_max.transpose() << " rad; projection ticks " << ad_r.adaptation.projection_ticks);
  // Measured: adaptive 1.1e-9, 1.3e-8, 2.5e-13 rad; computed torque 1.4e-2,
  // 1.9e-3 rad on joints 1 and 2 (the gravity it underestimates, over Kp).
  CHECK(ad_ss.maxCoeff() < 1e-5);  // the goal
  CHECK(ct_ss.head(2).minCoeff() > 1e-3);
  CHECK(ad_r.err_max.head(2).maxCoeff() < ct_r.err_max.head(2).maxCoeff());
}

TEST_CASE("held at rest, the gravity parameters converge to the plant's: theta2 = L3 m3 / 2, theta5 = (m2/2 + m3) L2",
          "[control][adaptive]") {
  const LoopConfig c = adaptive(mismatched_rrr());
  LoopResult r;
  (void)run(c, r);
  REQUIRE(r.adaptation.active);
  // By hand, plant m2 = 0.96 kg, m3 = 0.6 kg, L2 = 0.4 m, L3 = 0.35 m:
  // theta2 = 0.35 * 0.6 / 2 = 0.105 kg m; theta5 = (0.48 + 0.6) * 0.4 = 0.432 kg m.
  // The controller starts from the nominal 0.0875 and 0.36.
  CHECK(r.adaptation.initial[1] == Approx(0.0875));
  CHECK(r.adaptation.initial[4] == Approx(0.36));
  CHECK(r.adaptation.final[1] == Approx(0.105).epsilon(1e-4));
  CHECK(r.adaptation.final[4] == Approx(0.432).epsilon(1e-4));
  // The summary names each estimate with the plant's value beside it.
  const nlohmann::json j = summary_json(c, r);
  REQUIRE(j.contains("adaptation"));
  const auto& p = j["adaptation"]["parameters"];
  REQUIRE(p.size() == 8);
  CHECK(p[4]["name"] == "theta5 = (m2/2 + m3) L2 [kg m]");
  CHECK(p[4]["plant"].get<double>() == Approx(0.432));
  CHECK(p[4]["final"].get<double>() == Approx(0.432).epsilon(1e-4));
  CHECK(j["adaptation"]["projection_ticks"] == r.adaptation.projection_ticks);
  CHECK(j["controller_gains"]["gamma_relative"] == 100.0);
}

TEST_CASE("the adaptive law's own keys: a missing damping or gamma, and a wrong count, are errors naming the key",
          "[control][adaptive]") {
  // (The JSON-level errors, another law's key among them: test_rrr_control_cli.)
  LoopConfig c = adaptive(test::default_config());
  c.adaptive.damping.resize(0);
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("controller.damping"));
  c = adaptive(test::default_config());
  c.adaptive.gamma_relative = -1.0;
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("controller.gamma"));
  c.adaptive.gamma = {1.0, 2.0};  // 2 for the RRR's 8 parameters
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("2 entries for the controller model's 8 parameters"));
  c.adaptive.gamma = {1.0};
  CHECK_NOTHROW(validate_loop_config(c));
}
