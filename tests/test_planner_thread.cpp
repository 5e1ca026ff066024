// rrr_control's planner thread (lcm_bridge/planner_worker.hpp) with the real
// NMPC, through ControlApp as main() runs it, offline: the shipped planner
// configurations reach their goals around their spheres, checked from the
// trace with the test's own geometry; two runs are bit-identical. CasADi's
// solvers: label planner, not under AddressSanitizer (test_nmpc_planner).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lcm_bridge/control_app.hpp"
#include "read_csv.hpp"
#include "rrr_drawing.hpp"
#include "run_command.hpp"
#include "sampled_clearance.hpp"

using namespace rrr;

namespace {

struct AppRun {
  LoopResult result;
  PlannerReport report;
  std::vector<std::vector<double>> rows;  // the trace: t, tick, q (n), qd (n), tau (n), q_des (n), ...
  std::string text;
};

AppRun run_offline(const std::string& config_file, const std::string& trace_path) {
  LoopConfig c = load_loop_config(config_file);
  c.offline = true;
  c.progress = false;
  AppRun out;
  {
    TraceWriter trace(trace_path, 1, c.dof());
    ControlApp app(c, nullptr, &trace);
    std::atomic<bool> stop{false};
    app.start(stop);
    out.result = app.wait();
    out.report = *app.planner_report();
    REQUIRE(trace.close());
  }
  std::ifstream in(trace_path);
  std::stringstream all;
  all << in.rdbuf();
  out.text = all.str();
  std::istringstream lines(out.text);
  out.rows = test::read_csv_rows(lines);
  return out;
}

/// The checks every shipped demo passes (test_rrr_control_cli's "every
/// shipped configuration"): completed, no saturation, and the traced q and
/// qd within the file's own limits at every tick.
void check_within_the_files_limits(const AppRun& r, const std::string& config_file) {
  const LoopConfig c = load_loop_config(config_file);
  CHECK(r.result.reason == StopReason::kCompleted);
  CHECK(r.result.saturated_ticks == 0);
  const int n = c.dof();
  for (const auto& row : r.rows) {
    for (int j = 0; j < n; ++j) {
      REQUIRE(row[2 + j] >= c.limits.q_min[j]);
      REQUIRE(row[2 + j] <= c.limits.q_max[j]);
      REQUIRE(std::abs(row[2 + n + j]) <= c.limits.qd_max[j]);
    }
  }
}

}  // namespace

TEST_CASE("the planner thread moves the RRR around its sphere to the goal, every 1 ms tick clear of it", "[planner]") {
  const AppRun r = run_offline(RRR_CONFIG_DIR "/rrr_planner.json", "rrr_planner.csv");
  REQUIRE(r.result.reason == StopReason::kCompleted);
  check_within_the_files_limits(r, RRR_CONFIG_DIR "/rrr_planner.json");
  CHECK(r.report.solves == 60);  // 3 s at 20 Hz
  CHECK(r.report.refused == 0);
  CHECK(r.result.planning.plans_followed == 60);
  CHECK(r.report.guide.found);
  // The goal of rrr_planner.json, reached (and at rest).
  const double goal[3] = {1.2, 1.9, 0.5};
  for (int j = 0; j < 3; ++j) CHECK(std::abs(r.result.final_state.q[j] - goal[j]) < 1e-3);
  CHECK(r.result.final_state.qd.cwiseAbs().maxCoeff() < 1e-3);
  // The executed motion against the sphere (0.45, 0.45) r 0.08, the test's own drawing.
  double worst = 1e9;
  for (const auto& row : r.rows) worst = std::min(worst, test::rrr_sampled_clearance(row[2], row[3], 0.45, 0.45, 0.08));
  WARN("RRR: smallest clearance over " << r.rows.size() << " ticks " << worst << " m");
  // The straight move passes through the sphere (at t = 1.5 s of a quintic, by this drawing)...
  CHECK(test::rrr_sampled_clearance(0.45, 1.05, 0.45, 0.45, 0.08) < 0);
  // ... the planned one keeps clear. Measured 0.047 m. The constraint keeps 0.02 m at
  // its checked points; the motion between them and the tracking error may take some
  // of it. Bound: half that margin kept, 0.01 m. (The trace's q is the true q: the
  // sensors are ideal in this file.)
  CHECK(worst > 0.01);
}

TEST_CASE("the planner thread moves the PUMA 560 around its sphere to the goal, every 1 ms tick clear of it",
          "[planner]") {
  const AppRun r = run_offline(RRR_CONFIG_DIR "/puma560_planner.json", "puma_planner.csv");
  REQUIRE(r.result.reason == StopReason::kCompleted);
  check_within_the_files_limits(r, RRR_CONFIG_DIR "/puma560_planner.json");
  CHECK(r.report.solves == 80);
  CHECK(r.report.refused == 0);
  const double goal[6] = {1.2, 1.0, -0.8, 0.0, 1.0, 0.0};
  for (int j = 0; j < 6; ++j) CHECK(std::abs(r.result.final_state.q[j] - goal[j]) < 1e-3);
  // Clearance by sampling the PUMA's capsules (0.08 m) between consecutive
  // frame origins that are apart, and the tool sphere (0.05 m), against
  // (0.25, 0.35, 0.23) r 0.1.
  const auto model = make_arm_model(puma560_description());
  std::vector<std::pair<int, int>> segments;
  const FrameOrigins f = model->frame_origins(JointVector::Constant(6, 0.3));
  for (int i = 0; i + 1 < f.count; ++i) {
    if ((f.p[i + 1] - f.p[i]).norm() > 1e-6) segments.emplace_back(i, i + 1);
  }
  REQUIRE(segments.size() == 3);  // shoulder offset, upper arm, forearm
  const std::vector<double> radii(segments.size(), 0.08);
  double worst = 1e9;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    JointVector q(6);
    for (int j = 0; j < 6; ++j) q[j] = r.rows[k][2 + j];
    worst = std::min(worst, test::sampled_clearance(*model, q, Eigen::Vector3d(0.25, 0.35, 0.23), 0.1, segments, radii, 0.05));
  }
  WARN("PUMA: smallest clearance over " << r.rows.size() << " ticks " << worst << " m");
  CHECK(worst > 0.01);  // measured 0.051 m; bound as the RRR's
}

TEST_CASE("two offline runs with the planner thread are bit-identical", "[planner]") {
  const AppRun a = run_offline(RRR_CONFIG_DIR "/rrr_planner.json", "a.csv");
  const AppRun b = run_offline(RRR_CONFIG_DIR "/rrr_planner.json", "b.csv");
  REQUIRE(a.rows.size() == 3000);  // ticks 0..2999
  CHECK(a.text == b.text);
  CHECK(a.result.final_state.q == b.result.final_state.q);
}

TEST_CASE("rrr_control with the planner prints and writes what the planner did, and names a bad planner setting",
          "[planner]") {
  const test::Run r = test::run_command(RRR_CONTROL_EXE, "--config " RRR_CONFIG_DIR "/rrr_planner.json --offline --quiet "
                                                         "--summary s.json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("planner            constraint obstacles (1), rti, 20 Hz: 60 solves, 60 accepted, 0 refused"));
  CHECK_THAT(r.out, Catch::Contains("planner goal       reached"));
  const nlohmann::json j = nlohmann::json::parse(test::slurp("s.json"));
  CHECK(j["planner"]["reached"] == true);
  CHECK(j["planner"]["solves"] == 60);
  CHECK(j["planner"]["guide"]["found"] == true);
  CHECK(j["planner"]["solve_ms"]["median"].get<double>() > 0.0);
  CHECK(j["planner"]["goal_error_rad"].get<double>() < 1e-3);
  // A bad setting: exit 2, the key named, nothing started.
  std::ofstream("bad.json") << R"({"robot": "rrr", "planner": {"enabled": true, "goal_q": [1.2, 1.9], "rate_hz": 20}})";
  const test::Run bad = test::run_command(RRR_CONTROL_EXE, "--config bad.json --offline --quiet");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("planner.goal_q: must be an array of 3 numbers"));
  // A goal whose forearm lies across a sphere that does not move (the
  // elbow and the forearm at 45 degrees, through (0.45, 0.45)): refused at start.
  std::ofstream("blocked.json") << R"({"robot": "rrr", "planner": {"enabled": true, "rate_hz": 20,
    "goal_q": [0.7853981633974483, 0.7853981633974483, 0.0],
    "obstacles": [{"center": [0.45, 0.45, 0.0], "radius": 0.08}]}})";
  const test::Run blocked = test::run_command(RRR_CONTROL_EXE, "--config blocked.json --offline --quiet");
  CHECK(blocked.exit_code == 2);
  CHECK_THAT(blocked.err, Catch::Contains("planner.goal_q and planner.obstacles: the goal puts the arm -0."));
  CHECK_THAT(blocked.err, Catch::Contains("from obstacle 1 (negative: inside it), which does not move"));
}
