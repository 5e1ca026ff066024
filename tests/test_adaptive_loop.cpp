// The adaptive law in closed loop (offline, the shipped RRR configuration,
// through controller.type "adaptive"): steady-state error under a 20 % mass
// error the controller does not know, the gravity parameters' convergence,
// and the summary's account of theta^ and of the projection.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "loop/control_law.hpp"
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

TEST_CASE("under a 20 % mass error it does not know, the adaptive law holds the goal below 1e-5 rad, and computed torque misses by more than 1e-3",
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
  CHECK(ad_ss.maxCoeff() < 1e-5);  // the issue's goal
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
  c.adaptive.gamma_relative = 5.0;  // both, set in code
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("give gamma or gamma_relative, not both"));
  c.adaptive.gamma.clear();
  c.adaptive.gamma_relative = std::nan("");
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("controller.gamma_relative: must be finite"));
}

TEST_CASE("the projection is never silent: where it acts the result, the JSON and the text all count it",
          "[control][adaptive]") {
  // A uniform Gamma = 10 adapts b1..b3 too, whose truth (0) is on the set's
  // edge: every dip below 0 is clamped (measured: 2583 of 10000 ticks).
  LoopConfig c = adaptive(mismatched_rrr());
  c.adaptive.gamma_relative = -1.0;
  c.adaptive.gamma = {10.0};
  LoopResult r;
  (void)run(c, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.adaptation.projection_ticks > 100);
  CHECK(r.adaptation.projected_constraints >= r.adaptation.projection_ticks);
  CHECK(r.adaptation.adapted == 8);
  for (int k = 5; k < 8; ++k) CHECK(r.adaptation.final[k] >= 0.0);  // b^ kept physical
  const nlohmann::json j = summary_json(c, r);
  CHECK(j["adaptation"]["projection_ticks"] == r.adaptation.projection_ticks);
  const std::string text = summary_text(j);
  CHECK(text.find("8 of 8 parameters adapted (Gamma_k > 0); projection acted on " +
                  std::to_string(r.adaptation.projection_ticks) + " ticks") != std::string::npos);
}

TEST_CASE("on the PUMA the nominal's link 1 (Izz alone) is projected once at the start, 10 % inside, and reported",
          "[control][adaptive]") {
  LoopConfig c = test::puma_config();
  c.duration_s = 0.5;
  c.controller = ControllerType::kAdaptive;
  c.adaptive.lambda = JointVector::Constant(6, 20.0);
  c.adaptive.damping = 20.0 * c.controller_arm_model()->mass_matrix(c.initial.q).diagonal();
  c.adaptive.gamma_relative = 100.0;
  LoopResult r;
  (void)run(c, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.adaptation.start_projections == 1);
  CHECK(r.adaptation.initial[4] == Approx(0.1925).margin(1e-12));  // Ixx_1 (test_parameter_projection by hand)
  CHECK(r.adaptation.initial[9] == Approx(0.35).margin(1e-12));    // Izz_1 kept
  // The nominal's zero entries (link 1's mass and products, every B, ...) are not adapted under gamma_relative.
  CHECK(r.adaptation.adapted < 72);
  const nlohmann::json j = summary_json(c, r);
  CHECK(j["adaptation"]["start_projections"] == 1);
  CHECK(j["adaptation"]["parameters"][4]["plant"].get<double>() == 0.0);  // the plant's own Ixx_1, as Armstrong gives it
  CHECK(summary_text(j).find("1 at the start (the nominal's own)") != std::string::npos);
}

TEST_CASE("the plant's values are left out where they are not what theta^ converges to, and the summary says why",
          "[control][adaptive]") {
  LoopConfig c = adaptive(mismatched_rrr());
  c.duration_s = 0.2;
  c.robot.rrr_closed_form->L2 = 0.45;  // the plant's L2; the controller's Y takes its own 0.4 as known
  LoopResult r;
  (void)run(c, r);
  const nlohmann::json j = summary_json(c, r);
  CHECK(j["adaptation"]["parameters"][0]["plant"].is_null());
  CHECK(j["adaptation"]["plant_values"].get<std::string>().find("L2 or g differ") != std::string::npos);
}

TEST_CASE("the adaptive keys from JSON reach the law: lambda, damping and one gamma per parameter",
          "[control][adaptive]") {
  const LoopConfig c = parse_loop_config(
      R"({"controller": {"type": "adaptive", "lambda": [10, 12, 14], "damping": [2.6, 0.6, 0.1],
                         "gamma": [1, 2, 3, 4, 5, 6, 7, 8]}})",
      "test");
  CHECK(c.controller == ControllerType::kAdaptive);
  CHECK(c.adaptive.lambda[1] == 12.0);
  CHECK(c.adaptive.damping[2] == 0.1);
  REQUIRE(c.adaptive.gamma.size() == 8);
  CHECK(c.adaptive.gamma[7] == 8.0);
  const LoopConfig r = parse_loop_config(
      R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1], "gamma_relative": 50}})", "test");
  CHECK(r.adaptive.gamma_relative == 50.0);
  CHECK(r.adaptive.gamma.empty());
  CHECK(r.adaptive.lambda == JointVector::Constant(3, 20.0));  // the default
}

TEST_CASE("gamma by parameter name: the named adapt, the others keep their nominal, an unknown name is an error",
          "[control][adaptive][config]") {
  const LoopConfig c = parse_loop_config(
      R"({"robot": "puma560", "controller": {"type": "adaptive", "damping": [1, 1, 1, 1, 1, 1],
                                             "gamma": {"m_6": 5000, "mr_z_6": 100}}})",
      "test");
  REQUIRE(c.adaptive.gamma.size() == 72);
  // m_6 and mr_z_6 are entries 50 and 53 (link 6's block of ten starts at 50).
  CHECK(c.adaptive.gamma[50] == 5000.0);
  CHECK(c.adaptive.gamma[53] == 100.0);
  double others = 0.0;
  for (std::size_t k = 0; k < c.adaptive.gamma.size(); ++k) {
    if (k != 50 && k != 53) others += c.adaptive.gamma[k];
  }
  CHECK(others == 0.0);
  // The RRR's names are "theta2 = L3 m3 / 2 [kg m]": the symbol is theta2.
  const LoopConfig rrr = parse_loop_config(
      R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1], "gamma": {"theta2": 7}}})", "test");
  REQUIRE(rrr.adaptive.gamma.size() == 8);
  CHECK(rrr.adaptive.gamma[1] == 7.0);
  CHECK_THROWS_WITH(parse_loop_config(R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1],
                                                          "gamma": {"m_7": 1}}})",
                                      "test"),
                    Catch::Contains("controller.gamma.m_7: not a parameter of the controller's model") &&
                        Catch::Contains("\"theta1\""));
  CHECK_THROWS_WITH(parse_loop_config(R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1],
                                                          "gamma": {"theta2": -1}}})",
                                      "test"),
                    Catch::Contains("controller.gamma.theta2"));
  CHECK_THROWS_WITH(parse_loop_config(R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1],
                                                          "gamma": {}}})",
                                      "test"),
                    Catch::Contains("controller.gamma: must be a number"));
}

TEST_CASE("the shipped adaptive PUMA identifies a 4 kg payload it is not told: after the first segment within 2x the "
          "exact model's error, the mass within 5 %",
          "[control][adaptive][puma]") {
  std::ifstream in(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  std::stringstream text;
  text << in.rdbuf();
  LoopConfig c = parse_loop_config(text.str(), "puma560_adaptive_payload.json");
  c.offline = true;
  c.progress = false;
  REQUIRE(c.controller == ControllerType::kAdaptive);
  const double m6 = 0.09;  // kg, link 6 in Armstrong, Khatib and Burdick (1986), Table 4
  // Really unknown: the controller's model has link 6 alone, the plant link 6 and 4 kg.
  REQUIRE(c.controller_arm_model()->dynamic_parameters()[50] == Approx(m6).margin(1e-12));
  REQUIRE(c.plant_model()->dynamic_parameters()[50] == Approx(m6 + 4.0).margin(1e-12));
  // The exact model for comparison: computed torque told the payload, on the same trajectory.
  nlohmann::json exact = nlohmann::json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  exact["controller"] = {{"type", "computed_torque"}, {"model", {{"payload_kg", 4.0}, {"payload_com_m", {0.0, 0.0, 0.1}}}}};
  LoopConfig e = parse_loop_config(exact.dump(), "exact model");
  e.offline = true;
  e.progress = false;
  // And the same law, its gains and all, told the payload and not adapting (Gamma = 0).
  nlohmann::json same = nlohmann::json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  same["controller"]["model"] = exact["controller"]["model"];
  same["controller"]["gamma"] = 0.0;
  LoopConfig sl = parse_loop_config(same.dump(), "the same law, exact model");
  sl.offline = true;
  sl.progress = false;
  LoopResult ad_r, ex_r, sl_r;
  const auto ad = run(c, ad_r);
  const auto ex = run(e, ex_r);
  const auto sa = run(sl, sl_r);
  REQUIRE(ad_r.reason == StopReason::kCompleted);
  REQUIRE(ex_r.reason == StopReason::kCompleted);
  REQUIRE(sl_r.reason == StopReason::kCompleted);
  const double t1 = c.trajectory.front().duration;  // the end of the first segment, s
  const double ad_after = max_error_after(ad, 6, t1).maxCoeff(), ex_after = max_error_after(ex, 6, t1).maxCoeff();
  const double same_after = max_error_after(sa, 6, t1).maxCoeff();
  const double payload = ad_r.adaptation.final[50] - m6;  // m^_6 - m_6, kg
  WARN("4 kg unknown payload, t >= " << t1 << " s: adaptive max |e| " << ad_after << " rad; computed torque with the "
       << "exact model " << ex_after << " rad (ratio " << ad_after / ex_after << "); the same law with the exact model "
       << same_after << " rad (ratio " << ad_after / same_after << "); whole run adaptive " << ad_r.err_max.maxCoeff()
       << " rad; payload estimate " << payload << " kg; projection ticks " << ad_r.adaptation.projection_ticks);
  // Measured: 2.42e-5 against 2.36e-5 rad (1.03x), 4.0000 kg, 6148 projection
  // ticks. Against the same law told the payload (its higher gains track the
  // exact model to 9.46e-6 rad) the ratio is 2.56x: on that reading the
  // issue's 2x is not met (controller/README.md), and this test does not claim it.
  CHECK(ex_after < 1e-4);  // the reference itself tracks: the ratio is not against a failure
  CHECK(ad_after <= 2.0 * ex_after);            // the issue's goal
  CHECK(payload == Approx(4.0).epsilon(0.05));  // the issue's goal
  CHECK(ad_r.adaptation.adapted == 10);         // link 6's ten, no other
  CHECK(ad_r.adaptation.projection_ticks > 0);  // counted (the point payload sits on the set's edge)
}

TEST_CASE("started off the surface, the telemetry's s is the adaptive law's e' + Lambda e of the arm's own motion",
          "[control][adaptive][telemetry]") {
  // The 20 % mass error run's first second, started with joint rates the
  // reference (at rest) does not have: s(0) = qd(0).
  LoopConfig c = adaptive(mismatched_rrr());
  c.duration_s = 1.0;
  c.initial.qd = Eigen::Vector3d(0.4, -0.4, 0.4);
  const int n = c.dof();
  LoopResult r;
  const std::vector<TickSample> samples = run(c, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(samples.size() > 10);
  const double dt = c.period_s();
  // s from the true motion alone (ideal sensors): the central difference of
  // e = q_true - q_d plus Lambda e, not the rates the loop used.
  double diff_max = 0.0, s_max = 0.0, s_end = 0.0;
  for (std::size_t k = 1; k + 1 < samples.size(); ++k) {
    const TickSample &a = samples[k - 1], &t = samples[k], &b = samples[k + 1];
    REQUIRE(t.sliding_joints == n);
    for (int i = 0; i < n; ++i) {
      const double e = t.q_true[i] - t.q_d[i];
      const double ed = ((b.q_true[i] - b.q_d[i]) - (a.q_true[i] - a.q_d[i])) / (2 * dt);
      diff_max = std::max(diff_max, std::abs(t.sliding[i] - (ed + c.adaptive.lambda[i] * e)));
      s_max = std::max(s_max, std::abs(t.sliding[i]));
      if (k + 2 == samples.size()) s_end = std::max(s_end, std::abs(t.sliding[i]));
    }
  }
  for (int i = 0; i < n; ++i) CHECK(std::abs(samples[0].sliding[i] - c.initial.qd[i]) < 1e-12);  // s(0) = qd(0)
  WARN("adaptive: max |s - (e' + Lambda e)| " << diff_max << " rad/s of max |s| " << s_max << " rad/s; |s| at 1 s "
                                              << s_end << " rad/s");
  // Measured: 1.7e-3 rad/s of 0.51 rad/s; bound 1e-2 rad/s (5.8x). Without
  // the loop's Lambda for the adaptive law, sliding_joints is 0 (tried).
  CHECK(s_max > 0.3);
  CHECK(diff_max < 1e-2);
  // s decays under K_D s (the Lyapunov function 1/2 s^T M s + the
  // parameter term is non-increasing): measured 3.5e-4 rad/s at 1 s; bound 2e-3 (5.7x).
  CHECK(s_end < 2e-3);
}

TEST_CASE("with noisy sensors the telemetry's s is formed at the measured state the law sees, not at the truth",
          "[control][adaptive][telemetry]") {
  // Angle noise of 1e-4 rad and backward-difference rates: the law sees q
  // and qd as measured; the sample must carry s at those, so that a plot of
  // s shows what the law acted on.
  LoopConfig c = adaptive(mismatched_rrr());
  c.duration_s = 0.3;
  c.sensing.noise_std = 1e-4;
  c.sensing.velocity = VelocitySource::kBackwardDifference;
  const int n = c.dof();
  LoopResult r;
  const std::vector<TickSample> samples = run(c, r);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(samples.size() > 100);
  double from_measured = 0.0, from_truth = 0.0;
  for (const TickSample& t : samples) {
    REQUIRE(t.sliding_joints == n);
    for (int i = 0; i < n; ++i) {
      const double lambda = c.adaptive.lambda[i];
      const double s_measured = (t.qd[i] - t.qd_d[i]) + lambda * (t.q[i] - t.q_d[i]);
      const double s_true = (t.qd_true[i] - t.qd_d[i]) + lambda * (t.q_true[i] - t.q_d[i]);
      from_measured = std::max(from_measured, std::abs(t.sliding[i] - s_measured));
      from_truth = std::max(from_truth, std::abs(t.sliding[i] - s_true));
    }
  }
  WARN("noisy sensors: max |s - s(measured)| " << from_measured << ", max |s - s(true)| " << from_truth << " rad/s");
  // s is the measured one (measured: 0 exactly, the same operations); the
  // true one differs by the noise's difference quotient, ~1e-4 rad / 1 ms
  // (measured: 0.42 rad/s). Bounds: 1e-12, and the truth off by > 1e-2 (42x under).
  CHECK(from_measured < 1e-12);
  CHECK(from_truth > 1e-2);
}

TEST_CASE("each shipped PUMA trajectory excites every parameter the payload run adapts, weighted by its Gamma",
          "[control][adaptive]") {
  // Persistent excitation over a window, in the law's own scale. With the
  // sliding dynamics M s' + C s + K_D s = Y theta~ slow beside K_D / M, s ~=
  // K_D^-1 Y theta~, and theta^' = -Gamma Y^T s gives
  //   theta~' ~= -Gamma Y^T K_D^-1 Y theta~,
  // so the eigenvalues of
  //   G = integral of Gamma_a^1/2 Y_a^T K_D^-1 Y_a Gamma_a^1/2 dt
  // (dimensionless) are how many e-folds each direction of theta~ decays over
  // the window. Y_a = Y(q_d, qd_d, qd_d, qdd_d)'s adapted columns (Gamma_k >
  // 0 in puma560_adaptive_payload.json: link 6's ten), along the desired
  // motion at the loop's 1 kHz.
  const LoopConfig payload = test::shipped_config(RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG);
  const auto model = payload.controller_arm_model();
  const ParameterVector gamma = adaptive_gamma(payload, *model);
  std::vector<int> adapted;
  for (int k = 0; k < gamma.size(); ++k) {
    if (gamma[k] > 0) adapted.push_back(k);
  }
  REQUIRE(adapted.size() == 10);
  const int p = static_cast<int>(adapted.size());
  const JointVector kd_sqrt = payload.adaptive.damping.cwiseSqrt();  // K_D^1/2, (N m s/rad)^1/2
  const auto gram = [&](const LoopConfig& c, double t0, double t1) {
    QuinticTrajectory traj;
    REQUIRE_FALSE(QuinticTrajectory::build(c.initial.q, 0.0, c.trajectory, traj));
    if (t1 < 0) t1 = traj.end_time();
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, p);
    Regressor Y;
    Eigen::MatrixXd Ya(c.dof(), p);
    const double dt = c.period_s();
    for (double t = t0; t < t1; t += dt) {
      const DesiredState d = traj.evaluate(t);
      model->regressor(d.q, d.qd, d.qd, d.qdd, Y);
      for (int j = 0; j < p; ++j) {
        const int k = adapted[static_cast<std::size_t>(j)];
        Ya.col(j) = Y.col(k).cwiseQuotient(kd_sqrt) * std::sqrt(gamma[k]);
      }
      G += Ya.transpose() * Ya * dt;
    }
    return Eigen::VectorXd(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues());
  };
  const Eigen::VectorXd first = gram(payload, 0.0, 2.0), after = gram(payload, 2.0, -1.0);
  const Eigen::VectorXd demo = gram(test::shipped_config(RRR_PUMA_CONFIG), 0.0, -1.0);
  const auto line = [](const char* what, const Eigen::VectorXd& e) {
    std::ostringstream os;
    os << what << " " << e.minCoeff() << " .. " << e.maxCoeff() << " (condition " << e.maxCoeff() / e.minCoeff() << ")";
    return os.str();
  };
  WARN("e-folds of theta~ per direction (G's eigenvalues), link 6's ten parameters: " << line("payload file, first segment [0, 2) s", first)
       << "; " << line("payload file after it", after) << "; " << line("puma560.json, its whole demo", demo));
  // Measured, smallest .. largest: 1.6e-3 .. 1346 over the payload file's
  // first segment, 3.4e-3 .. 3544 after it, 3.0e-2 .. 5371 over
  // puma560.json's demo. Every direction is excited (G positive definite),
  // but with these gains the slowest (a combination of link 6's inertias,
  // Gamma 0.5 against the mass's 5000) decays by a few thousandths of an
  // e-fold: persistently exciting in theory, not identified in practice,
  // while m_6 converges at once. Bounds: the smallest eigenvalue 3x below
  // its measured figure.
  CHECK(first.minCoeff() > 5e-4);
  CHECK(after.minCoeff() > 1.1e-3);
  CHECK(demo.minCoeff() > 1e-2);
}
