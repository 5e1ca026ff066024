// The rrr_model CLI: golden JSON for one pose of each command (compared
// numerically), and one-line errors with exit code 2 for bad arguments.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "two_mass.hpp"
#include <sstream>
#include <string>

using nlohmann::json;
using namespace rrr;

namespace {

using test::Run;
using test::slurp;

Run run_model(const std::string& args) { return test::run_command(RRR_MODEL_EXE, args); }

// Numbers within 1e-12 (absolute, or relative for large values); same shape and keys.
void check_close(const json& actual, const json& expected, const std::string& path) {
  INFO("at " << path);
  if (expected.is_number()) {
    REQUIRE(actual.is_number());
    CHECK(actual.get<double>() == Approx(expected.get<double>()).epsilon(1e-12).margin(1e-12));
  } else if (expected.is_array()) {
    REQUIRE(actual.is_array());
    REQUIRE(actual.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) check_close(actual[i], expected[i], path + "[" + std::to_string(i) + "]");
  } else if (expected.is_object()) {
    REQUIRE(actual.is_object());
    REQUIRE(actual.size() == expected.size());
    for (const auto& [key, value] : expected.items()) {
      REQUIRE(actual.contains(key));
      check_close(actual[key], value, path + "." + key);
    }
  } else {
    CHECK(actual == expected);
  }
}

void check_golden(const std::string& args, const std::string& golden_file) {
  const Run r = run_model(args);
  INFO(args << "\nstderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const json expected = json::parse(slurp(std::string(RRR_GOLDEN_DIR) + "/" + golden_file));
  check_close(json::parse(r.out), expected, "");
}

void check_usage_error(const std::string& args, const std::string& needle) {
  const Run r = run_model(args);
  INFO(args << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err.find(needle) != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

}  // namespace

TEST_CASE("rrr_model fk matches its golden output", "[cli]") {
  check_golden("fk --robot puma560 --q 0.1,-0.5,0.3,0.7,-0.2,1.1", "fk_puma560.json");
}

TEST_CASE("rrr_model jacobian matches its golden output", "[cli]") {
  check_golden("jacobian --robot puma560 --q 0.1,-0.5,0.3,0.7,-0.2,1.1", "jacobian_puma560.json");
}

TEST_CASE("rrr_model dynamics matches its golden output", "[cli]") {
  check_golden("dynamics --q 0.1,0.2,0.3 --qd 1,2,3 --tau 0.5,-0.2,0.1", "dynamics_default.json");
}

TEST_CASE("rrr_model dynamics reads parameters from a file", "[cli]") {
  {
    std::ofstream f("rrr_model_cli_params.json");
    f << R"({ "m3": 2.0, "b1": 0.5 })";
  }
  const Run r = run_model("dynamics --q 0,0,0 --qd 1,0,0 --tau 0,0,0 --params rrr_model_cli_params.json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  // F1 = b1 qd1 = 0.5; K2 = 0.5 L3 g m3 cos 0 = 0.5 * 0.35 * 9.81 * 2.0
  CHECK(j["F"][0].get<double>() == Approx(0.5));
  CHECK(j["K"][1].get<double>() == Approx(0.5 * 0.35 * 9.81 * 2.0));
}

TEST_CASE("rrr_model rejects bad arguments with one line and exit code 2", "[cli]") {
  check_usage_error("", "missing command");
  check_usage_error("fly", "unknown command 'fly'");
  check_usage_error("fk --robot kuka --q 0,0,0,0,0,0", "unknown robot 'kuka'");
  check_usage_error("fk --robot puma560 --q 0,0,0", "--q expects 6");
  check_usage_error("fk --robot puma560 --q 0,0,abc,0,0,0", "'abc' is not a number");
  check_usage_error("fk --robot puma560", "--q is required");
  check_usage_error("jacobian --robot puma560 --q 0,0,0,0,0,0 --speed 3", "not expected: 3 --speed");
  check_usage_error("dynamics --q 0,0,0 --qd 0,0,0 --tau 0,0", "--tau expects 3");
  check_usage_error("dynamics --q 0,0,nan --qd 0,0,0 --tau 0,0,0", "not finite");
  check_usage_error("dynamics --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --params /nonexistent.json", "cannot be opened");
  {
    std::ofstream f("rrr_model_cli_bad_params.json");
    f << R"({ "m2": -1.0 })";
  }
  check_usage_error("dynamics --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --params rrr_model_cli_bad_params.json", "m2 must be");
  {
    std::ofstream f("rrr_model_cli_unknown_params.json");
    f << R"({ "mass2": 1.0 })";
  }
  check_usage_error("dynamics --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --params rrr_model_cli_unknown_params.json",
                    "mass2: unknown key");
}

TEST_CASE("rrr_model simulate follows the exact quadratic of the decoupled q3", "[cli][simulate]") {
  // q3(T) = q3_0 + qd3_0 T + tau3 T^2 / (2 I3) with I3 = 0.005: 0.1 + 0.2*2 + 0.01*4/0.01 = 4.5
  for (const char* integrator : {"cvode-adams", "cvode-bdf", "rk4"}) {
    const Run r = run_model(std::string("simulate --q 0.3,0.1,0.1 --qd 0,0,0.2 --tau 0,0,0.01 --duration 2 --integrator ") +
                            integrator);
    INFO(integrator << " " << r.err);
    REQUIRE(r.exit_code == 0);
    const json j = json::parse(r.out);
    CHECK(j["t"].get<double>() == 2.0);
    CHECK(j["q"][2].get<double>() == Approx(4.5).margin(1e-6));
    CHECK(j["qd"][2].get<double>() == Approx(0.2 + 0.01 * 2 / 0.005).margin(1e-6));
    CHECK(j["steps"].get<long>() >= 2000);
    CHECK(j["rhs_evals"].get<long>() >= j["steps"].get<long>());
  }
}

TEST_CASE("rrr_model simulate conserves energy and prints every Nth sample", "[cli][simulate]") {
  const Run r = run_model("simulate --q 0.3,1.0,0 --qd 0,0,2 --tau 0,0,0 --duration 1 --integrator rk4 --every 100");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 11);  // t = 0, 0.1, ..., 1.0
  CHECK(j[10]["t"].get<double>() == 1.0);
  for (const auto& s : j) CHECK(s["energy"].get<double>() == Approx(j[0]["energy"].get<double>()).epsilon(1e-7));
}

TEST_CASE("rrr_model simulate holds torque rows from a file and rejects short files", "[cli][simulate]") {
  {
    std::ofstream f("tau_rows.csv");
    f << "tau1,tau2,tau3\n";
    for (int k = 0; k < 10; ++k) f << "0,0," << (k < 5 ? 0.01 : -0.01) << "\n";
  }
  // q3: +0.01 N m for 5 ms then -0.01 for 5 ms: qd3 returns to 0; q3 = 2 * 0.5 a t^2 + v t with a = 2 rad/s^2.
  const Run r = run_model("simulate --q 0,0,0 --qd 0,0,0 --tau-file tau_rows.csv --duration 0.01 --integrator rk4");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["qd"][2].get<double>() == Approx(0).margin(1e-12));
  CHECK(j["q"][2].get<double>() == Approx(2 * 0.005 * 0.005).epsilon(1e-9));
  check_usage_error("simulate --q 0,0,0 --qd 0,0,0 --tau-file tau_rows.csv --duration 0.02", "has 10 rows, the run needs 20");
  check_usage_error("simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 1 --integrator euler", "unknown 'euler'");
  check_usage_error("simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 0.0015", "whole multiple");
  check_usage_error("simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0", "--duration is required");
}

TEST_CASE("rrr_model dynamics --robot puma560 prints M, c, g and qdd that satisfy tau = M qdd + c + g", "[cli]") {
  const std::string state = " --q 0.1,0.5,-0.3,0.2,0.4,0.1 --qd 0.1,-0.2,0.3,-0.4,0.5,-0.6 --tau 1,-2,3,-0.4,0.5,-0.06";
  const Run r = run_model("dynamics --robot puma560" + state);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  const double tau[6] = {1, -2, 3, -0.4, 0.5, -0.06};
  for (int i = 0; i < 6; ++i) {
    double sum = j["c"][i].get<double>() + j["g"][i].get<double>();
    for (int k = 0; k < 6; ++k) {
      sum += j["M"][i][k].get<double>() * j["qdd"][k].get<double>();
      CHECK(j["M"][i][k].get<double>() == j["M"][k][i].get<double>());
    }
    CHECK(sum == Approx(tau[i]).margin(1e-9));
  }
  const Run bare = run_model("dynamics --robot puma560 --no-motor-inertia" + state);
  REQUIRE(bare.exit_code == 0);
  const json b = json::parse(bare.out);
  // Only the diagonal changes, by G^2 Jm (joint 1: 62.6111^2 * 291e-6 kg m^2).
  CHECK(j["M"][0][0].get<double>() - b["M"][0][0].get<double>() == Approx(62.6111 * 62.6111 * 291e-6));
  CHECK(j["M"][0][1].get<double>() == b["M"][0][1].get<double>());
  check_usage_error("dynamics --robot puma560 --q 0,0,0 --qd 0,0,0,0,0,0 --tau 0,0,0,0,0,0", "--q expects 6");
  check_usage_error("dynamics --robot kuka --q 0,0,0 --qd 0,0,0 --tau 0,0,0", "unknown robot 'kuka'");
  check_usage_error("dynamics --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --no-motor-inertia", "--no-motor-inertia is for");
}

TEST_CASE("rrr_model simulate --robot puma560 conserves energy in free fall, every integrator", "[cli][simulate]") {
  // Free fall of all six joints from rest: T + U stays constant, every integrator.
  for (const char* integrator : {"cvode-adams", "cvode-bdf", "rk4"}) {
    const Run r = run_model(std::string("simulate --robot puma560 --q 0.3,-0.5,0.4,0.2,-0.6,0.1 --qd 0,0,0,0,0,0 "
                                        "--tau 0,0,0,0,0,0 --duration 0.5 --every 50 --integrator ") +
                            integrator);
    INFO(integrator << " " << r.err);
    REQUIRE(r.exit_code == 0);
    const json j = json::parse(r.out);
    REQUIRE(j.size() == 11);
    REQUIRE(j[10]["q"].size() == 6);
    CHECK(std::abs(j[10]["q"][1].get<double>() - (-0.5)) > 0.05);  // the shoulder fell
    for (const auto& s : j) CHECK(s["energy"].get<double>() == Approx(j[0]["energy"].get<double>()).epsilon(1e-7));
  }
  check_usage_error("simulate --robot puma560 --q 0,0,0 --qd 0,0,0,0,0,0 --tau 0,0,0,0,0,0 --duration 1",
                    "--q expects 6");
  check_usage_error("simulate --robot puma560 --q 0,0,0,0,0,0 --qd 0,0,0,0,0,0 --tau 0,0,0,0,0,0 --duration 1 "
                    "--params x.json",
                    "--params is for the RRR");
  check_usage_error("simulate --robot kuka --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 1", "unknown robot 'kuka'");
}

TEST_CASE("rrr_model simulate --flexible: the decoupled tool roll follows the two-mass closed form", "[cli][simulate]") {
  // Joint 3 rolls the tool only (I3 = 0.005 kg m^2, b3 = 0): with a motor B3
  // behind a spring K3 and damper D3 it is a two-mass system under tau3.
  // Its closed form: two_mass.hpp.
  const double J = 0.005, B = 0.002, K = 2e4, D = 0.5, tau = 0.01, T = 0.2;
  const test::TwoMassState exact = test::two_mass_response(J, B, K, D, tau, T);
  for (const char* integrator : {"cvode-bdf", "cvode-adams"}) {
    const Run run = run_model(std::string("simulate --flexible --stiffness 1e5,5e4,2e4 --joint-damping 5,2,0.5 "
                                          "--motor-inertia 0.05,0.02,0.002 --q 0.1,0.2,0 --qd 0,0,0 "
                                          "--tau 0,0,0.01 --duration 0.2 --integrator ") +
                              integrator);
    INFO(integrator << " " << run.err);
    REQUIRE(run.exit_code == 0);
    const json j = json::parse(run.out);
    REQUIRE(j["theta"].size() == 3);
    REQUIRE(j["thetad"].size() == 3);
    CHECK(j["q"][2].get<double>() == Approx(exact.q).epsilon(0).margin(1e-9));
    CHECK(j["theta"][2].get<double>() == Approx(exact.theta).epsilon(0).margin(1e-9));
  }
}

TEST_CASE("rrr_model simulate --flexible: undamped energy is conserved, and the stiff PUMA tends to the rigid one",
          "[cli][simulate]") {
  const Run r = run_model("simulate --flexible --stiffness 2e3,1e3,500 --motor-inertia 0.05,0.02,0.002 "
                          "--q 0.3,1.0,0 --qd 0,0,2 --theta 0.32,0.97,0.01 --thetad 0,0.5,2 --tau 0,0,0 "
                          "--duration 1 --every 100 --integrator cvode-bdf");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j.size() == 11);
  CHECK(j[0]["theta"][0].get<double>() == 0.32);
  for (const auto& s : j) CHECK(s["energy"].get<double>() == Approx(j[0]["energy"].get<double>()).epsilon(1e-7));
  // The PUMA's default B is G^2 Jm, taken out of M: very stiff joints move
  // like the rigid PUMA with its motor inertia in M.
  const std::string arm = "--robot puma560 --q 0.3,-0.5,0.4,0.2,-0.6,0.1 --qd 0,0,0,0,0,0 --tau 0,0,0,0,0,0 "
                          "--duration 0.2 --integrator cvode-bdf";
  const Run rigid = run_model("simulate " + arm);
  const Run stiff = run_model("simulate --flexible --stiffness 1e8,1e8,1e8,1e7,1e7,1e7 --joint-damping "
                              "2e3,4e3,2e3,50,50,50 " + arm);
  INFO(stiff.err);
  REQUIRE(rigid.exit_code == 0);
  REQUIRE(stiff.exit_code == 0);
  const json a = json::parse(rigid.out), b = json::parse(stiff.out);
  double worst = 0;
  for (int i = 0; i < 6; ++i) worst = std::max(worst, std::abs(a["q"][i].get<double>() - b["q"][i].get<double>()));
  CHECK(std::abs(a["q"][1].get<double>() - (-0.5)) > 0.05);  // it fell
  CHECK(worst < 1e-4);
}

TEST_CASE("rrr_model simulate --flexible refuses missing and misplaced parameters by name", "[cli][simulate]") {
  const std::string base = "simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 0.01 ";
  check_usage_error(base + "--stiffness 1,2,3", "need --flexible");
  check_usage_error(base + "--flexible --motor-inertia 1,1,1", "--flexible needs --stiffness");
  check_usage_error(base + "--flexible --stiffness 1,2,3", "--flexible needs --motor-inertia");
  check_usage_error(base + "--flexible --stiffness 1,2 --motor-inertia 1,1,1", "--stiffness expects 3");
  check_usage_error(base + "--flexible --stiffness 1,0,3 --motor-inertia 1,1,1", "stiffness[1]");
}

TEST_CASE("simulate with stick-slip friction reports the stop of a sliding joint at t* = T ln(1 + b v0 / c)",
          "[cli]") {
  // The RRR's tool roll q3 is decoupled (M33 = I3 = 0.005 kg m^2, no gravity
  // on it) while joints 1 and 2 are held by a 100 N m Coulomb level. Sliding
  // from v0 = 1 rad/s under b = 0.002 N m s/rad, c = 0.003 N m: J v' = -b v - c
  // stops at t* = T ln(1 + b v0 / c) = 1.2770641 s (T = J / b = 2.5 s) and
  // sticks there, at q3* = T (v0 + c / b) (1 - e^(-t*/T)) - (c / b) t*.
  const double J = 0.005, b = 0.002, c = 0.003, v0 = 1.0, T = J / b;
  const double t_stop = T * std::log(1 + b * v0 / c);
  const double q_stop = T * (v0 + c / b) * (1 - std::exp(-t_stop / T)) - c / b * t_stop;
  const std::string args =
      "simulate --q 0.2,0.3,0 --qd 0,0,1 --tau 0,0,0 --duration 2 --friction stick_slip --viscous 0,0,0.002 "
      "--coulomb 100,100,0.003";
  for (const std::string integrator : {"cvode-adams", "rk4"}) {
    INFO(integrator);
    const Run r = run_model(args + " --integrator " + integrator);
    REQUIRE(r.exit_code == 0);
    const json out = json::parse(r.out);
    const json& fr = out.at("friction");
    CHECK(fr.at("sticks") == 1);
    CHECK(fr.at("breakaways") == 0);
    CHECK(fr.at("unlogged") == 0);
    REQUIRE(fr.at("events").size() == 1u);
    const json& e = fr.at("events")[0];
    CHECK(e.at("joint") == 2);
    CHECK(e.at("kind") == "stick");
    CHECK(e.at("direction") == 1);
    if (integrator == "rk4") {
      // RK4 sees the stop at the end of the 1 ms tick in which v changed sign.
      CHECK(e.at("t").get<double>() == Approx(std::ceil(t_stop * 1e3) * 1e-3).margin(1e-12));
    } else {
      // Located by root finding: measured 2.4e-9 s from t*, bound 1e-8 s.
      CHECK(e.at("t").get<double>() == Approx(t_stop).epsilon(0).margin(1e-8));
      CHECK(out.at("q")[2].get<double>() == Approx(q_stop).epsilon(0).margin(1e-8));
    }
    CHECK(out.at("qd")[2] == 0.0);
    CHECK(out.at("q")[0] == 0.2);  // joints 1 and 2 held
  }
  // Friction parameters without a model, and unknown models, are refused by name.
  const Run bare = run_model("simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 1 --viscous 1,1,1");
  CHECK(bare.exit_code == 2);
  CHECK(bare.err.find("need --friction") != std::string::npos);
  const Run unknown = run_model("simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 1 --friction sticky");
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.err.find("--friction: unknown 'sticky'") != std::string::npos);
  const Run bad = run_model("simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 1 --friction smooth --coulomb 1,-1,1");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("coulomb_positive[1]") != std::string::npos);
}
