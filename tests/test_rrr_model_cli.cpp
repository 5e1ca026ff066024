// The rrr_model CLI: golden JSON for one pose of each command (compared
// numerically), and one-line errors with exit code 2 for bad arguments.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <Eigen/Core>

#include "description/load_robot.hpp"
#include "run_command.hpp"
#include "usage_error.hpp"
#include "two_mass.hpp"
#include <sstream>
#include <string>
#include <tuple>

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
  test::check_usage_error(RRR_MODEL_EXE, args, needle);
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

TEST_CASE("rrr_model dynamics agrees with the seed's Equations 1-3 solved by Cramer's rule", "[cli]") {
  // The seed's scalar equations of motion (Lagrange-Euler, its Equations 1-3,
  // with g in the second row of K: the seed's erratum), written out here with
  // parameters typed in, and solved for qdd1, qdd2 by Cramer's rule on the
  // 2x2 block, qdd3 = tau3 / I3: not the code's formula nor its solve.
  const double m2 = 1.3, m3 = 0.7, L2 = 0.45, L3 = 0.3, I1 = 0.03, I2 = 0.012, I3 = 0.004, g = 9.7;
  {
    std::ofstream f("seed_params.json");
    f << R"({ "m2": 1.3, "m3": 0.7, "L2": 0.45, "L3": 0.3, "I1": 0.03, "I2": 0.012, "I3": 0.004, "g": 9.7 })";
  }
  struct Case {
    double q1, q2, q3, qd1, qd2, qd3, tau1, tau2, tau3;
  };
  for (const Case& c : {Case{0.1, 0.2, 0.3, 1, 2, 3, 0.5, -0.2, 0.1}, Case{-0.7, 1.9, 0, -2.5, 0.4, 0, 3, 1.5, -0.02},
                       Case{2.0, -1.0, 1.0, 0, 0, 0, 0, 0, 0}}) {
    std::ostringstream args;
    args << "dynamics --params seed_params.json --q " << c.q1 << "," << c.q2 << "," << c.q3 << " --qd " << c.qd1 << ","
         << c.qd2 << "," << c.qd3 << " --tau " << c.tau1 << "," << c.tau2 << "," << c.tau3;
    const Run r = run_model(args.str());
    INFO(args.str() << "\nstderr: " << r.err);
    REQUIRE(r.exit_code == 0);
    const json j = json::parse(r.out);
    // Equation 1: tau1 = a11 qdd1 + a12 qdd2 + v1 + k1; Equation 2: tau2 = a12 qdd1 + a22 qdd2 + v2 + k2.
    const double a11 = I1 + 0.25 * L2 * L2 * m2 + L2 * L2 * m3;
    const double a12 = 0.5 * L2 * L3 * m3 * std::cos(c.q1 - c.q2);
    const double a22 = I2 + 0.25 * L3 * L3 * m3;
    const double v1 = 0.5 * L2 * L3 * m3 * std::sin(c.q1 - c.q2) * c.qd2 * c.qd2;
    const double v2 = -0.5 * L2 * L3 * m3 * std::sin(c.q1 - c.q2) * c.qd1 * c.qd1;
    const double k1 = 0.5 * L2 * g * m2 * std::cos(c.q1) + L2 * g * m3 * std::cos(c.q1);
    const double k2 = 0.5 * L3 * g * m3 * std::cos(c.q2);
    const double r1 = c.tau1 - v1 - k1, r2 = c.tau2 - v2 - k2;
    const double det = a11 * a22 - a12 * a12;
    const double qdd1 = (r1 * a22 - a12 * r2) / det, qdd2 = (a11 * r2 - a12 * r1) / det, qdd3 = c.tau3 / I3;
    const double expected_M[3][3] = {{a11, a12, 0}, {a12, a22, 0}, {0, 0, I3}};
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col)
        CHECK(j["M"][row][col].get<double>() == Approx(expected_M[row][col]).epsilon(1e-12).margin(1e-15));
    CHECK(j["V"][0].get<double>() == Approx(v1).epsilon(1e-12).margin(1e-15));
    CHECK(j["V"][1].get<double>() == Approx(v2).epsilon(1e-12).margin(1e-15));
    CHECK(j["V"][2].get<double>() == 0.0);
    CHECK(j["K"][0].get<double>() == Approx(k1).epsilon(1e-12).margin(1e-15));
    CHECK(j["K"][1].get<double>() == Approx(k2).epsilon(1e-12).margin(1e-15));
    CHECK(j["K"][2].get<double>() == 0.0);
    CHECK(j["qdd"][0].get<double>() == Approx(qdd1).epsilon(1e-12).margin(1e-12));
    CHECK(j["qdd"][1].get<double>() == Approx(qdd2).epsilon(1e-12).margin(1e-12));
    CHECK(j["qdd"][2].get<double>() == Approx(qdd3).epsilon(1e-12).margin(1e-12));
  }
}

// --- fk and jacobian for the RRR arm; the command line's rough edges ---------

TEST_CASE("rrr_model fk of the RRR arm is the planar two-link chain with the tool rolled about the forearm", "[cli]") {
  // By hand, L2 = 0.5, L3 = 0.25 m (a params file), q = (30, 90, 90) deg:
  // elbow = 0.5 (cos 30, sin 30) = (0.4330127018922193, 0.25); tip = elbow +
  // 0.25 (cos 90, sin 90) = (0.4330127018922193, 0.5); the tool frame
  // R = Rz(90) Rx(90) = [0 0 1; 1 0 0; 0 1 0] (x along the forearm, +y0).
  {
    std::ofstream f("links.json");
    f << R"({ "L2": 0.5, "L3": 0.25 })";
  }
  const Run r = run_model("fk --params links.json --q 0.5235987755982988,1.5707963267948966,1.5707963267948966");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  const double T[4][4] = {{0, 0, 1, 0.4330127018922193}, {1, 0, 0, 0.5}, {0, 1, 0, 0}, {0, 0, 0, 1}};
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) CHECK(j["T"][row][col].get<double>() == Approx(T[row][col]).margin(1e-15));
  REQUIRE(j["frames"].size() == 2);
  CHECK(j["frames"][0][0].get<double>() == Approx(0.4330127018922193).margin(1e-15));
  CHECK(j["frames"][0][1].get<double>() == Approx(0.25).margin(1e-15));
  CHECK(j["frames"][1][1].get<double>() == Approx(0.5).margin(1e-15));
  // The shipped lengths (0.4 + 0.35 m), arm stretched out along x0: the tip at 0.75 m, R = I.
  const json z = json::parse(run_model("fk --robot rrr --q 0,0,0").out);
  CHECK(z["T"][0][3].get<double>() == Approx(0.75).margin(1e-15));
  CHECK(z["T"][1][3].get<double>() == Approx(0.0).margin(1e-15));
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) CHECK(z["T"][row][col].get<double>() == (row == col ? 1.0 : 0.0));
}

TEST_CASE("rrr_model jacobian of the RRR arm matches central differences of its fk", "[cli]") {
  // Linear rows: d tip / dq; angular rows from dR R^T = [w]x. Differences of
  // rrr_model fk's own output at q +- h e_i, h = 1e-6: error about h^2 and
  // 1e-16 / h, so 1e-8.
  const double q[3] = {0.3, -0.7, 1.1}, h = 1e-6;
  auto fk = [](const double* x) {
    std::ostringstream args;
    args.precision(17);
    args << "fk --q " << x[0] << "," << x[1] << "," << x[2];
    const Run r = run_model(args.str());
    REQUIRE(r.exit_code == 0);
    const json j = json::parse(r.out);
    Eigen::Matrix4d T;
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) T(row, col) = j["T"][row][col].get<double>();
    return T;
  };
  const Run r = run_model("jacobian --q 0.3,-0.7,1.1");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["J"].size() == 6);
  REQUIRE(j["J"][0].size() == 3);
  const Eigen::Matrix3d R = fk(q).topLeftCorner<3, 3>();
  for (int i = 0; i < 3; ++i) {
    double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]};
    qp[i] += h;
    qm[i] -= h;
    const Eigen::Matrix4d Tp = fk(qp), Tm = fk(qm);
    const Eigen::Vector3d dp = (Tp.topRightCorner<3, 1>() - Tm.topRightCorner<3, 1>()) / (2 * h);
    const Eigen::Matrix3d W = (Tp.topLeftCorner<3, 3>() - Tm.topLeftCorner<3, 3>()) / (2 * h) * R.transpose();
    const Eigen::Vector3d w(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
    for (int row = 0; row < 3; ++row) {
      INFO("column " << i << ", row " << row);
      CHECK(j["J"][row][i].get<double>() == Approx(dp[row]).margin(1e-8));
      CHECK(j["J"][3 + row][i].get<double>() == Approx(w[row] / 2).margin(1e-8));
    }
  }
}

TEST_CASE("rrr_model names the rule a bad --every breaks, says --params takes a path and calls 1e999 out of range", "[cli]") {
  const std::string base = "simulate --q 0,0,0 --qd 0,0,0 --tau 0,0,0 --duration 0.01 --every ";
  for (const char* every : {"0", "-3", "1.5", "x"}) {
    INFO("--every " << every);
    check_usage_error(base + every, "--every: must be a whole number >= 1");
    CHECK(run_model(base + every).err.size() < 120);  // no 309-digit range
  }
  // A number too large for a double is out of range, not "not a number".
  check_usage_error("dynamics --q 1e999,0,0 --qd 0,0,0 --tau 0,0,0", "'1e999' is out of range");
  check_usage_error("dynamics --q 0,0,0 --qd 0,-1e400,0 --tau 0,0,0", "'-1e400' is out of range");
  check_usage_error("dynamics --q 0,0,0 --qd 0,0,0 --tau 0,0,x", "'x' is not a number");
  CHECK(run_model("dynamics --q 1e-999,0,0 --qd 0,0,0 --tau 0,0,0").exit_code == 0);  // underflow reads as 0
  for (const char* command : {"dynamics", "simulate", "fk", "jacobian"}) {
    const Run help = run_model(std::string(command) + " --help");
    INFO(command << " --help:\n" << help.out);
    CHECK(help.exit_code == 0);
    CHECK(help.out.find("path to a JSON file of RRR parameters") != std::string::npos);
  }
  check_usage_error("fk --robot kuka --q 0,0,0", "unknown robot 'kuka' (known: rrr, puma560, ur5, panda)");
  check_usage_error("fk --q 0,0", "--q expects 3");
  check_usage_error("jacobian --robot puma560 --q 0,0,0,0,0,0 --params x.json", "--params is for the RRR");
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

// --- any arm as data: the shipped UR5 and Panda, a URDF file ------------------

namespace {

// example-robot-data's UR5 (controller/description/src/shipped_robots.cpp:
// base_link -> tool0); without the wheel installed these tests fail.
std::string ur5_urdf_args() {
  const std::string dir = rrr::example_robot_data_dir();
  REQUIRE(!dir.empty());
  return "--urdf " + dir + "/ur_description/urdf/ur5_robot.urdf --base-link base_link --tip-link tool0";
}

json run_json(const std::string& args) {
  const Run r = run_model(args);
  INFO(args << "\nstderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  return json::parse(r.out);
}

Eigen::MatrixXd matrix_of(const json& rows) {
  Eigen::MatrixXd m(rows.size(), rows[0].size());
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = rows[r][c].get<double>();
  return m;
}

}  // namespace

TEST_CASE("rrr_model fk of the UR5 at q = 0 puts tool0 where the URDF's joint origins add up to", "[cli]") {
  // By hand from ur5_robot.urdf at q = 0, in base_link's frame (Ry(pi/2)
  // maps a child's z onto the base x and its x onto -z; Ry(pi) maps z onto -z):
  //   shoulder_pan  xyz (0, 0, 0.089159)                -> (0, 0, 0.089159)
  //   shoulder_lift xyz (0, 0.13585, 0), rpy (0, pi/2, 0) -> (0, 0.13585, 0.089159), R = Ry(pi/2)
  //   elbow         xyz (0, -0.1197, 0.425): z -> +x    -> (0.425, 0.01615, 0.089159)
  //   wrist_1       xyz (0, 0, 0.39225), rpy (0, pi/2, 0) -> (0.81725, 0.01615, 0.089159), R = Ry(pi)
  //   wrist_2       xyz (0, 0.093, 0)                   -> (0.81725, 0.10915, 0.089159)
  //   wrist_3       xyz (0, 0, 0.09465): z -> -z        -> (0.81725, 0.10915, -0.005491)
  //   tool0 (fixed) xyz (0, 0.0823, 0), rpy (-pi/2, 0, 0) -> (0.81725, 0.19145, -0.005491),
  //   R = Ry(pi) Rx(-pi/2) = [-1 0 0; 0 0 1; 0 1 0].
  // The URDF writes pi/2 as 1.57079632679 (4.9e-12 short): measured worst
  // error 4.0e-12 m (tool z) and 9.8e-12 (R); bound 1e-10, 10x margin.
  const double p[3] = {0.81725, 0.19145, -0.005491};
  const double R[3][3] = {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}};
  const double frames[6][3] = {{0, 0, 0.089159},          {0, 0.13585, 0.089159},      {0.425, 0.01615, 0.089159},
                               {0.81725, 0.01615, 0.089159}, {0.81725, 0.10915, 0.089159}, {0.81725, 0.10915, -0.005491}};
  for (const std::string& arm : {std::string("--robot ur5"), ur5_urdf_args()}) {
    INFO(arm);
    const json j = run_json("fk " + arm + " --q 0,0,0,0,0,0");
    for (int row = 0; row < 3; ++row) {
      CHECK(j["T"][row][3].get<double>() == Approx(p[row]).margin(1e-10));
      for (int col = 0; col < 3; ++col) CHECK(j["T"][row][col].get<double>() == Approx(R[row][col]).margin(1e-10));
    }
    REQUIRE(j["frames"].size() == 6);
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k < 3; ++k) CHECK(j["frames"][i][k].get<double>() == Approx(frames[i][k]).margin(1e-10));
  }
}

TEST_CASE("rrr_model dynamics of the UR5: M symmetric, the same by --robot ur5 and by --urdf, tau = M qdd + c + g",
          "[cli]") {
  const std::string state =
      " --q 0.3,-1.1,0.8,-0.4,1.2,0.5 --qd 0.2,-0.5,0.7,-0.3,0.4,-0.6 --tau 1,-20,5,-0.4,0.5,-0.06";
  const json by_name = run_json("dynamics --robot ur5" + state);
  const json by_file = run_json("dynamics " + ur5_urdf_args() + state);
  CHECK(by_name == by_file);  // the same description, read the same way: bit for bit
  const Eigen::MatrixXd M = matrix_of(by_name["M"]);
  REQUIRE(M.rows() == 6);
  REQUIRE(M.cols() == 6);
  CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(Eigen::LLT<Eigen::MatrixXd>(M).info() == Eigen::Success);
  const double tau[6] = {1, -20, 5, -0.4, 0.5, -0.06};
  for (int i = 0; i < 6; ++i) {
    double sum = by_name["c"][i].get<double>() + by_name["g"][i].get<double>();
    for (int k = 0; k < 6; ++k) sum += M(i, k) * by_name["qdd"][k].get<double>();
    CHECK(sum == Approx(tau[i]).margin(1e-9));
  }
  // At rest c = 0, and g is what holds the arm: tau = g gives qdd = 0
  // (g printed to 17 digits: measured qdd = 0 exactly here; bound 1e-9 rad/s^2 for other
  // round-off).
  const std::string q = " --q 0.3,-1.1,0.8,-0.4,1.2,0.5 --qd 0,0,0,0,0,0";
  const json rest = run_json("dynamics --robot ur5" + q + " --tau 0,0,0,0,0,0");
  std::ostringstream g;
  g.precision(17);
  for (int i = 0; i < 6; ++i) {
    CHECK(rest["c"][i].get<double>() == 0.0);
    g << (i ? "," : "") << rest["g"][i].get<double>();
  }
  const json held = run_json("dynamics --robot ur5" + q + " --tau " + g.str());
  for (int i = 0; i < 6; ++i) CHECK(held["qdd"][i].get<double>() == Approx(0.0).margin(1e-9));
}

TEST_CASE("rrr_model jacobian of the UR5 and the Panda matches central differences of their fk", "[cli]") {
  // As for the RRR: h = 1e-6, error about h^2 + 1e-16 / h, so 1e-8.
  const double h = 1e-6;
  for (const auto& [robot, n] : {std::pair<std::string, int>{"ur5", 6}, {"panda", 7}}) {
    const double q0[7] = {0.3, -0.7, 1.1, -1.6, 0.4, 1.2, -0.5};
    auto args = [&](const double* x) {
      std::ostringstream a;
      a.precision(17);
      a << "--robot " << robot << " --q ";
      for (int i = 0; i < n; ++i) a << (i ? "," : "") << x[i];
      return a.str();
    };
    auto fk = [&](const double* x) { return matrix_of(run_json("fk " + args(x))["T"]); };
    const Eigen::MatrixXd J = matrix_of(run_json("jacobian " + args(q0))["J"]);
    REQUIRE(J.rows() == 6);
    REQUIRE(J.cols() == n);
    const Eigen::Matrix3d R = fk(q0).topLeftCorner<3, 3>();
    for (int i = 0; i < n; ++i) {
      double qp[7], qm[7];
      std::copy(q0, q0 + 7, qp);
      std::copy(q0, q0 + 7, qm);
      qp[i] += h;
      qm[i] -= h;
      const Eigen::MatrixXd Tp = fk(qp), Tm = fk(qm);
      const Eigen::Vector3d dp = (Tp.topRightCorner<3, 1>() - Tm.topRightCorner<3, 1>()) / (2 * h);
      const Eigen::Matrix3d W = (Tp.topLeftCorner<3, 3>() - Tm.topLeftCorner<3, 3>()) / (2 * h) * R.transpose();
      const Eigen::Vector3d w(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
      for (int row = 0; row < 3; ++row) {
        INFO(robot << " column " << i << ", row " << row);
        CHECK(J(row, i) == Approx(dp[row]).margin(1e-8));
        CHECK(J(3 + row, i) == Approx(w[row] / 2).margin(1e-8));
      }
    }
  }
}

TEST_CASE("rrr_model simulate of the UR5 and the Panda: free fall keeps T + U, less what the joint damping took",
          "[cli][simulate]") {
  // From rest under gravity alone. ur5_robot.urdf has damping 0: T + U stays
  // constant. panda.urdf gives <dynamics damping="0.003"> (N m s/rad) on each
  // joint: the energy balance is E(0) - E(t) = int sum_i B qd_i^2 dt, the
  // integral by the trapezoid rule over the 1 ms samples.
  for (const auto& [robot, n, B] : {std::tuple<std::string, int, double>{"ur5", 6, 0.0}, {"panda", 7, 0.003}}) {
    INFO(robot);
    const std::string q0 = robot == "ur5" ? "0.3,-1.1,0.8,-0.4,1.2,0.5" : "0,-0.5,0,-2,0,1.5,0.8";
    std::string zeros;
    for (int i = 0; i < n; ++i) zeros += i ? ",0" : "0";
    const json j = run_json("simulate --robot " + robot + " --q " + q0 + " --qd " + zeros + " --tau " + zeros +
                            " --duration 0.5 --every 1");
    REQUIRE(j.size() == 501);
    REQUIRE(j[500]["q"].size() == static_cast<std::size_t>(n));
    CHECK(std::abs(j[500]["q"][1].get<double>() - j[0]["q"][1].get<double>()) > 0.05);  // the shoulder fell
    auto power = [&](const json& s) {
      double p = 0;
      for (int i = 0; i < n; ++i) p += B * s["qd"][i].get<double>() * s["qd"][i].get<double>();
      return p;
    };
    double dissipated = 0, worst = 0;
    for (std::size_t k = 1; k < j.size(); ++k) {
      dissipated += 0.5 * (power(j[k - 1]) + power(j[k])) * 1e-3;
      const double balance = j[k]["energy"].get<double>() + dissipated - j[0]["energy"].get<double>();
      worst = std::max(worst, std::abs(balance));
    }
    if (robot == "panda") CHECK(dissipated > 0.1);  // the damping matters here (J)
    WARN(robot << ": dissipated " << dissipated << " J, worst energy balance " << worst << " J");
    CHECK(worst < 1e-4);  // measured 2.3e-8 J (UR5), 5.1e-6 J (Panda: trapezoid and CVODE error); 20x margin
  }
}

TEST_CASE("rrr_model names a missing URDF, an unknown link and a misused flag, exit 2", "[cli]") {
  const std::string dir = rrr::example_robot_data_dir();
  REQUIRE(!dir.empty());
  const std::string urdf = dir + "/ur_description/urdf/ur5_robot.urdf";
  check_usage_error("fk --urdf /nonexistent/arm.urdf --base-link base_link --tip-link tool0 --q 0,0,0,0,0,0",
                    "/nonexistent/arm.urdf");
  check_usage_error("fk --urdf " + urdf + " --base-link base_link --tip-link no_such_link --q 0,0,0,0,0,0",
                    "\"no_such_link\" is not a link");
  check_usage_error("dynamics --urdf " + urdf + " --base-link nowhere --tip-link tool0 --q 0 --qd 0 --tau 0",
                    "\"nowhere\"");
  check_usage_error("fk --urdf " + urdf + " --tip-link tool0 --q 0,0,0,0,0,0", "--urdf needs --base-link");
  check_usage_error("fk --robot ur5 --tip-link tool0 --q 0,0,0,0,0,0", "--base-link and --tip-link are for --urdf");
  check_usage_error("fk --robot ur5 --urdf " + urdf + " --base-link base_link --tip-link tool0 --q 0,0,0,0,0,0",
                    "give one");
  check_usage_error("fk --robot ur5 --q 0,0,0", "--q expects 6");
  check_usage_error("fk --robot panda --q 0,0,0,0,0,0", "--q expects 7");
  check_usage_error("dynamics --robot ur5 --q 0,0,0,0,0,0 --qd 0,0,0,0,0,0 --tau 0,0,0,0,0,0 --params x.json",
                    "--params is for the RRR");
  check_usage_error("simulate --robot ur5 --q 0,0,0,0,0,0 --qd 0,0,0,0,0,0 --tau 0,0,0,0,0,0 --duration 1 --flexible "
                    "--stiffness 1,1,1,1,1,1",
                    "--flexible needs --motor-inertia");
}

TEST_CASE("rrr_model --dh: a two-link planar table puts the tool at L (cos q1, sin q1)", "[cli]") {
  // Craig's modified DH: row 2's a = 0.5 m along x1 places frame {2} (the
  // tool) at 0.5 (cos q1, sin q1, 0) whatever q2; at q1 = 30 deg:
  // (0.4330127018922193, 0.25, 0), R = Rz(q1 + q2) = Rz(90 deg) at q2 = 60 deg.
  {
    std::ofstream f("planar_dh.json");
    f << R"({"dh": [{"alpha": 0, "a": 0, "d": 0}, {"alpha": 0, "a": 0.5, "d": 0}],
             "links": [{"m": 1, "r": [0.25, 0, 0], "I": [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]]},
                       {"m": 1, "r": [0.1, 0, 0], "I": [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]]}]})";
  }
  const json j = run_json("fk --dh planar_dh.json --q 0.5235987755982988,1.0471975511965976");
  const double T[3][4] = {{0, -1, 0, 0.4330127018922193}, {1, 0, 0, 0.25}, {0, 0, 1, 0}};
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col) CHECK(j["T"][row][col].get<double>() == Approx(T[row][col]).margin(1e-15));
  REQUIRE(j["frames"].size() == 2);
  CHECK(j["frames"][1][0].get<double>() == Approx(0.4330127018922193).margin(1e-15));
  {
    std::ofstream f("bad_dh.json");
    f << R"({"dh": [{"alpha": 0, "a": 0}], "links": [{"m": 1, "r": [0, 0, 0], "I": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]})";
  }
  check_usage_error("fk --dh bad_dh.json --q 0", "--dh bad_dh.json.dh[0].d");
  check_usage_error("fk --dh /nonexistent/arm.json --q 0", "/nonexistent/arm.json");
}

// --- regressor ---------------------------------------------------------------

namespace {

std::string csv(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(17);
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

// tau = M a + V + K + F (RRR) or M a + c + g (a chain) from the dynamics
// command's own output at (q, qd): the inverse dynamics, by a path that does
// not use the regressor.
std::vector<double> tau_from_dynamics(const json& j, const std::vector<double>& a) {
  const bool rrr_arm = j.contains("V");
  std::vector<double> tau(a.size(), 0.0);
  for (std::size_t r = 0; r < a.size(); ++r) {
    for (std::size_t c = 0; c < a.size(); ++c) tau[r] += j["M"][r][c].get<double>() * a[c];
    tau[r] += rrr_arm ? j["V"][r].get<double>() + j["K"][r].get<double>() + j["F"][r].get<double>()
                      : j["c"][r].get<double>() + j["g"][r].get<double>();
  }
  return tau;
}

// Checks the regressor's JSON shape and tau = Y theta, returns tau.
std::vector<double> regressor_tau(const json& j, std::size_t n) {
  REQUIRE(j["Y"].size() == n);
  const std::size_t p = j["theta"].size();
  REQUIRE(p > 0);
  REQUIRE(j["names"].size() == p);
  REQUIRE(j["tau"].size() == n);
  std::vector<double> tau(n);
  for (std::size_t r = 0; r < n; ++r) {
    REQUIRE(j["Y"][r].size() == p);
    double y_theta = 0.0;
    for (std::size_t k = 0; k < p; ++k) y_theta += j["Y"][r][k].get<double>() * j["theta"][k].get<double>();
    tau[r] = j["tau"][r].get<double>();
    CHECK(tau[r] == Approx(y_theta).epsilon(1e-12).margin(1e-12));
  }
  return tau;
}

}  // namespace

TEST_CASE("rrr_model regressor: at v = qd, a = qdd its tau is the dynamics command's torque, and qdd comes back", "[cli]") {
  {
    std::ofstream f("regressor_params.json");  // friction on, so F counts too
    f << R"({ "m2": 1.3, "m3": 0.7, "L2": 0.45, "L3": 0.3, "I1": 0.03, "b1": 0.1, "b2": 0.2, "b3": 0.05 })";
  }
  struct Case {
    std::vector<double> q, qd, a;
  };
  for (const Case& c : {Case{{0.1, 0.2, 0.3}, {1, 2, 3}, {0.5, -0.2, 0.1}},
                        Case{{-0.7, 1.9, 0}, {-2.5, 0.4, 0.7}, {3, 1.5, -0.02}},
                        Case{{2.0, -1.0, 1.0}, {0, 0, 0}, {0, 0, 0}}}) {
    const std::string state = " --params regressor_params.json --q " + csv(c.q) + " --qd " + csv(c.qd);
    const Run reg = run_model("regressor" + state + " --v " + csv(c.qd) + " --a " + csv(c.a));
    INFO(state << "\nstderr: " << reg.err);
    REQUIRE(reg.exit_code == 0);
    const json jr = json::parse(reg.out);
    CHECK(jr["theta"].size() == 8);
    CHECK(jr["names"][0].get<std::string>() == "theta1 = I1 + L2^2 (m2/4 + m3) [kg m^2]");
    const std::vector<double> tau = regressor_tau(jr, 3);
    // The dynamics command's M, V, K, F at this state, combined here.
    const Run dyn = run_model("dynamics" + state + " --tau 0,0,0");
    REQUIRE(dyn.exit_code == 0);
    const std::vector<double> expected = tau_from_dynamics(json::parse(dyn.out), c.a);
    for (int i = 0; i < 3; ++i) CHECK(tau[i] == Approx(expected[i]).epsilon(1e-12).margin(1e-12));
    // Forward dynamics of that torque gives a back.
    const Run back = run_model("dynamics" + state + " --tau " + csv(tau));
    REQUIRE(back.exit_code == 0);
    const json jb = json::parse(back.out);
    for (int i = 0; i < 3; ++i) CHECK(jb["qdd"][i].get<double>() == Approx(c.a[i]).epsilon(1e-10).margin(1e-10));
  }
}

TEST_CASE("rrr_model regressor: the PUMA's chain regressor gives the dynamics command's torque, and bad input exits 2 naming the option", "[cli]") {
  const std::vector<double> q{0.1, -0.5, 0.3, 0.7, -0.2, 1.1}, qd{0.3, -0.2, 0.5, 1.0, -0.4, 0.6},
      a{1, -2, 0.5, 3, -1, 2};
  const std::string state = " --robot puma560 --q " + csv(q) + " --qd " + csv(qd);
  const Run reg = run_model("regressor" + state + " --v " + csv(qd) + " --a " + csv(a));
  INFO("stderr: " << reg.err);
  REQUIRE(reg.exit_code == 0);
  const std::vector<double> tau = regressor_tau(json::parse(reg.out), 6);
  const Run dyn = run_model("dynamics" + state + " --tau 0,0,0,0,0,0");
  REQUIRE(dyn.exit_code == 0);
  const std::vector<double> expected = tau_from_dynamics(json::parse(dyn.out), a);
  for (int i = 0; i < 6; ++i) CHECK(tau[i] == Approx(expected[i]).epsilon(1e-10).margin(1e-10));
  check_usage_error("regressor --q 0,0,0 --qd 0,0,0 --v 0,0 --a 0,0,0", "--v expects 3");
  check_usage_error("regressor --q 0,0,0 --qd 0,0,0 --v 0,0,0 --a 0,0,0,0", "--a expects 3");
  check_usage_error("regressor --q 0,0,0 --qd 0,0,0 --v 0,x,0 --a 0,0,0", "--v");
  check_usage_error("regressor --q 0,0,0 --qd 0,0,0 --a 0,0,0", "--v is required");
  check_usage_error("regressor --robot puma560 --q 0,0,0,0,0,0 --qd 0,0,0,0,0,0 --v 0,0,0 --a 0,0,0,0,0,0",
                    "--v expects 6");
}

namespace {

// The dynamics command's velocity term s(x) = C(q, x) x + B x at qd = x
// (V + F for the RRR, c for a chain), N m.
std::vector<double> velocity_term(const std::string& model, const std::vector<double>& q,
                                  const std::vector<double>& x) {
  const std::string zeros = csv(std::vector<double>(q.size(), 0.0));
  const Run dyn = run_model("dynamics" + model + " --q " + csv(q) + " --qd " + csv(x) + " --tau " + zeros);
  INFO("stderr: " << dyn.err);
  REQUIRE(dyn.exit_code == 0);
  const json j = json::parse(dyn.out);
  std::vector<double> s(q.size());
  for (std::size_t r = 0; r < q.size(); ++r)
    s[r] = j.contains("V") ? j["V"][r].get<double>() + j["F"][r].get<double>() : j["c"][r].get<double>();
  return s;
}

std::vector<double> plus(const std::vector<double>& x, const std::vector<double>& y, double k) {
  std::vector<double> r(x);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] += k * y[i];
  return r;
}

}  // namespace

TEST_CASE("rrr_model regressor: at v != qd its tau is M a + C(q, qd) v + g + B v from the dynamics command (RRR, PUMA)",
          "[cli]") {
  // The Christoffel C: C(q, qd) v = Gamma(q; qd, v), Gamma symmetric and
  // bilinear with c(q, x) = Gamma(q; x, x). Polarization, with the velocity
  // term s(x) = Gamma(x, x) + B x the dynamics command prints:
  //   Gamma(qd, v) + B v = [s(qd + v) - s(qd - v) + s(v) - s(-v)] / 4,
  // so no C matrix and no regressor enter the expected torque.
  {
    std::ofstream f("regressor_v_params.json");  // friction on, so B v counts too
    f << R"({ "m2": 1.3, "m3": 0.7, "L2": 0.45, "L3": 0.3, "I1": 0.03, "b1": 0.1, "b2": 0.2, "b3": 0.05 })";
  }
  struct Case {
    std::string model;
    std::vector<double> q, qd, v, a;
  };
  for (const Case& c :
       {Case{" --params regressor_v_params.json", {0.1, 0.2, 0.3}, {1, 2, 3}, {-0.4, 1.5, 0.8}, {0.5, -0.2, 0.1}},
        Case{" --robot puma560",
             {0.1, -0.5, 0.3, 0.7, -0.2, 1.1},
             {0.3, -0.2, 0.5, 1.0, -0.4, 0.6},
             {-0.7, 0.4, 1.2, -0.3, 0.9, -1.1},
             {1, -2, 0.5, 3, -1, 2}}}) {
    const std::size_t n = c.q.size();
    const std::string state = c.model + " --q " + csv(c.q) + " --qd " + csv(c.qd);
    const Run reg = run_model("regressor" + state + " --v " + csv(c.v) + " --a " + csv(c.a));
    INFO(state << " --v " << csv(c.v) << "\nstderr: " << reg.err);
    REQUIRE(reg.exit_code == 0);
    const std::vector<double> tau = regressor_tau(json::parse(reg.out), n);
    // M a + g (+ the velocity term at qd = 0, which is zero) from the dynamics command.
    const std::vector<double> ma_g = tau_from_dynamics(
        json::parse(run_model("dynamics" + c.model + " --q " + csv(c.q) + " --qd " +
                              csv(std::vector<double>(n, 0.0)) + " --tau " + csv(std::vector<double>(n, 0.0)))
                        .out),
        c.a);
    const std::vector<double> sp = velocity_term(c.model, c.q, plus(c.qd, c.v, 1.0)),
                              sm = velocity_term(c.model, c.q, plus(c.qd, c.v, -1.0)),
                              sv = velocity_term(c.model, c.q, c.v),
                              snv = velocity_term(c.model, c.q, plus(c.v, c.v, -2.0));
    // C v + B v must not be negligible here, or the check would say nothing about it.
    double cv_norm = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double cv_bv = (sp[i] - sm[i] + sv[i] - snv[i]) / 4.0;
      cv_norm += std::abs(cv_bv);
      CHECK(tau[i] == Approx(ma_g[i] + cv_bv).epsilon(1e-10).margin(1e-10));
    }
    CHECK(cv_norm > 0.1);
  }
}
