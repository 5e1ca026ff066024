// The loop with a realistic plant: the controller acts on what the sensors
// read, torque applied a tick late, friction and flexible joints, and the
// same run bit for bit offline and in real time.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "loop/summary.hpp"
#include "loop_fixtures.hpp"

using namespace rrr;

namespace {

std::vector<TickSample> run_samples(const LoopConfig& c, LoopResult* result = nullptr) {
  return test::run_loop_samples(c, result);
}

LoopConfig realistic_rrr() {
  LoopConfig c = test::default_config();
  c.duration_s = 1.5;
  c.plant_options.friction.model = FrictionModel::kStickSlip;
  c.plant_options.friction.viscous = JointVector::Constant(3, 0.05);
  c.plant_options.friction.coulomb_positive = c.plant_options.friction.coulomb_negative = JointVector::Constant(3, 0.2);
  c.plant_options.friction.static_ratio = 1.3;
  c.sensing.counts_per_rev = 2000;
  c.sensing.gear_ratio = JointVector::Constant(3, 50.0);
  c.sensing.noise_std = 2e-5;
  c.sensing.seed = 7;
  c.sensing.velocity = VelocitySource::kBackwardDifference;
  c.sensing.velocity_cutoff_hz = 150;
  c.torque_delay_ticks = 1;
  return c;
}

// Flexible RRR joints with light damping, where rigid computed torque rings.
LoopConfig flexible_rrr(double stiffness_scale, bool composite) {
  LoopConfig c = test::default_config();
  c.duration_s = 3.0;
  c.integrator.method = IntegratorMethod::kCvodeBdf;
  c.plant_options.flexible = true;
  JointVector k(3), d(3), b(3);
  k << 1.0, 0.5, 0.2;
  d << 0.5, 0.2, 0.05;
  b << 0.05, 0.02, 0.002;
  c.plant_options.joints = {stiffness_scale * k, d, b};
  if (composite) {
    c.motor_velocity_gain.resize(3);
    c.motor_velocity_gain << 5.0, 2.0, 0.2;
  }
  return c;
}

bool same_bits(const double* a, const double* b, int n) { return std::memcmp(a, b, sizeof(double) * n) == 0; }

}  // namespace

TEST_CASE("with friction, sensors and delay, offline gives bit-for-bit the real-time run", "[realism][realtime]") {
  // Rigid, and with every option on at once (the README's claim).
  for (bool flexible : {false, true}) {
    INFO((flexible ? "every option: flexible joints under the composite law, stick-slip on the motors, encoders, "
                     "noise, estimated velocity, delay"
                   : "rigid, stick-slip, encoders, noise, estimated velocity, delay"));
    LoopConfig c = realistic_rrr();  // stick-slip, encoders, noise, estimated velocity, delay
    if (flexible) {
      const LoopConfig f = flexible_rrr(1e4, true);
      c.integrator = f.integrator;
      c.plant_options.flexible = true;
      c.plant_options.joints = f.plant_options.joints;
      c.motor_velocity_gain = f.motor_velocity_gain;
    }
    REQUIRE(c.plant_options.friction.model == FrictionModel::kStickSlip);
    REQUIRE(c.sensing.counts_per_rev > 0);
    REQUIRE(c.sensing.velocity == VelocitySource::kBackwardDifference);
    REQUIRE(c.torque_delay_ticks == 1);
    c.sensing.noise_std = 2e-5;  // noise in both
    c.sensing.seed = 11;
    c.duration_s = 0.5;
    c.offline = true;
    const auto a = run_samples(c);
    c.offline = false;
    LoopResult rt;
    const auto b = run_samples(c, &rt);
    REQUIRE(rt.reason == StopReason::kCompleted);
    REQUIRE(rt.wake_latency.count() == 500);  // it really ran in real time
    REQUIRE(a.size() == b.size());
    long differing = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const TickSample &x = a[i], &y = b[i];
      const bool same = x.tick == y.tick && same_bits(x.q, y.q, 3) && same_bits(x.qd, y.qd, 3) &&
                        same_bits(x.q_true, y.q_true, 3) && same_bits(x.qd_true, y.qd_true, 3) &&
                        x.motors == y.motors && same_bits(x.theta, y.theta, x.motors) &&  // theta: flexible only
                        same_bits(x.thetad, y.thetad, x.motors) && same_bits(x.tau, y.tau, 3) &&
                        same_bits(x.tau_cmd, y.tau_cmd, 3) && x.steps == y.steps;
      differing += !same;
    }
    CHECK(differing == 0);
    // The options were really on: events, and motors that move unlike the links.
    CHECK(rt.friction_events > 0);
    if (flexible) CHECK(a.back().motors == 3);
  }
}

TEST_CASE("the controller sees encoder counts and noise: the telemetry carries both readings", "[realism]") {
  LoopConfig c = realistic_rrr();
  c.sensing.noise_std = 0.0;
  c.sensing.velocity = VelocitySource::kTrue;
  c.torque_delay_ticks = 0;
  const auto samples = run_samples(c);
  REQUIRE(samples.size() == 1500);
  const double delta = 2 * M_PI / (2000 * 50.0);  // rad per count at the joint
  double worst_fraction = 0, worst_lag = 0;
  long differs = 0;
  for (const TickSample& s : samples) {
    for (int i = 0; i < 3; ++i) {
      const double counts = s.q[i] / delta;
      worst_fraction = std::max(worst_fraction, std::abs(counts - std::round(counts)));
      worst_lag = std::max(worst_lag, s.q_true[i] - s.q[i]);
      CHECK(s.q[i] <= s.q_true[i]);
      differs += s.q[i] != s.q_true[i];
      CHECK(s.qd[i] == s.qd_true[i]);  // the true rate, as configured
    }
  }
  CHECK(worst_fraction < 1e-6);  // whole counts
  CHECK(worst_lag < delta);      // at most one count behind
  CHECK(differs > 1000);
  // And it acts on them: a coarse encoder (200 counts per joint turn) costs
  // tracking that the true state would not.
  LoopConfig ideal = test::default_config(), coarse = ideal;
  ideal.duration_s = coarse.duration_s = 1.5;
  coarse.sensing.counts_per_rev = 200;
  CHECK(test::run_loop(coarse).err_max.maxCoeff() > 10 * test::run_loop(ideal).err_max.maxCoeff());
}

TEST_CASE("a one-tick delay applies each computed torque at the next tick, zero at the first", "[realism]") {
  LoopConfig c = realistic_rrr();
  c.duration_s = 0.3;
  const auto s = run_samples(c);
  REQUIRE(s.size() == 300);
  for (int i = 0; i < 3; ++i) CHECK(s[0].tau[i] == 0.0);
  long checked = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double limit = c.limits.tau_max[i];
      const double expected = std::clamp(s[k - 1].tau_cmd[i], -limit, limit);
      CHECK(s[k].tau[i] == expected);
      ++checked;
    }
  }
  CHECK(checked == 897);
  // On the ideal plant the delay alone costs tracking (measured over the
  // demo: 5.3e-4 against 4.4e-5 rad).
  LoopConfig prompt = test::default_config(), late = prompt;
  late.torque_delay_ticks = 1;
  CHECK(test::run_loop(late).err_max.maxCoeff() > 5 * test::run_loop(prompt).err_max.maxCoeff());
}

TEST_CASE("the same seed gives the same noisy run, another seed another", "[realism]") {
  LoopConfig c = realistic_rrr();
  c.duration_s = 0.3;
  const auto a = run_samples(c), b = run_samples(c);
  c.sensing.seed = 8;
  const auto other = run_samples(c);
  REQUIRE(a.size() == b.size());
  bool all_same = true, any_differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    all_same = all_same && same_bits(a[k].q, b[k].q, 3) && same_bits(a[k].tau, b[k].tau, 3);
    any_differs = any_differs || !same_bits(a[k].q, other[k].q, 3);
  }
  CHECK(all_same);
  CHECK(any_differs);
}

TEST_CASE("stick-slip friction the controller does not know degrades tracking, and its events are counted",
          "[realism]") {
  LoopConfig c = test::default_config();
  c.duration_s = 9.0;
  const LoopResult ideal = test::run_loop(c);
  c.plant_options.friction = realistic_rrr().plant_options.friction;
  const LoopResult with_friction = test::run_loop(c);
  INFO("max error: ideal " << ideal.err_max.maxCoeff() << " rad, with friction " << with_friction.err_max.maxCoeff());
  CHECK(with_friction.err_max.maxCoeff() > 10 * ideal.err_max.maxCoeff());
  CHECK(with_friction.friction_events > 0);
  CHECK(ideal.friction_events == 0);
}

TEST_CASE("on lightly damped flexible joints rigid computed torque fails and the composite law tracks",
          "[realism][flexible]") {
  // The README's table, over its 10 s demo (Kj = s (1, 0.5, 0.2), Dj = (0.5,
  // 0.2, 0.05), B = (0.05, 0.02, 0.002)): rigid computed torque faults with
  // "joint 2 over its velocity limit" at 3.9 s (s = 1e3) and 4.7 s (s = 1e4),
  // measured at ticks 3937 and 4732; the bounds are the README's one decimal
  // (+-0.05 s). Kf = (5, 2, 0.2) tracks to 2.4e-3 and 2.1e-4 rad; bounds 1.25x.
  const struct {
    double s, fault_s, composite_max;
  } rows[] = {{1e3, 3.9, 3e-3}, {1e4, 4.7, 2.6e-4}};
  for (const auto& row : rows) {
    INFO("stiffness scale " << row.s);
    LoopConfig rigid_config = flexible_rrr(row.s, false), composite_config = flexible_rrr(row.s, true);
    rigid_config.duration_s = composite_config.duration_s = 10.0;
    const LoopResult rigid = test::run_loop(rigid_config);
    const LoopResult composite = test::run_loop(composite_config);
    INFO("rigid: " << rigid.fault << " (" << rigid.ticks << " ticks); composite max error " << composite.err_max.maxCoeff());
    WARN("s = " << row.s << ": rigid " << rigid.fault << " at " << rigid.sim_s << " s; composite max error "
                << composite.err_max.maxCoeff() << " rad (README figures)");
    REQUIRE(rigid.reason == StopReason::kFault);
    CHECK(rigid.fault.find("joint 2 velocity above qd_max") != std::string::npos);
    CHECK(std::abs(rigid.sim_s - row.fault_s) < 0.05);
    CHECK(composite.reason == StopReason::kCompleted);
    CHECK(composite.saturated_ticks == 0);
    CHECK(composite.err_max.maxCoeff() < row.composite_max);
  }
}

TEST_CASE("the realism keys are read with their defaults, and refused by name when wrong", "[realism][config]") {
  auto parse = [](const std::string& text) { return parse_loop_config(text, "test"); };
  auto refused = [&](const std::string& text, const std::string& key) {
    INFO(text);
    CHECK_THROWS_WITH(parse(text), Catch::Contains(key));
  };
  // The PUMA's friction defaults to the sourced table, its B to G^2 Jm, its encoders' gears to |G|.
  const LoopConfig puma = parse(R"({"robot": "puma560", "plant": {"friction": {"model": "stick_slip"},
                                    "flexible": {"stiffness": [1e5, 2e5, 1e5, 1e4, 1e4, 1e4]}},
                                    "sensing": {"counts_per_rev": 1000},
                                    "integrator": {"method": "cvode-bdf", "jacobian": "difference-quotient"}})");
  CHECK(puma.plant_options.friction.coulomb_positive[0] == Approx(27.2358).epsilon(1e-5));  // joint 1 (G < 0): the motor's |Tc-|
  CHECK(puma.plant_options.friction.coulomb_negative[1] == Approx(7.65487).epsilon(1e-5));
  CHECK(puma.plant_options.joints.motor_inertia[1] == Approx(4.75423).epsilon(1e-4));
  CHECK(puma.plant_options.joints.damping == JointVector::Zero(6));
  CHECK(puma.sensing.gear_ratio[1] == Approx(107.815));
  // The flexible PUMA's links leave out G^2 Jm; its controller's rigid model puts B back.
  const JointVector q = JointVector::Constant(6, 0.3);
  const JointMatrix M_links = puma.plant_model()->mass_matrix(q), M_ctrl = puma.controller_arm_model()->mass_matrix(q);
  const LoopConfig rigid_puma = parse(R"({"robot": "puma560"})");
  const JointMatrix M_rigid = rigid_puma.plant_model()->mass_matrix(q);
  CHECK(((M_rigid - M_links).diagonal() - puma.plant_options.joints.motor_inertia).norm() < 1e-12);
  CHECK((M_ctrl - M_rigid).norm() < 1e-12);
  // Symmetric Coulomb friction unless told.
  const LoopConfig rrr = parse(R"({"plant": {"friction": {"model": "smooth", "coulomb_positive": [0.1, 0.2, 0.3]}}})");
  CHECK(rrr.plant_options.friction.coulomb_negative == rrr.plant_options.friction.coulomb_positive);
  refused(R"({"plant": {"friction": {"model": "stick_slip"}}})", "plant.friction.coulomb_positive: required");
  refused(R"({"plant": {"friction": {"model": "coulomb"}}})", "plant.friction.model");
  refused(R"({"plant": {"friction": {"model": "smooth", "coulomb_positive": [0.1, 0.2, 0.3], "static_ratio": 0.5}}})",
          "plant.friction.static_ratio");
  refused(R"({"plant": {"flexible": {"motor_inertia": [1, 2, 3]}}})", "plant.flexible.stiffness: required");
  refused(R"({"plant": {"flexible": {"stiffness": [1, 0, 3], "motor_inertia": [1, 2, 3]}}})",
          "plant.flexible.stiffness[1]");
  refused(R"({"sensing": {"velocity": "kalman"}})", "sensing.velocity");
  refused(R"({"sensing": {"noise_std_rad": 2}})", "sensing.noise_std_rad");
  refused(R"({"sensing": {"gear_ratio": [1, 2]}})", "sensing.gear_ratio");
  refused(R"({"controller": {"torque_delay_ticks": 2}})", "controller.torque_delay_ticks");
  refused(R"({"controller": {"motor_velocity_gain": [1, 1, 1]}})", "controller.motor_velocity_gain: for flexible");
  refused(R"({"plant": {"friction": {"model": "none", "coulomb": [1, 1, 1]}}})", "plant.friction.coulomb: unknown key");
  // A low pass on a velocity that is not estimated would be ignored: refused.
  refused(R"({"sensing": {"velocity": "true", "velocity_cutoff_hz": 100}})", "sensing.velocity_cutoff_hz");
  CHECK_NOTHROW(parse(R"({"sensing": {"velocity": "backward_difference", "velocity_cutoff_hz": 100}})"));
  refused(R"({"controller": {"model": {"flexible": {"motor_inertia": [1, 1, 1]}}}})", "controller.model.flexible: for flexible");
  refused(R"({"plant": {"flexible": {"stiffness": [1, 2, 3]}}, "controller": {"model": {"flexible": {"motor_inertia": [1, 0, 1]}}}})",
          "controller.model.flexible.motor_inertia[1]");
}

TEST_CASE("flexible joints: the controller's B is its own (nominal unless controller.model says), and what is not used is reported",
          "[realism][config]") {
  auto parse = [](const std::string& text) { return parse_loop_config(text, "test"); };
  const JointVector q = JointVector::Constant(3, 0.3);
  // The plant's B given, the controller's not: the controller keeps the nominal
  // B = (0.05, 0.02, 0.002) kg m^2, and the summary names each joint that differs.
  const LoopConfig c = parse(R"({"plant": {"flexible": {"stiffness": [1e5, 5e4, 2e4], "motor_inertia": [0.1, 0.02, 0.004]}}})");
  const JointMatrix M_links = c.plant_model()->mass_matrix(q), M_ctrl = c.controller_arm_model()->mass_matrix(q);
  const Vector3 B_ctrl = (M_ctrl - M_links).diagonal();
  CHECK((B_ctrl - Vector3(0.05, 0.02, 0.002)).norm() < 1e-15);
  CHECK(((M_ctrl - M_links) - JointMatrix(B_ctrl.asDiagonal())).norm() < 1e-15);  // B only on the diagonal
  const nlohmann::json s = summary_json(c, LoopResult{});
  CHECK(s["model_differences"] == nlohmann::json::parse(R"([
      {"name": "flexible_motor_inertia[0]", "plant": 0.1, "controller": 0.05},
      {"name": "flexible_motor_inertia[2]", "plant": 0.004, "controller": 0.002}])"));
  CHECK(summary_text(s).find("flexible_motor_inertia[0] (plant 0.1, controller 0.05)") != std::string::npos);
  // Without either: both nominal, no difference.
  const LoopConfig nominal = parse(R"({"plant": {"flexible": {"stiffness": [1e5, 5e4, 2e4]}}})");
  CHECK((nominal.plant_options.joints.motor_inertia - Vector3(0.05, 0.02, 0.002)).norm() == 0);
  CHECK(summary_json(nominal, LoopResult{})["model_differences"].empty());
  // controller.model.flexible.motor_inertia: the controller's own B.
  const LoopConfig own = parse(R"({"plant": {"flexible": {"stiffness": [1e5, 5e4, 2e4]}},
                                   "controller": {"model": {"flexible": {"motor_inertia": [0.06, 0.02, 0.002]}}}})");
  CHECK((own.controller_arm_model()->mass_matrix(q) - own.plant_model()->mass_matrix(q)).diagonal()[0] == Approx(0.06));
  CHECK(summary_json(own, LoopResult{})["model_differences"].size() == 1);
  // The PUMA's plant.puma560.motor_inertia means nothing with flexible joints (the
  // motors are B): read, not used, and the summary says so.
  const LoopConfig puma = parse(R"({"robot": "puma560", "plant": {"puma560": {"motor_inertia": true},
                                    "flexible": {"stiffness": [1e5, 2e5, 1e5, 1e4, 1e4, 1e4]}},
                                    "integrator": {"method": "cvode-bdf", "jacobian": "difference-quotient"}})");
  auto noted = [](const LoopConfig& c, const std::string& what) {
    for (const auto& n : c.notes) if (n.find(what) != std::string::npos) return true;
    return false;
  };
  CHECK(noted(puma, "plant.puma560.motor_inertia is not used with plant.flexible"));
  CHECK(summary_text(summary_json(puma, LoopResult{})).find("note               plant.puma560.motor_inertia") !=
        std::string::npos);
  CHECK(summary_json(puma, LoopResult{})["model_differences"].empty());  // both B = G^2 Jm
  CHECK_FALSE(noted(parse(R"({"robot": "puma560", "plant": {"puma560": {"motor_inertia": true}}})"), "motor_inertia"));
}
