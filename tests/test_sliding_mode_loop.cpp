// Sliding mode in closed loop (offline, the shipped RRR configuration): the
// boundary layer's error bound under model error, and chattering.
#include <catch2/catch.hpp>

#include <cmath>

#include "loop/summary.hpp"
#include "loop_fixtures.hpp"

using namespace rrr;

namespace {
struct Run {
  LoopResult result;
  std::vector<TickSample> samples;
};

Run run_with_samples(const LoopConfig& c) {
  SpscRing<TickSample> ring(static_cast<std::size_t>(c.ticks()) + 2);
  Run r{test::run_loop(c, &ring), {}};
  TickSample s;
  while (ring.try_pop(s)) r.samples.push_back(s);
  return r;
}

// The shipped RRR demo, its first 3 s, with the plant's link masses 20 %
// above the controller's (the controller keeps the nominal model: only the
// plant's parameters change).
LoopConfig mismatched_rrr() {
  LoopConfig c = test::default_config();
  c.duration_s = 3.0;
  c.robot.rrr_closed_form->m2 *= 1.2;
  c.robot.rrr_closed_form->m3 *= 1.2;
  return c;
}

// Gains per joint. K_i above the mismatch torque of joint i (measured below,
// and checked: 0.73, 0.18, 0.0 N m), and the layer wide enough that its
// slope K_i / phi_i keeps the sampled loop smooth: inside the layer
// s_(k+1) ~ (1 - dt (M^-1)_ii K_i / phi_i) s_k, and (M^-1)_ii of the RRR is
// 10.9, 47.5, 200 1/(kg m^2), so dt (M^-1)_ii K_i / phi_i = 0.5, 0.48, 0.5
// at 1 kHz (a factor 2 below where it oscillates, at 1).
SlidingModeGains gains(double phi_scale) {
  SlidingModeGains g = SlidingModeGains::uniform(3, 20.0, 0.0, 0.0);
  g.k << 1.5, 0.5, 0.1;              // N m
  g.phi << 0.033, 0.05, 0.04;        // rad/s
  g.phi *= phi_scale;
  return g;
}

LoopConfig sliding(LoopConfig c, double phi_scale) {
  c.controller = ControllerType::kSlidingMode;
  c.sliding_mode = gains(phi_scale);
  return c;
}

// sum_k |tau_k - tau_(k-1)| over every joint, N m.
double torque_total_variation(const std::vector<TickSample>& samples, int n) {
  double tv = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    for (int i = 0; i < n; ++i) tv += std::abs(samples[k].tau[i] - samples[k - 1].tau[i]);
  }
  return tv;
}
}  // namespace

TEST_CASE("sliding mode keeps the error within phi / lambda under 20 % mass error, where computed torque does not",
          "[control][sliding_mode]") {
  const LoopConfig base = mismatched_rrr();
  const int n = base.dof();
  const LoopConfig c = sliding(base, 1.0);
  const SlidingModeGains& g = c.sliding_mode;
  REQUIRE(c.controller_robot.rrr_closed_form->m2 != c.robot.rrr_closed_form->m2);  // the controller does not know
  // K above the uncertainty bound: the mismatch torque the robust term must
  // dominate, (M - M^) a_r + (C - C^) v_r + (g - g^), per joint along the run
  // (plant and controller models at the measured state).
  const auto plant = c.plant_model();
  const auto model = c.controller_arm_model();
  const Run sm = run_with_samples(c);
  REQUIRE(sm.result.reason == StopReason::kCompleted);
  REQUIRE(static_cast<long>(sm.samples.size()) == sm.result.ticks);
  JointVector mismatch_max = JointVector::Zero(n);
  double last_outside_s = 0.0;  // the last time some |s_i| > phi_i: the end of the reaching phase
  for (const TickSample& t : sm.samples) {
    JointVector q(n), qd(n), e(n), ed(n);
    for (int i = 0; i < n; ++i) {
      q[i] = t.q[i], qd[i] = t.qd[i];
      e[i] = t.q[i] - t.q_d[i], ed[i] = t.qd[i] - t.qd_d[i];
    }
    const JointVector s = ed + g.lambda.cwiseProduct(e);
    const JointVector v_r = JointVector::Map(t.qd_d, n) - g.lambda.cwiseProduct(e);
    const JointVector a_r = JointVector::Map(t.qdd_d, n) - g.lambda.cwiseProduct(ed);
    const JointVector delta = (plant->mass_matrix(q) - model->mass_matrix(q)) * a_r +
                              (plant->coriolis_matrix(q, qd) - model->coriolis_matrix(q, qd)) * v_r +
                              plant->gravity_terms(q) - model->gravity_terms(q);
    mismatch_max = mismatch_max.cwiseMax(delta.cwiseAbs());
    if ((s.cwiseAbs().array() > g.phi.array()).any()) last_outside_s = t.t;
  }
  // |e_i| <= phi_i / lambda_i once |s_i| <= phi_i (e_i' + lambda_i e_i = s_i).
  const JointVector bound = g.phi.cwiseQuotient(g.lambda);
  const double settle = last_outside_s + 10.0 / g.lambda.minCoeff();  // e's own transient, e^-10, is gone
  JointVector e_max_after = JointVector::Zero(n);
  double sm_sq = 0.0;
  for (const TickSample& t : sm.samples) {
    for (int i = 0; i < n; ++i) {
      if (t.t >= settle) e_max_after[i] = std::max(e_max_after[i], std::abs(t.error[i]));
      sm_sq += t.error[i] * t.error[i];
    }
  }
  const Run ct = run_with_samples(base);
  REQUIRE(ct.result.reason == StopReason::kCompleted);
  double ct_sq = 0.0;
  for (const TickSample& t : ct.samples) {
    for (int i = 0; i < n; ++i) ct_sq += t.error[i] * t.error[i];
  }
  const double sm_rms = std::sqrt(sm_sq / (n * sm.samples.size())), ct_rms = std::sqrt(ct_sq / (n * ct.samples.size()));
  WARN("sliding mode (lambda " << g.lambda.transpose() << " 1/s, K " << g.k.transpose() << " N m, phi "
       << g.phi.transpose() << " rad/s), 20 % mass error: mismatch torque max " << mismatch_max.transpose()
       << " N m; |s| > phi last at " << last_outside_s << " s; max |e| after " << settle << " s "
       << e_max_after.transpose() << " rad against phi / lambda = " << bound.transpose() << " rad (ratio "
       << e_max_after.cwiseQuotient(bound).transpose() << "); max |e| " << sm.result.err_max.transpose()
       << " rad, RMS " << sm_rms << " rad; computed torque max |e| " << ct.result.err_max.transpose() << " rad, RMS "
       << ct_rms << " rad");
  CHECK((g.k.array() > mismatch_max.array()).all());  // the premise: K dominates the uncertainty
  // Measured: last_outside_s = 0 s (the run starts on the reference at rest
  // and |s_i| never leaves phi_i: no reaching phase at all); 0.5 s is slack.
  CHECK(last_outside_s < 0.5);                         // the reaching phase is short
  CHECK((e_max_after.array() <= bound.array()).all()); // the boundary layer's bound
  CHECK((sm.result.err_max.array() <= bound.array()).all());
  // The law earns its place: computed torque on the same run errs more.
  // Measured: max |e| 8.1e-4, 9.0e-4, 5.6e-7 rad (ratios 0.49, 0.36, 3e-4 of
  // phi / lambda), RMS 6.1e-4 rad; computed torque 1.4e-2, 1.1e-2, 1.3e-5 rad,
  // RMS 6.7e-3 rad, outside the bound on joints 1 and 2.
  CHECK((ct.result.err_max.array() > bound.array()).any());
  CHECK(ct.result.err_max.maxCoeff() > sm.result.err_max.maxCoeff());
  CHECK(ct_rms > sm_rms);
}

TEST_CASE("pure switching (phi = 0) chatters: its torque's total variation exceeds the boundary layer's",
          "[control][sliding_mode]") {
  const LoopConfig base = mismatched_rrr();
  const Run layer = run_with_samples(sliding(base, 1.0));
  const Run switching = run_with_samples(sliding(base, 0.0));
  REQUIRE(layer.result.reason == StopReason::kCompleted);
  REQUIRE(switching.result.reason == StopReason::kCompleted);
  const double tv_layer = torque_total_variation(layer.samples, base.dof());
  const double tv_switching = torque_total_variation(switching.samples, base.dof());
  // The loop's own count (LoopResult::torque_variation, the summary's
  // torque_total_variation_nm) is the samples' sum, joint by joint summed.
  CHECK(layer.result.torque_variation.sum() == Approx(tv_layer).epsilon(1e-12));
  CHECK(switching.result.torque_variation.sum() == Approx(tv_switching).epsilon(1e-12));
  WARN("torque total variation over " << base.duration_s << " s: phi = 0 " << tv_switching << " N m, phi > 0 " << tv_layer << " N m (ratio " << tv_switching / tv_layer << "); max |e| " << switching.result.err_max.maxCoeff()
       << " and " << layer.result.err_max.maxCoeff() << " rad");
  // Measured: 8297 N m against 4.73 N m, ratio 1755; the bound asks for 10.
  // phi = 0's max |e| (printed, the README's 6.5e-4 rad): 6.54e-4 rad.
  CHECK(tv_switching > 10.0 * tv_layer);
}

TEST_CASE("controller.type sliding_mode reads lambda, k and phi per joint, names a wrong one, and the summary gives them",
          "[control][config][sliding_mode]") {
  const LoopConfig c = parse_loop_config(
      R"({"controller": {"type": "sliding_mode", "lambda": [10, 20, 30], "k": [1, 0, 2], "phi": [0.1, 0, 0.3]}})", "sm");
  CHECK(c.controller == ControllerType::kSlidingMode);
  CHECK(c.sliding_mode.lambda == Vector3(10, 20, 30));
  CHECK(c.sliding_mode.k == Vector3(1, 0, 2));
  CHECK(c.sliding_mode.phi == Vector3(0.1, 0, 0.3));
  // lambda left out: its default 20 1/s, one per joint of the robot (6 for the PUMA).
  const LoopConfig puma = parse_loop_config(
      R"({"robot": "puma560", "controller": {"type": "sliding_mode", "k": [1, 1, 1, 1, 1, 1], "phi": [1, 1, 1, 1, 1, 1]}})",
      "puma");
  CHECK(puma.sliding_mode.lambda == JointVector::Constant(6, 20.0));
  // k and phi have no default: a missing one is named, with what it is.
  CHECK_THROWS_WITH(parse_loop_config(R"({"controller": {"type": "sliding_mode", "phi": [1, 1, 1]}})", "no k"),
                    Catch::Contains("controller.k: sliding_mode needs the robust gain per joint, N m"));
  CHECK_THROWS_WITH(parse_loop_config(R"({"controller": {"type": "sliding_mode", "k": [1, 1, 1]}})", "no phi"),
                    Catch::Contains("controller.phi: sliding_mode needs the boundary layer's width per joint, rad/s"));
  // The PD gains are not sliding mode's: an error, not silently ignored.
  for (const char* key : {"kp", "kd", "natural_frequency", "damping_ratio"}) {
    const std::string config = std::string(R"({"controller": {"type": "sliding_mode", "k": [1, 1, 1], "phi": [1, 1, 1], ")") +
                               key + R"(": [1, 1, 1]}})";
    INFO(config);
    CHECK_THROWS_WITH(parse_loop_config(config, "pd"),
                      Catch::Contains(std::string("controller.") + key + ": not a key of sliding_mode (its gains are lambda, k, phi)"));
  }
  for (auto [text, key] : {std::pair<const char*, const char*>{R"("lambda": [0, 1, 1], "k": [1, 1, 1], "phi": [1, 1, 1])", "controller.lambda"},
                           {R"("lambda": [1, 1], "k": [1, 1, 1], "phi": [1, 1, 1])", "controller.lambda"},
                           {R"("k": [1, -1, 1], "phi": [1, 1, 1])", "controller.k"},
                           {R"("k": [1, 1, 1], "phi": [1, 1, -0.1])", "controller.phi"},
                           {R"("k": [1, 1, 1], "phi": "wide")", "controller.phi"}}) {
    const std::string config = std::string(R"({"controller": {"type": "sliding_mode", )") + text + "}}";
    INFO(config);
    CHECK_THROWS_WITH(parse_loop_config(config, "bad"), Catch::Contains(key));
  }
  // The keys belong to sliding mode: under another law they are unknown.
  CHECK_THROWS_WITH(parse_loop_config(R"({"controller": {"type": "computed_torque", "phi": [1, 1, 1]}})", "ct"),
                    Catch::Contains("controller.phi"));
  LoopConfig run = c;
  run.offline = true;
  run.progress = false;
  run.duration_s = 0.01;
  const nlohmann::json j = summary_json(run, test::run_loop(run));
  CHECK(j["controller"] == "sliding_mode");
  CHECK(j["controller_gains"]["lambda"] == nlohmann::json({10.0, 20.0, 30.0}));
  CHECK(j["controller_gains"]["k"] == nlohmann::json({1.0, 0.0, 2.0}));
  CHECK(j["controller_gains"]["phi"] == nlohmann::json({0.1, 0.0, 0.3}));
  const std::string text = summary_text(j);
  CHECK_THAT(text, Catch::Contains("controller gains   sliding_mode: lambda 10 20 30 1/s, k 1 0 2 N m, phi 0.1 0 0.3 rad/s"));
}

TEST_CASE("on the PUMA 560 with a 2 kg payload the controller does not know, sliding mode stays within phi / lambda",
          "[control][sliding_mode]") {
  // The shipped PUMA demo's first 3 s; the payload is the plant's only
  // (plant.model), the controller keeps the nominal PUMA.
  LoopConfig base = test::puma_config();
  base.duration_s = 3.0;
  base.plant_model_options.payload_kg = 2.0;
  const int n = base.dof();
  LoopConfig c = base;
  c.controller = ControllerType::kSlidingMode;
  SlidingModeGains& g = c.sliding_mode;
  g = SlidingModeGains::uniform(n, 20.0, 0.0, 0.0);
  // K_i above the payload's torque on joint i (2 kg at 0.1 m from the wrist:
  // up to 2 N m on joint 5; 8 N m of gravity on joint 2 at q = 0), and each
  // layer's slope K_i / phi_i set as on the RRR: dt (M^-1)_ii K_i / phi_i = 0.5.
  g.k << 12.0, 15.0, 6.0, 1.0, 3.0, 0.5;  // N m
  const auto model = c.controller_arm_model();
  const JointVector m_inv = model->mass_matrix(base.initial.q).inverse().diagonal();
  g.phi = g.k.cwiseProduct(m_inv) * (c.period_s() / 0.5);  // rad/s
  const auto plant = c.plant_model();
  const Run sm = run_with_samples(c);
  REQUIRE(sm.result.reason == StopReason::kCompleted);
  // The premise, K above the mismatch the robust term meets, as on the RRR:
  // Delta = (M - M^) a_r + (C - C^) v_r + (g - g^) + (F - F^)(v_r) at the
  // measured state, per joint along the run.
  JointVector mismatch_max = JointVector::Zero(n);
  for (const TickSample& t : sm.samples) {
    const JointVector q = JointVector::Map(t.q, n), qd = JointVector::Map(t.qd, n);
    const JointVector e = q - JointVector::Map(t.q_d, n), ed = qd - JointVector::Map(t.qd_d, n);
    const JointVector v_r = JointVector::Map(t.qd_d, n) - g.lambda.cwiseProduct(e);
    const JointVector a_r = JointVector::Map(t.qdd_d, n) - g.lambda.cwiseProduct(ed);
    const JointVector delta = (plant->mass_matrix(q) - model->mass_matrix(q)) * a_r +
                              (plant->coriolis_matrix(q, qd) - model->coriolis_matrix(q, qd)) * v_r +
                              plant->gravity_terms(q) - model->gravity_terms(q) + plant->friction_terms(v_r) -
                              model->friction_terms(v_r);
    mismatch_max = mismatch_max.cwiseMax(delta.cwiseAbs());
  }
  const JointVector bound = g.phi.cwiseQuotient(g.lambda);
  const LoopResult ct = test::run_loop(base);
  REQUIRE(ct.reason == StopReason::kCompleted);
  WARN("PUMA, 2 kg payload unknown to the controller: mismatch torque max " << mismatch_max.transpose()
       << " N m against K " << g.k.transpose() << " N m (margin K / mismatch " << g.k.cwiseQuotient(mismatch_max).transpose()
       << "); phi " << g.phi.transpose() << " rad/s; sliding mode max |e| " << sm.result.err_max.transpose()
       << " rad against phi / lambda " << bound.transpose() << " rad; computed torque max |e| " << ct.err_max.transpose()
       << " rad");
  // Measured (the chain's C^): mismatch max 0.31, 8.56, 1.99, 0.14, 0.71,
  // 3e-17 N m, so K / mismatch = 38, 1.75, 3.0, 7.3, 4.2, (1e16): the
  // tightest margin is joint 2's, 1.75. Max |e| 7.3e-6, 1.3e-4, 1.7e-4,
  // 6.6e-5, 3.9e-4, 1.5e-7 rad against phi / lambda 2.8e-4, 2.2e-4, 5.2e-4,
  // 4.9e-4, 1.65e-3, 2.4e-4; computed torque 3.0e-4, 3.2e-3, 5.0e-3, 1.7e-3,
  // 9.7e-3, 3.2e-6 rad.
  CHECK((g.k.array() > mismatch_max.array()).all());
  CHECK((sm.result.err_max.array() <= bound.array()).all());
  CHECK(ct.err_max.maxCoeff() > 10.0 * sm.result.err_max.maxCoeff());
}

TEST_CASE("started off the surface, the telemetry's s is e' + Lambda e of the arm's own motion and reaches the layer",
          "[control][sliding_mode][telemetry]") {
  // The 20 % mass error run, but started with joint rates the reference does
  // not have (it starts at rest): s(0) = qd(0), well outside phi.
  LoopConfig c = sliding(mismatched_rrr(), 1.0);
  c.duration_s = 1.0;
  c.initial.qd = Eigen::Vector3d(0.4, -0.4, 0.4);
  const int n = c.dof();
  const SlidingModeGains& g = c.sliding_mode;
  const Run r = run_with_samples(c);
  REQUIRE(r.result.reason == StopReason::kCompleted);
  REQUIRE(r.samples.size() > 10);
  const double dt = c.period_s();
  // s from the true motion alone (ideal sensors: measured = true): the
  // central difference of e = q_true - q_d, not the rates the loop used.
  double diff_max = 0.0, s_max = 0.0, reached = -1.0;
  for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
    const TickSample &a = r.samples[k - 1], &t = r.samples[k], &b = r.samples[k + 1];
    REQUIRE(t.sliding_joints == n);
    bool inside = true;
    for (int i = 0; i < n; ++i) {
      const double e = t.q_true[i] - t.q_d[i];
      const double ed = ((b.q_true[i] - b.q_d[i]) - (a.q_true[i] - a.q_d[i])) / (2 * dt);
      diff_max = std::max(diff_max, std::abs(t.sliding[i] - (ed + g.lambda[i] * e)));
      s_max = std::max(s_max, std::abs(t.sliding[i]));
      inside = inside && std::abs(t.sliding[i]) <= g.phi[i];
    }
    if (inside && reached < 0) reached = t.t;
    if (reached >= 0) CHECK(inside);  // the layer, once reached, holds (K dominates the mismatch)
  }
  for (int i = 0; i < n; ++i) CHECK(std::abs(r.samples[0].sliding[i] - c.initial.qd[i]) < 1e-12);  // s(0) = qd(0)
  WARN("max |s - (e' + Lambda e)| " << diff_max << " rad/s of max |s| " << s_max << " rad/s; in the layer from t = "
                                     << reached << " s");
  // Measured: differences 4.2e-3 rad/s (the central difference's error
  // while s slides in, e'' ~ 20 rad/s^2) of max |s| 0.38 rad/s from tick 1
  // on; bound 1e-2 rad/s (2.4x). e taken as q_d - q in the loop's s gives
  // 0.13 rad/s (tried).
  CHECK(s_max > 0.3);
  CHECK(diff_max < 1e-2);
  // The reaching phase: |s| falls from 0.4 rad/s to phi at a rate of about
  // K_i (M^-1)_ii (16 to 24 rad/s^2 on joints 1 and 2): about 20 ms.
  // Measured: in the layer from 0.018 s; bound 0.1 s.
  CHECK(reached > 0.0);
  CHECK(reached < 0.1);
}
