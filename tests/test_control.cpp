// Closed-loop behaviour on the default demo trajectory (offline mode).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>

#include "controller/computed_torque.hpp"
#include "core/puma560.hpp"
#include "core/rotation.hpp"
#include "loop/parameters_json.hpp"
#include "loop/summary.hpp"
#include "loop_fixtures.hpp"

#include <sstream>

using namespace rrr;

TEST_CASE("with a perfect model computed torque converges below 1e-6 rad once the trajectory holds", "[control]") {
  LoopConfig c = test::default_config();
  c.duration_s = 11.0;  // the demo ends at 8.5 s; 2.5 s of hold
  const LoopResult r = test::run_loop(c);
  REQUIRE(r.reason == StopReason::kCompleted);
  INFO("final error " << r.final_error.transpose() << ", max over run " << r.err_max.transpose());
  CHECK(r.final_error.cwiseAbs().maxCoeff() < 1e-6);
  // And it tracked the whole way: measured max 4.4e-5 rad (joint 2, at the
  // start of the first segment); the bound allows 50 % for compiler and libm.
  WARN("perfect model: max tracking error " << r.err_max.transpose() << " rad (README figure)");
  CHECK(r.err_max.maxCoeff() < 6.6e-5);
}

TEST_CASE("with 20 % mass mismatch the tracking error stays bounded", "[control]") {
  LoopConfig c = test::default_config();
  c.controller_robot.rrr_closed_form->m2 *= 1.2;
  c.controller_robot.rrr_closed_form->m3 *= 1.2;
  const LoopResult r = test::run_loop(c);
  REQUIRE(r.reason == StopReason::kCompleted);
  // Measured: max 1.3e-2 rad (joint 2) and a steady 1.2e-2 rad offset on joint 1 from the
  // over-estimated gravity (computed torque has no integral action), against 4.4e-5 rad
  // with a perfect model.
  INFO("max error " << r.err_max.transpose());
  WARN("20 % mass mismatch: max tracking error " << r.err_max.transpose() << " rad, final " << r.final_error.transpose()
                                                 << " rad (README figures)");
  CHECK(r.err_max.maxCoeff() < 1.3e-2 * 1.5);  // measured 1.3e-2 rad; 50 % margin
  CHECK(r.err_max.maxCoeff() > 1e-5);  // the mismatch is visible
  const LoopResult perfect = test::run_loop(test::default_config());
  CHECK(r.err_max.maxCoeff() > 10 * perfect.err_max.maxCoeff());
}

TEST_CASE("applied torque never exceeds its limit, and saturation is counted", "[control]") {
  LoopConfig c = test::default_config();
  c.limits.tau_max = Vector3(3.0, 0.8, 0.01);  // below what the demo asks for
  c.limits.qd_max = Vector3::Constant(100.0);
  c.limits.q_min = Vector3::Constant(-100.0);
  c.limits.q_max = Vector3::Constant(100.0);
  SpscRing<TickSample> ring(static_cast<std::size_t>(c.ticks()) + 2);
  const LoopResult r = test::run_loop(c, &ring);
  CHECK(r.saturation_count > 0);
  TickSample s;
  long n = 0, saturated = 0;
  while (ring.try_pop(s)) {
    ++n;
    for (int i = 0; i < 3; ++i) {
      CHECK(std::abs(s.tau[i]) <= c.limits.tau_max[i]);
      if (s.tau[i] != s.tau_cmd[i]) ++saturated;
    }
  }
  CHECK(n == r.ticks);
  CHECK(saturated == r.saturation_count);
  CHECK(r.peak_torque[0] <= 3.0);
}

TEST_CASE("PD plus gravity tracks worse than computed torque on the same trajectory", "[control]") {
  const LoopConfig ct = test::default_config();
  LoopConfig pd = ct;
  pd.controller = ControllerType::kPdGravity;
  const LoopResult r_ct = test::run_loop(ct), r_pd = test::run_loop(pd);
  REQUIRE(r_pd.reason == StopReason::kCompleted);
  INFO("computed torque max " << r_ct.err_max.transpose() << ", PD+g max " << r_pd.err_max.transpose());
  WARN("max tracking error: computed torque " << r_ct.err_max.maxCoeff() << " rad, PD + gravity "
                                              << r_pd.err_max.maxCoeff() << " rad (README figures)");
  CHECK(r_pd.err_max.maxCoeff() > 10 * r_ct.err_max.maxCoeff());
}

TEST_CASE("exceeding a velocity limit is a fault with zero torque", "[control]") {
  LoopConfig c = test::default_config();
  c.limits.qd_max[2] = 0.5;  // the demo moves q3 0 -> 1.5 rad in 2 s: 1.4 rad/s at its peak
  const LoopResult r = test::run_loop(c);
  CHECK(r.reason == StopReason::kFault);
  CHECK(r.fault.find("joint 3 velocity above qd_max") != std::string::npos);
  CHECK(r.final_torque.isZero());
}

TEST_CASE("an injected NaN in the state or torque stops the loop in the same tick", "[control]") {
  LoopConfig c = test::default_config();
  c.faults.nan_state_tick = 123;
  LoopResult r = test::run_loop(c);
  CHECK(r.reason == StopReason::kFault);
  CHECK(r.ticks == 123);
  CHECK(r.fault == "non-finite plant state at tick 123");
  c = test::default_config();
  c.faults.nan_torque_tick = 77;
  r = test::run_loop(c);
  CHECK(r.ticks == 77);
  CHECK(r.fault == "non-finite commanded torque at tick 77");
  CHECK(r.final_torque.isZero());
}

TEST_CASE("a forced CVODE failure stops the loop naming the flag", "[control]") {
  LoopConfig c = test::default_config();
  c.integrator.max_steps_per_tick = 1;
  c.integrator.rtol = 1e-13;
  c.integrator.atol = 1e-15;
  const LoopResult r = test::run_loop(c);
  CHECK(r.reason == StopReason::kFault);
  CHECK(r.fault.find("CV_TOO_MUCH_WORK") != std::string::npos);
}

TEST_CASE("leaving a position limit, above and below, is a fault naming the joint and side", "[control]") {
  // Joint 2's first goal is 0.2 rad and its third -1.2 rad: limits just inside
  // those goals are crossed on the way (the goals are set inside the limits,
  // the trajectory is then moved past them by a wrong controller model).
  LoopConfig c = test::default_config();
  c.limits.q_max[1] = 0.15;
  c.trajectory[0].q[1] = 0.149;
  c.controller_robot.rrr_closed_form->m3 *= 2.0;  // overshoots
  LoopResult r = test::run_loop(c);
  CHECK(r.reason == StopReason::kFault);
  CHECK(r.fault.find("joint 2 position above q_max") != std::string::npos);
  CHECK(r.final_torque.isZero());

  c = test::default_config();
  c.limits.q_min[1] = -1.1;
  c.trajectory[2].q[1] = -1.099;
  c.controller_robot.rrr_closed_form->m3 *= 0.5;
  r = test::run_loop(c);
  CHECK(r.reason == StopReason::kFault);
  CHECK(r.fault.find("joint 2 position below q_min") != std::string::npos);
}

TEST_CASE("offline mode gives bit-for-bit the same samples as real time", "[control][realtime]") {
  // The same configuration, once in real time (sleeping to each deadline)
  // and once offline: every sample's state, torque, desired motion and error
  // must be identical to the last bit; only the timing fields may differ.
  for (auto m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kRk4}) {
    INFO(integrator_method_name(m));
    LoopConfig c = test::default_config();
    c.integrator.method = m;
    c.duration_s = 0.6;
    SpscRing<TickSample> a(1024), b(1024);
    c.offline = true;
    test::run_loop(c, &a);
    c.offline = false;
    const LoopResult rt = test::run_loop(c, &b);
    REQUIRE(rt.reason == StopReason::kCompleted);
    REQUIRE(a.size() == 600);
    REQUIRE(b.size() == 600);
    TickSample sa, sb;
    long differing = 0;
    TickDerivation derive(*c.plant_model(), c.plant_options);  // qdd as the publisher computes it
    while (a.try_pop(sa) && b.try_pop(sb)) {
      derive.fill(sa);
      derive.fill(sb);
      // The first `joints` entries of each array are the sample; the rest
      // of a ring slot is whatever the memory held (never written).
      const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(sa.joints);
      auto same_joints = [bytes](const double* x, const double* y) { return std::memcmp(x, y, bytes) == 0; };
      const bool same = sa.tick == sb.tick && sa.t == sb.t && sa.joints == sb.joints && same_joints(sa.q, sb.q) &&
                        same_joints(sa.qd, sb.qd) && same_joints(sa.qdd, sb.qdd) && same_joints(sa.q_d, sb.q_d) &&
                        same_joints(sa.tau_cmd, sb.tau_cmd) && same_joints(sa.tau, sb.tau) &&
                        same_joints(sa.error, sb.error) && sa.steps == sb.steps;
      if (!same) ++differing;
    }
    CHECK(differing == 0);
    CHECK(rt.wake_latency.count() == 600);  // it really ran in real time
  }
}

// --- The PUMA 560 in the loop (the shipped puma560.json) --------------------

TEST_CASE("the PUMA 560 under computed torque with a perfect model tracks its demo and settles", "[control]") {
  LoopConfig c = test::puma_config();
  const LoopResult r = test::run_loop(c);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(r.err_max.size() == 6);
  // Measured: max 7.6e-6 rad (joint 3), rms about 2e-6 rad: the zero-order
  // hold's lag at 1 kHz; the bound allows 50 %.
  WARN("PUMA perfect model: max tracking error " << r.err_max.transpose() << " rad (README figure)");
  CHECK(r.err_max.maxCoeff() < 1.15e-5);
  CHECK(r.err_max.maxCoeff() > 1e-7);  // the arm did move
  CHECK(r.final_error.cwiseAbs().maxCoeff() < 1e-9);
  CHECK(r.saturation_count == 0);
}

TEST_CASE("the PUMA reaches a task-space pose goal: frame {6} where it was asked to be", "[control]") {
  // A pose given in the configuration, solved by the closed-form inverse
  // kinematics; after the move and 2 s of hold, the seed's chain puts frame
  // {6} of the measured joints at the requested position and orientation.
  const std::string text = R"({
    "robot": "puma560",
    "loop": {"duration_s": 4.0},
    "output": {"summary_json": "", "progress": false},
    "trajectory": [{"pose": {"position_m": [0.35, -0.20, 0.45], "rpy_rad": [0.3, -0.4, 1.2]}, "duration": 2.0}]
  })";
  LoopConfig c = parse_loop_config(text, "pose test");
  c.offline = true;
  const LoopResult r = test::run_loop(c);
  REQUIRE(r.reason == StopReason::kCompleted);
  const Transform T = puma560_chain().forward_kinematics(Puma560Chain::JointVector(r.final_state.q))[6];
  const Matrix3 R_goal = Rz(1.2) * Ry(-0.4) * Rx(0.3);
  INFO("final q " << r.final_state.q.transpose() << "\nreached " << translation_of(T).transpose());
  CHECK((translation_of(T) - Vector3(0.35, -0.20, 0.45)).norm() < 1e-8);
  CHECK((rotation_of(T) - R_goal).norm() < 1e-8);
}

TEST_CASE("an unreachable or out-of-limits PUMA pose is rejected with the reason, never clamped", "[control]") {
  const std::string far = R"({"robot": "puma560", "trajectory": [
      {"pose": {"position_m": [1.5, 0.0, 0.3], "rpy_rad": [0, 0, 0]}, "duration": 1.0}]})";
  CHECK_THROWS_WITH(parse_loop_config(far, "far"), Catch::Contains("trajectory[0].pose") && Catch::Contains("reach"));
  // Joint 5 held to +-0.01 rad: a pose that needs a bent wrist has no solution within the limits.
  const std::string bent = R"({"robot": "puma560",
      "limits": {"q_min": [-2.79, -0.78, -3.92, -1.91, -0.01, -4.64], "q_max": [2.79, 3.92, 0.78, 2.96, 0.01, 4.64]},
      "trajectory": [{"pose": {"position_m": [0.35, -0.20, 0.45], "rpy_rad": [0.3, -0.4, 1.2]}, "duration": 1.0}]})";
  CHECK_THROWS_WITH(parse_loop_config(bent, "bent"), Catch::Contains("trajectory[0].pose") && Catch::Contains("limit"));
  const std::string rrr_pose = R"({"trajectory": [{"pose": {"position_m": [0.3, 0.2, 0], "rpy_rad": [0, 0, 0]},
      "duration": 1.0}]})";
  CHECK_THROWS_WITH(parse_loop_config(rrr_pose, "rrr"), Catch::Contains("trajectory[0].pose") && Catch::Contains("tip"));
}

TEST_CASE("a payload on link 6 that the PUMA's controller does not know degrades tracking, and knowing it restores it",
          "[control]") {
  LoopConfig unknown = test::puma_config();
  unknown.plant_model_options.payload_kg = 2.0;  // the plant carries 2 kg; the controller's model has none
  const LoopResult r_unknown = test::run_loop(unknown);
  LoopConfig known = unknown;
  known.controller_model_options.payload_kg = 2.0;  // now the controller knows it
  const LoopResult r_known = test::run_loop(known);
  const LoopResult perfect = test::run_loop(test::puma_config());
  REQUIRE(r_unknown.reason == StopReason::kCompleted);
  REQUIRE(r_known.reason == StopReason::kCompleted);
  WARN("PUMA, 2 kg payload unknown to the controller: max error " << r_unknown.err_max.transpose()
                                                                   << " rad, final " << r_unknown.final_error.transpose()
                                                                   << " rad (README figures)");
  CHECK(r_unknown.err_max.maxCoeff() > 100 * perfect.err_max.maxCoeff());
  // No integral action: the unmodelled weight leaves a steady offset at the end.
  CHECK(r_unknown.final_error.cwiseAbs().maxCoeff() > 1e-4);
  CHECK(r_known.err_max.maxCoeff() < 2 * perfect.err_max.maxCoeff());
}

namespace {

// Every field of a configuration that a key of the shipped files sets, as text
// (the trajectory apart: the file's is its demo), so two configurations can be
// compared whole and a difference is printed by name.
std::string settings_text(const LoopConfig& c) {
  std::ostringstream os;
  os.precision(17);
  auto v = [&](const char* name, const JointVector& x) {
    os << name << " [";
    for (Eigen::Index i = 0; i < x.size(); ++i) os << (i ? " " : "") << x[i];
    os << "]\n";
  };
  const IntegratorSettings& in = c.integrator;
  const RealtimeSettings& rt = c.realtime;
  // The RRR's closed-form parameters (plant.parameters, controller.model), or "none" for a chain.
  auto rrr = [](const RobotDescription& d) { return d.rrr_closed_form ? parameters_to_json(*d.rrr_closed_form).dump() : "none"; };
  auto options = [](const ModelOptions& o) {
    std::ostringstream s;
    s.precision(17);
    s << o.motor_inertia << " " << o.payload_kg << " " << o.payload_com_m.transpose() << " " << o.mass_scale;
    return s.str();
  };
  os << "robot " << c.robot.name << " " << c.robot.source << " " << c.robot.dof() << "\nrate_hz " << c.rate_hz
     << "\nduration_s " << c.duration_s << "\noffline " << c.offline << "\nstop_after_consecutive_overruns "
     << c.stop_after_consecutive_overruns << "\nprofile_plant " << c.profile_plant << "\nrealtime " << rt.fifo_priority
     << " " << rt.lock_memory << " " << rt.cpu << " " << rt.spin_margin_us << " " << rt.low_timer_slack
     << "\nplant.parameters " << rrr(c.robot) << "\nplant.model " << options(c.plant_model_options) << "\n";
  v("initial_q", c.initial.q);
  v("initial_qd", c.initial.qd);
  os << "friction " << friction_model_name(c.plant_options.friction.model) << "\nflexible " << c.plant_options.flexible
     << "\nsensing " << c.sensing.counts_per_rev << " " << c.sensing.noise_std << " " << c.sensing.seed << " "
     << static_cast<int>(c.sensing.velocity) << " " << c.sensing.velocity_cutoff_hz << "\n";
  v("sensing.gear_ratio", c.sensing.gear_ratio);
  os << "integrator " << integrator_method_name(in.method) << " " << in.rtol << " " << in.atol << " "
     << in.max_steps_per_tick << " " << in.reinit_each_tick << " " << in.initial_step << " " << in.max_order << " "
     << in.analytic_jacobian << " " << in.rk4_substeps << "\ncontroller " << static_cast<int>(c.controller)
     << "\ncontroller.model " << rrr(c.controller_robot) << " " << options(c.controller_model_options) << "\n";
  v("kp", c.gains.kp);
  v("kd", c.gains.kd);
  v("motor_velocity_gain", c.motor_velocity_gain);
  os << "torque_delay_ticks " << c.torque_delay_ticks << "\n";
  v("limits.torque", c.limits.tau_max);
  v("limits.q_min", c.limits.q_min);
  v("limits.q_max", c.limits.q_max);
  v("limits.qd_max", c.limits.qd_max);
  const LcmSettings& l = c.lcm;
  os << "lcm " << l.url << " " << l.state_channel << " " << l.batch_channel << " " << l.timing_channel << " "
     << l.command_channel << " " << l.status_channel << " " << l.parameter_channel << " " << l.planner_goal_channel << " " << l.obstacles_channel << " "
     << l.plan_channel << " " << l.publish_every << " " << l.batch_size << " "
     << l.max_messages_per_s << "\noutput '" << c.summary_path << "' '" << c.trace_path << "' " << c.trace_every << " "
     << c.progress << "\n";
  return os.str();
}

}  // namespace

TEST_CASE("the built-in defaults are the shipped files' values, key for key (the trajectory apart)", "[control][config]") {
  // A key left out of a configuration means what default.json (puma560.json)
  // says: parse the file, and parse nothing but its robot; every setting must
  // agree. (The file's trajectory is its demo; without one the arm holds, and
  // the summary says so.)
  const std::string path = GENERATE(std::string(RRR_DEFAULT_CONFIG), std::string(RRR_PUMA_CONFIG));
  INFO(path);
  const LoopConfig file = load_loop_config(path);
  const LoopConfig built_in = parse_loop_config(std::string(R"({"robot": ")") + file.robot.name + "\"}", "{}");
  CHECK(settings_text(built_in) == settings_text(file));
  CHECK_FALSE(file.trajectory.empty());
  CHECK(file.notes.empty());
  REQUIRE(built_in.trajectory.empty());
  REQUIRE(built_in.notes.size() == 1);
  CHECK(built_in.notes[0].find("no trajectory: the arm only holds") != std::string::npos);
}

TEST_CASE("without limits the RRR is held to default.json's: a goal at q1 = 5 rad is refused", "[control][config]") {
  CHECK_THROWS_WITH(parse_loop_config(R"({"trajectory": [{"q": [5, 0, 0], "duration": 1}]})", "q5"),
                    Catch::Contains("trajectory[0]: joint 1 goal 5 rad is outside limits.q_min/q_max"));
}

TEST_CASE("a parameters file's unknown key is named as the key in the file, not as a key path", "[control][config]") {
  // rrr_model --params p_typo.json read "p_typo.json.mm2: unknown key".
  CHECK_THROWS_WITH(parameters_from_json(nlohmann::json{{"mm2", 1.0}}, "p_typo.json"),
                    "p_typo.json: mm2: unknown key");
  CHECK_THROWS_WITH(parameters_from_json(nlohmann::json{{"m2", "x"}}, "dir/p.json"), "dir/p.json: m2: must be a number");
  CHECK_THROWS_WITH(parameters_from_json(nlohmann::json{{"mm2", 1.0}}, "controller.model"),
                    "controller.model.mm2: unknown key");
}

// --- Any arm as data: a 7-joint chain built in code (loop_fixtures.hpp) ------

TEST_CASE("a 7-joint arm given as data tracks its trajectory under computed torque and settles", "[control][chain]") {
  LoopConfig c = test::seven_joint_config();
  c.duration_s = 8.0;  // 6 s of motion, 2 s of hold
  const LoopResult r = test::run_loop(c);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(r.err_max.size() == 7);
  // With a perfect model the error is the zero-order hold's lag alone, so it
  // scales with the period: halving it halves the error.
  LoopConfig fast = c;
  fast.rate_hz = 2000.0;
  const LoopResult f = test::run_loop(fast);
  WARN("7-joint arm, perfect model: max tracking error " << r.err_max.transpose() << " rad at 1 kHz, "
                                                         << f.err_max.transpose() << " rad at 2 kHz");
  // Measured 1.24e-4 rad (joint 1) at 1 kHz, 6.22e-5 at 2 kHz (ratio 0.50):
  // larger than the PUMA's 7.6e-6 rad, whose large reflected motor inertia
  // dominates M; this arm has none. Bound: 50 % over the measured figure.
  CHECK(r.err_max.maxCoeff() < 1.9e-4);
  CHECK(f.err_max.maxCoeff() / r.err_max.maxCoeff() == Approx(0.5).margin(0.05));
  CHECK(r.err_max.minCoeff() > 1e-9);
  CHECK(r.final_error.cwiseAbs().maxCoeff() < 1e-9);
  CHECK(r.saturation_count == 0);
  // The same arm whose plant is 20 % heavier than its controller thinks
  // (plant.model.mass_scale, any chain): no integral action, so a steady
  // gravity offset remains at the end.
  LoopConfig heavy = c;
  heavy.plant_model_options.mass_scale = 1.2;
  const LoopResult h = test::run_loop(heavy);
  REQUIRE(h.reason == StopReason::kCompleted);
  WARN("7-joint arm, plant 20 % heavier: max tracking error " << h.err_max.transpose() << " rad");
  CHECK(h.err_max.maxCoeff() > 100 * r.err_max.maxCoeff());
  CHECK(h.final_error.cwiseAbs().maxCoeff() > 1e-4);
}

TEST_CASE("a payload in plant.model is carried by the last link: the held arm's torques grow by its weight", "[control][chain]") {
  // Hold the 7-joint arm still under PD + gravity with a model that knows
  // the payload: at rest tau = g(q) of the loaded arm. The torque difference
  // loaded minus unloaded is the payload's weight through the tool point's
  // Jacobian, tau_p = J_v(q)^T (-m_p a0) (virtual work), computed here from
  // finite differences of the tool position (not the chain's own algorithm).
  LoopConfig c = test::seven_joint_config();
  c.trajectory.clear();
  c.duration_s = 0.05;
  c.controller = ControllerType::kPdGravity;
  // A tool frame turned and offset from frame {7} (as a URDF's tool0 is), so
  // that the payload's tool-frame position must be carried into {7}.
  RobotDescription tooled = test::seven_joint_arm();
  tooled.tool = homogeneous(Eigen::AngleAxisd(0.9, Vector3(1, 1, 0).normalized()).toRotationMatrix(),
                            Vector3(0.05, 0.0, 0.12));
  c.robot.tool = c.controller_robot.tool = tooled.tool;
  const double mp = 1.5;
  const Vector3 r_tool(0.02, -0.01, 0.1);  // in the tool frame, m
  c.controller_model_options.payload_kg = mp;
  c.controller_model_options.payload_com_m = r_tool;
  c.plant_model_options = c.controller_model_options;
  const LoopResult loaded = test::run_loop(c);
  c.plant_model_options.payload_kg = c.controller_model_options.payload_kg = 0.0;
  const LoopResult bare = test::run_loop(c);
  REQUIRE(loaded.reason == StopReason::kCompleted);
  const std::unique_ptr<ArmModel> arm = make_arm_model(tooled);
  const JointVector q = c.initial.q;
  JointVector expected(7);
  const double h = 1e-6;
  for (int i = 0; i < 7; ++i) {
    JointVector qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    auto at = [&](const JointVector& x) {  // the payload's position in {0}
      const TipPose t = arm->tip_pose(x);
      return Vector3(t.position + t.orientation * r_tool);
    };
    const Vector3 dp = (at(qp) - at(qm)) / (2 * h);
    expected[i] = dp.dot(-mp * Vector3(0, 0, -9.81));  // torque holding m_p against gravity
  }
  INFO("loaded - bare " << (loaded.final_torque - bare.final_torque).transpose() << "\nexpected " << expected.transpose());
  // Central differences at h = 1e-6 rad: truncation ~h^2 and rounding
  // ~1e-16 / h on the Jacobian, ~1e-9 N m here; the arm holds q0 (exact
  // gravity model). Bound 1e-6 N m.
  CHECK((loaded.final_torque - bare.final_torque - expected).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(expected.cwiseAbs().maxCoeff() > 1.0);  // the payload is felt
}

TEST_CASE("a chain's missing limits and missing motor inertia are configuration errors naming the joint and the key",
          "[control][config][chain]") {
  RobotDescription d = test::seven_joint_arm();
  d.joints[2].tau_max = std::numeric_limits<double>::infinity();
  LoopConfig c = loop_config_for(d);
  c.initial.q = test::seven_joint_config().initial.q;
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("limits.torque: required") &&
                                                 Catch::Contains("joint 3 (\"joint3\")") &&
                                                 Catch::Contains("set limits.torque"));
  c.limits.tau_max[2] = 87.0;  // given by the configuration: accepted
  CHECK_NOTHROW(validate_loop_config(c));
  d = test::seven_joint_arm();
  d.joints[6].qd_max = std::numeric_limits<double>::infinity();
  c = loop_config_for(d);
  c.initial.q = test::seven_joint_config().initial.q;
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("limits.qd_max: required") && Catch::Contains("joint 7"));
  // No Jm anywhere: the controller's B must be given (the plant's does not reach it).
  c = test::seven_joint_config();
  c.plant_options.flexible = true;
  c.plant_options.joints.stiffness = JointVector::Constant(7, 2e4);
  c.plant_options.joints.damping = JointVector::Zero(7);
  c.plant_options.joints.motor_inertia = JointVector::Constant(7, 0.05);
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("controller.model.flexible.motor_inertia: required") &&
                                                 Catch::Contains("joint 1 (\"joint1\") has no motor inertia Jm"));
  CHECK_FALSE(nominal_motor_inertia(c.robot).has_value());
  // The analytic Jacobian is the RRR closed form's alone.
  c = test::seven_joint_config();
  CHECK_FALSE(c.integrator.analytic_jacobian);  // the default follows the model
  c.integrator.method = IntegratorMethod::kCvodeBdf;
  c.integrator.analytic_jacobian = true;
  CHECK_THROWS_WITH(validate_loop_config(c), Catch::Contains("integrator.jacobian") &&
                                                 Catch::Contains("seven_joint_test_arm"));
}

TEST_CASE("a continuous joint (no position limit) runs: infinite q limits are kept, never a fault", "[control][chain]") {
  RobotDescription d = test::seven_joint_arm();
  d.joints[6].q_min = -std::numeric_limits<double>::infinity();
  d.joints[6].q_max = std::numeric_limits<double>::infinity();
  LoopConfig c = loop_config_for(d);
  const LoopConfig ref = test::seven_joint_config();
  c.initial = ref.initial;
  c.trajectory = ref.trajectory;
  c.trajectory[1].q[6] = 9.0;  // beyond the Panda's 2.9 rad: a continuous joint may turn on
  c.limits.qd_max[6] = 20.0;
  c.duration_s = ref.duration_s + 2.0;  // and 2 s of hold
  c.offline = true;
  CHECK(std::isinf(c.limits.q_max[6]));
  const LoopResult r = test::run_loop(c);
  INFO(r.fault);
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.final_error.cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("the summary names the robot, where it came from, and its joints in order", "[control][chain]") {
  LoopConfig c = test::seven_joint_config();
  c.duration_s = 0.01;
  const nlohmann::json j = summary_json(c, test::run_loop(c));
  CHECK(j["robot"] == "seven_joint_test_arm");
  CHECK(j["robot_source"] == "built-in");
  CHECK(j["joints"] == 7);
  CHECK(j["joint_names"] == nlohmann::json({"joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7"}));
  const std::string text = summary_text(j);
  CHECK(text.find("robot              seven_joint_test_arm (built-in), 7 joints: joint1 joint2") != std::string::npos);
  const LoopConfig puma = test::puma_config();
  CHECK(summary_json(puma, LoopResult{})["robot"] == "puma560");
}

TEST_CASE("a 7-joint DH table in the configuration parses and runs as the same arm built in code",
          "[dh-reader][control][config]") {
  const std::string text = R"({
    "robot": {"name": "seven_joint_test_arm",
      "dh": [{"alpha": 0, "a": 0, "d": 0.333, "offset": 0}, {"alpha": -1.5707963267948966, "a": 0, "d": 0, "offset": 0},
             {"alpha": 1.5707963267948966, "a": 0, "d": 0.316, "offset": 0}, {"alpha": 1.5707963267948966, "a": 0.0825, "d": 0, "offset": 0},
             {"alpha": -1.5707963267948966, "a": -0.0825, "d": 0.384, "offset": 0}, {"alpha": 1.5707963267948966, "a": 0, "d": 0, "offset": 0},
             {"alpha": 1.5707963267948966, "a": 0.088, "d": 0, "offset": 0}],
      "links": [{"m": 4.97, "r": [0.0039, 0.0021, -0.0476], "I": [[0.703, 0, 0], [0, 0.707, 0], [0, 0, 0.0091]]},
                {"m": 0.647, "r": [-0.0031, -0.0287, 0.0035], "I": [[0.0079, 0, 0], [0, 0.0281, 0], [0, 0, 0.0260]]},
                {"m": 3.23, "r": [0.0275, 0.0392, -0.0666], "I": [[0.0372, 0, 0], [0, 0.0361, 0], [0, 0, 0.0108]]},
                {"m": 3.59, "r": [-0.0532, 0.1043, 0.0274], "I": [[0.0259, 0, 0], [0, 0.0195, 0], [0, 0, 0.0283]]},
                {"m": 1.23, "r": [-0.0120, 0.0411, -0.0384], "I": [[0.0355, 0, 0], [0, 0.0294, 0], [0, 0, 0.0086]]},
                {"m": 1.67, "r": [0.0601, -0.0141, -0.0105], "I": [[0.0020, 0, 0], [0, 0.0043, 0], [0, 0, 0.0054]]},
                {"m": 0.735, "r": [0.0105, -0.0043, 0.0617], "I": [[0.0126, 0, 0], [0, 0.0101, 0], [0, 0, 0.0048]]}]},
    "loop": {"duration_s": 6.0, "offline": true},
    "plant": {"initial_q": [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]},
    "limits": {"torque": [87, 87, 87, 87, 12, 12, 12],
               "q_min": [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973],
               "q_max": [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973],
               "qd_max": [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]},
    "trajectory": [{"q": [0.5, -0.3, 0.4, -1.8, 0.3, 1.9, 0.2], "duration": 2.0},
                   {"q": [-0.4, 0.2, -0.3, -2.6, -0.4, 1.2, 1.2], "duration": 2.0},
                   {"q": [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785], "duration": 2.0}],
    "output": {"progress": false}
  })";
  LoopConfig parsed = parse_loop_config(text, "dh7");
  REQUIRE(parsed.dof() == 7);
  const LoopResult a = test::run_loop(parsed);
  const LoopResult b = test::run_loop(test::seven_joint_config());
  REQUIRE(a.reason == StopReason::kCompleted);
  CHECK(a.final_state.q == b.final_state.q);  // the same arm, bit for bit
  CHECK(a.err_max == b.err_max);
}

TEST_CASE("the robot key: a shipped name, or an object read by the description readers, and errors name robot.*",
          "[control][config]") {
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": "ur7"})", "t"),
                    Catch::StartsWith("robot: unknown robot \"ur7\"") && Catch::Contains("\"rrr\", \"puma560\""));
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": 3})", "t"), Catch::StartsWith("robot: must be a shipped robot"));
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": {"urdf": "arm.urdf", "tip_link": "t"}})", "t"),
                    Catch::StartsWith("robot.base_link: required"));
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": {"urdf": "a.urdf", "dh": []}})", "t"),
                    Catch::StartsWith("robot: give exactly one of \"urdf\" or \"dh\""));
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": {"urdf": "a.urdf", "base_link": "b", "tip_link": "t", "mass": 1}})", "t"),
                    Catch::StartsWith("robot.mass: unknown key"));
  // A reader's error is a ConfigError under "robot"; a relative path is the
  // configuration folder's (whatever the reader then says about the file).
  CHECK_THROWS_AS(parse_loop_config(R"({"robot": {"urdf": "arm.urdf", "base_link": "b", "tip_link": "t"}})", "t",
                                    "/some/folder"),
                  ConfigError);
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": {"urdf": "arm.urdf", "base_link": "b", "tip_link": "t"}})", "t",
                                      "/some/folder"),
                    Catch::StartsWith("robot: ") && Catch::Contains("/some/folder/arm.urdf"));
  // plant.model is the chain's, plant.puma560 the PUMA's name for the same keys.
  const LoopConfig a = parse_loop_config(R"({"robot": "puma560", "plant": {"model": {"payload_kg": 2, "mass_scale": 1.5}}})", "a");
  const LoopConfig b = parse_loop_config(R"({"robot": "puma560", "plant": {"puma560": {"payload_kg": 2, "mass_scale": 1.5}}})", "b");
  CHECK(a.plant_model_options.payload_kg == 2.0);
  CHECK(a.plant_model_options.mass_scale == 1.5);
  CHECK(b.plant_model_options.payload_kg == 2.0);
  CHECK(a.controller_model_options.payload_kg == 0.0);  // nothing under plant reaches the controller
  CHECK(a.plant_model()->mass_matrix(JointVector::Zero(6)) == b.plant_model()->mass_matrix(JointVector::Zero(6)));
  CHECK_THROWS_WITH(parse_loop_config(R"({"plant": {"model": {"payload_kg": 1}}})", "t"),
                    Catch::StartsWith("plant.model: for a chain"));
  CHECK_THROWS_WITH(parse_loop_config(R"({"plant": {"puma560": {"payload_kg": 1}}})", "t"),
                    Catch::StartsWith("plant.puma560: for robot \"puma560\" only"));
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": "puma560", "plant": {"parameters": {"m1": 1}}})", "t"),
                    Catch::StartsWith("plant.parameters: for the RRR's closed form only"));
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": "puma560", "controller": {"model": {"payload_kg": 1, "m3": 2}}})", "t"),
                    Catch::StartsWith("controller.model.m3: unknown key"));
}

TEST_CASE("without plant.initial_q a joint whose range leaves 0 out starts at the middle of its range, and says so",
          "[control][config]") {
  // The Panda's joint 4 is limited to [-3.0718, -0.0698] rad in panda.urdf:
  // q = 0 is outside, so the arm starts there at -1.5708 rad; the others at 0.
  const LoopConfig c = parse_loop_config(R"({"robot": "panda", "loop": {"duration_s": 0.1}})", "panda test");
  REQUIRE(c.dof() == 7);
  CHECK(c.initial.q[3] == Approx(-1.5708).epsilon(1e-12));
  for (int i : {0, 1, 2, 4, 5, 6}) CHECK(c.initial.q[i] == 0.0);
  bool noted = false;
  for (const std::string& n : c.notes) noted = noted || n.find("joint 4 (\"panda_joint4\") starts at -1.5708") != std::string::npos;
  CHECK(noted);
  // Given explicitly, the start is the configuration's (and outside its range, an error).
  CHECK_THROWS_WITH(parse_loop_config(R"({"robot": "panda", "plant": {"initial_q": [0, 0, 0, 0, 0, 0, 0]}})", "t"),
                    Catch::Contains("plant.initial_q[3]"));
}

TEST_CASE("a command the loop cannot apply is answered not applied with the reason, and the motion goes on unchanged",
          "[control][command]") {
  // The command thread validates before the loop sees a command, so the
  // loop's own refusal (LoopEvent::kCommandFailed) is reached here by
  // handing it a command directly: one too many waypoints, then a valid HOLD.
  LoopConfig c = test::default_config();
  c.duration_s = 0.1;
  SpscRing<LoopCommand> commands(8);
  SpscRing<LoopEvent> events(64);
  LoopChannels ch;
  ch.commands = &commands;
  ch.events = &events;
  ControlLoop loop(c, ch);
  LoopCommand bad;
  bad.kind = LoopCommand::kTrajectory;
  bad.seq = 7;
  bad.num_waypoints = QuinticTrajectory::kMaxWaypoints + 1;
  LoopCommand hold;
  hold.kind = LoopCommand::kHold;
  hold.seq = 8;
  REQUIRE(commands.try_push(bad));
  REQUIRE(commands.try_push(hold));
  std::atomic<bool> stop{false};
  loop.run(stop);
  const LoopResult& r = loop.result();
  REQUIRE(r.reason == StopReason::kCompleted);
  CHECK(r.commands_applied == 1);  // the HOLD only
  std::vector<LoopEvent> got;
  LoopEvent e;
  while (events.try_pop(e)) got.push_back(e);
  const auto failed = std::find_if(got.begin(), got.end(), [](const LoopEvent& x) { return x.kind == LoopEvent::kCommandFailed; });
  REQUIRE(failed != got.end());
  CHECK(failed->seq == 7);
  CHECK(failed->tick == 0);  // the first tick, which popped it
  REQUIRE(failed->reason != nullptr);
  CHECK(std::string(failed->reason) == "too many waypoints");
  CHECK(failed->mode == LoopMode::kRunning);  // the refused command changed nothing
  const auto applied = std::find_if(got.begin(), got.end(), [](const LoopEvent& x) { return x.kind == LoopEvent::kCommandApplied; });
  REQUIRE(applied != got.end());
  CHECK(applied->seq == 8);
  CHECK(applied->mode == LoopMode::kHolding);
  CHECK(std::count_if(got.begin(), got.end(), [](const LoopEvent& x) { return x.kind == LoopEvent::kCommandFailed; }) == 1);
}
