// rrr_model plan: the planner in closed loop with the plant and computed
// torque, checked from its JSON with the test's own geometry; and its usage
// errors. CasADi's solvers are loaded with dlopen(RTLD_DEEPBIND), which
// AddressSanitizer cannot run: label planner, left out of the sanitizer build.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "core/arm_model.hpp"
#include "core/robot_description.hpp"
#include "rrr_drawing.hpp"
#include "run_command.hpp"
#include "usage_error.hpp"

using nlohmann::json;
using rrr::test::Run;

namespace {

Run run_model(const std::string& args) { return rrr::test::run_command(RRR_MODEL_EXE, args); }

void check_usage_error(const std::string& args, const std::string& needle) {
  rrr::test::check_usage_error(RRR_MODEL_EXE, args, needle);
}

}  // namespace

using rrr::test::rrr_sampled_clearance;  // the test's own drawing of the RRR (rrr_drawing.hpp)

TEST_CASE("rrr_model plan drives the RRR around a sphere in closed loop to its goal, without clipping the torque",
          "[planner]") {
  const std::string move = "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --obstacle 0.45,0.45,0,0.08 --duration 2";
  const Run r = run_model(move);
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["t"].size() == 2001);  // 1 kHz, both ends
  CHECK(j["t"][1].get<double>() == Approx(0.001));
  CHECK(j["q"][0] == json::array({-0.3, 0.2, 0.0}));
  CHECK(j["solves"] == 40);
  CHECK(j["failed_solves"] == 0);
  double worst = INFINITY;
  for (const auto& q : j["q"]) worst = std::min(worst, rrr_sampled_clearance(q[0], q[1], 0.45, 0.45, 0.08));
  INFO("sampled clearance " << worst << " m, reported " << j["min_clearance"]);
  CHECK(worst > 0.0);
  CHECK(j["min_clearance"].get<double>() == Approx(worst).margin(1e-3));
  // The plan keeps the torque limits, so the law never had to be clipped.
  CHECK(j["saturated_ticks"] == 0);
  // The guide (on by default) leads it around the sphere to the goal.
  CHECK(j["guide"]["found"] == true);
  CHECK(j["reached"] == true);
  const auto& last = j["q"].back();
  CHECK(std::abs(last[0].get<double>() - 1.2) < 1e-3);
  CHECK(std::abs(last[1].get<double>() - 1.9) < 1e-3);
  CHECK(std::abs(last[2].get<double>() - 0.5) < 1e-3);
}

TEST_CASE("rrr_model plan without the guide stops against the sphere (the NMPC's local minimum)", "[planner]") {
  const Run r = run_model(
      "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --obstacle 0.45,0.45,0,0.08 --duration 3 --guide none");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["guide"]["used"] == false);
  CHECK(j["reached"] == false);
  // Measured: 0.95 rad from the goal, clear of the sphere, making no
  // progress: over the last second q stays within 0.01 rad of where it
  // ends (3.0e-3 rad measured: it oscillates there at 10 Hz, one RTI
  // sample in two).
  CHECK(j["final_error"].get<double>() > 0.5);
  const auto& end = j["q"].back();
  double spread = 0.0;
  for (std::size_t k = j["q"].size() - 1001; k < j["q"].size(); ++k)
    for (int i = 0; i < 3; ++i) spread = std::max(spread, std::abs(j["q"][k][i].get<double>() - end[i].get<double>()));
  INFO("spread over the last second " << spread << " rad, final speed " << j["final_speed"]);
  CHECK(spread < 1e-2);
  double worst = INFINITY;
  for (const auto& q : j["q"]) worst = std::min(worst, rrr_sampled_clearance(q[0], q[1], 0.45, 0.45, 0.08));
  CHECK(worst > 0.0);
}

TEST_CASE("rrr_model plan reaches a free goal to 1e-3 rad: the bare penalty mode goes through the sphere the constraint clears",
          "[planner]") {
  const Run free = run_model("plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --duration 3");
  REQUIRE(free.exit_code == 0);
  const json f = json::parse(free.out);
  CHECK(f["reached"] == true);
  const auto& last = f["q"].back();
  CHECK(std::abs(last[0].get<double>() - 1.2) < 1e-3);
  CHECK(std::abs(last[1].get<double>() - 1.9) < 1e-3);
  CHECK(std::abs(last[2].get<double>() - 0.5) < 1e-3);

  const Run pen = run_model(
      "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --obstacle 0.45,0.45,0,0.08 --duration 3 --obstacle-mode penalty "
      "--guide none");
  REQUIRE(pen.exit_code == 0);
  const json p = json::parse(pen.out);
  double worst = INFINITY;
  for (const auto& q : p["q"]) worst = std::min(worst, rrr_sampled_clearance(q[0], q[1], 0.45, 0.45, 0.08));
  INFO("penalty: sampled clearance " << worst << " m");
  CHECK(worst < 0.0);
  CHECK(p["min_clearance"].get<double>() < 0.0);
}

TEST_CASE("with 20 % mass error the adaptive law holds the goal to 1e-4 rad, carrying 1.2 x the nominal gravity, while "
          "computed torque stops short",
          "[planner]") {
  const std::string move =
      "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --obstacle 0.45,0.45,0,0.08 --duration 4 --mass-error 0.2 ";
  const Run ct = run_model(move + "--law computed_torque");
  const Run ad = run_model(move + "--law adaptive");
  REQUIRE(ct.exit_code == 0);
  REQUIRE(ad.exit_code == 0);
  const json c = json::parse(ct.out), a = json::parse(ad.out);
  // Measured: 1.6e-2 rad (computed torque: each plan starts at the measured
  // state, so its feedback never sees the offset), 8e-9 rad (adaptive).
  CHECK(c["final_error"].get<double>() > 1e-3);
  CHECK(c["reached"] == false);
  CHECK(a["final_error"].get<double>() < 1e-4);
  CHECK(a["reached"] == true);
  // At rest, the applied torque is the true arm's gravity: by the seed's
  // potential (q2 absolute, g along -y), K1 = (m2 L2/2 + m3 L2) g cos q1 and
  // K2 = m3 (L3/2) g cos q2 with the shipped m2 = 0.8 kg, m3 = 0.5 kg,
  // L2 = 0.4 m, L3 = 0.35 m, and the plant's masses 1.2 x those.
  const auto& q = a["q"].back();
  const auto& tau = a["tau"].back();
  const double K1 = (0.8 * 0.2 + 0.5 * 0.4) * 9.81 * std::cos(q[0].get<double>());
  const double K2 = 0.5 * 0.175 * 9.81 * std::cos(q[1].get<double>());
  CHECK(tau[0].get<double>() == Approx(1.2 * K1).epsilon(1e-6));
  CHECK(tau[1].get<double>() == Approx(1.2 * K2).epsilon(1e-6));
  CHECK(std::abs(tau[2].get<double>()) < 1e-9);
  CHECK(a["law"] == "adaptive");
  CHECK(a["mass_error"] == 0.2);
}

TEST_CASE("with 20 % mass error the momentum observer's estimate fed forward holds the PUMA's and the RRR's goals to "
          "1e-4 rad, the PUMA's torque at rest its true gravity, while computed torque alone stops short",
          "[planner]") {
  // The PUMA demo's move past its sphere (controller/rrr_control/config/puma560_planner.json).
  const std::string puma =
      "plan --robot puma560 --q0 0,0,0,0,0,0 --goal-q 1.2,1.0,-0.8,0,1,0 --obstacle 0.25,0.35,0.23,0.1 --duration 4 "
      "--mass-error 0.2 ";
  const Run ct = run_model(puma + "--law computed_torque");
  const Run ob = run_model(puma + "--law observer");
  REQUIRE(ct.exit_code == 0);
  REQUIRE(ob.exit_code == 0);
  const json c = json::parse(ct.out), o = json::parse(ob.out);
  // Measured: 2.4e-3 rad (computed torque alone) and 4.4e-7 rad (with the
  // observer, K_O = 200 1/s); the target is 1e-4 rad.
  CHECK(c["final_error"].get<double>() > 1e-3);
  CHECK(c["reached"] == false);
  CHECK(o["final_error"].get<double>() < 1e-4);
  CHECK(o["reached"] == true);
  CHECK(o["min_clearance"].get<double>() > 0.0);
  CHECK(o["law"] == "observer");
  CHECK(o["observer_gain"] == 200.0);
  // At rest the applied torque is the plant's gravity, and gravity is linear
  // in the masses and first moments, all 1.2 x the nominal: 1.2 x core's
  // nominal gravity at the final q (core's RNEA is checked against the
  // Lagrangian and finite differences in test_chain_model).
  const auto& q = o["q"].back();
  const auto& tau = o["tau"].back();
  rrr::JointVector qv(6);
  for (int j = 0; j < 6; ++j) qv[j] = q[j].get<double>();
  const rrr::JointVector g = rrr::make_arm_model(rrr::puma560_description())->gravity_terms(qv);
  CHECK(o["final_speed"].get<double>() < 1e-6);
  for (int j = 0; j < 6; ++j) {
    INFO("joint " << j + 1 << ": tau " << tau[j].get<double>() << ", 1.2 g " << 1.2 * g[j]);
    CHECK(std::abs(tau[j].get<double>() - 1.2 * g[j]) < 1e-6 * std::max(1.0, std::abs(g[j])));
  }
  // The RRR's move as above: the observer does it too.
  const Run rrr = run_model(
      "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --obstacle 0.45,0.45,0,0.08 --duration 3 --mass-error 0.2 --law observer");
  REQUIRE(rrr.exit_code == 0);
  CHECK(json::parse(rrr.out)["final_error"].get<double>() < 1e-4);  // measured 4.9e-9 rad
}

TEST_CASE("rrr_model plan refuses bad arguments with one line and exit code 2", "[planner]") {
  const std::string base = "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 ";
  check_usage_error(base + "--obstacle 0.45,0.45,0.08", "--obstacle (x,y,z,r in m) expects 4");
  check_usage_error(base + "--obstacle 0.45,0.45,0,-0.1", "radius must be");
  check_usage_error(base + "--obstacle-mode wall", "--obstacle-mode: unknown 'wall'");
  check_usage_error(base + "--solve-mode fast", "--solve-mode: unknown 'fast'");
  check_usage_error(base + "--law observer --observer-gain 2000", "--observer-gain must be in (0, 1000");
  check_usage_error(base + "--guide prm", "--guide: unknown 'prm'");
  check_usage_error(base + "--law pid", "--law: unknown 'pid'");
  check_usage_error(base + "--mass-error -1", "--mass-error must be > -1");
  check_usage_error("plan --robot puma560 --q0 0,0,0,0,0,0 --goal-q 0,0,0,0,0,0.1 --law adaptive",
                    "--law adaptive: tested gains exist for the RRR only");
  check_usage_error(base + "--guide-lookahead 0", "--guide-lookahead must be");
  check_usage_error(base + "--guide-clearance -0.1", "--guide-clearance must be");
  check_usage_error(base + "--guide-seed -3", "--guide-seed");
  check_usage_error(base + "--horizon 0", "planner.horizon");
  check_usage_error(base + "--dt 0.0505", "whole multiple");
  check_usage_error("plan --q0 -0.3,0.2,0 --goal-q 1.2,9,0.5", "--goal-q: joint 2 (elbow) is outside its limits");
  check_usage_error("plan --robot puma560 --q0 0,0,0 --goal-q 0,0,0", "--q0 expects 6");
  // The forearm at the goal lies across the sphere: the elbow at 0.4 m and the
  // tip at 0.75 m along the diagonal, so the forearm runs through the centre
  // (0.45, 0.45) and the clearance is -(0.05 m link + 0.08 m sphere).
  check_usage_error("plan --q0 -0.3,0.2,0 --goal-q 0.7853981633974483,0.7853981633974483,0 --obstacle 0.45,0.45,0,0.08",
                    "--goal-q and --obstacle: the goal puts the arm -0.130 m from obstacle 1 (negative: inside it)");
}

TEST_CASE("rrr_model plan takes a guide clearance below the NMPC's margin (the fallback follows it down)", "[planner]") {
  const Run r = run_model(
      "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --obstacle 0.45,0.45,0,0.08 --duration 0.1 --guide-clearance 0.01");
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["guide"]["found"] == true);
  CHECK(j["guide"]["clearance"] == 0.01);
}

TEST_CASE("rrr_model plan is deterministic: two runs execute the same motion bit for bit", "[planner]") {
  const std::string move = "plan --q0 -0.3,0.2,0 --goal-q 1.2,1.9,0.5 --obstacle 0.45,0.45,0,0.08 --duration 1";
  const Run a = run_model(move), b = run_model(move);
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  const json ja = json::parse(a.out), jb = json::parse(b.out);
  CHECK(ja["q"] == jb["q"]);
  CHECK(ja["qd"] == jb["qd"]);
  CHECK(ja["tau"] == jb["tau"]);
  CHECK(ja["min_clearance"] == jb["min_clearance"]);
}
