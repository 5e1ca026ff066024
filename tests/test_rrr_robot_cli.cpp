// rrr_robot, the robot process, from its command line: what it refuses and
// what a run with no controller does (memq://, in-process: nothing leaves
// the process). Cross-process runs are in the netns tests.
#include <catch2/catch.hpp>

#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

using rrr::test::Run;

namespace {
Run run_robot(const std::string& args) { return rrr::test::run_command(RRR_ROBOT_EXE, args); }
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST_CASE("rrr_robot without a URL refuses to start rather than use the default multicast group", "[cli]") {
  const Run r = run_robot("--duration 0.1 --quiet");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--lcm-url: required") != std::string::npos);
}

TEST_CASE("rrr_robot names an unknown flag and each bad servo setting", "[cli]") {
  Run r = run_robot("--lcm-url memq:// --no-such-flag");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--no-such-flag") != std::string::npos);
  write("bad_servo.json", R"({"servo": {"brake": "coast"}})");
  r = run_robot("--lcm-url memq:// --config bad_servo.json");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("servo.brake") != std::string::npos);
  write("short_timeout.json", R"({"servo": {"command_timeout_ms": 0.5}})");  // under the 1 ms period
  r = run_robot("--lcm-url memq:// --config short_timeout.json");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("servo.command_timeout_ms") != std::string::npos);
  write("typo.json", R"({"servo": {"comand_timeout_ms": 3}})");
  r = run_robot("--lcm-url memq:// --config typo.json");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("servo.comand_timeout_ms") != std::string::npos);
  write("offline.json", R"({"loop": {"offline": true}})");
  r = run_robot("--lcm-url memq:// --config offline.json");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("loop.offline") != std::string::npos);
}

TEST_CASE("rrr_robot with no controller keeps its clock, braking, and writes its summary", "[cli]") {
  write("robot_quiet.json", R"({"loop": {"realtime": {"fifo_priority": 0, "lock_memory": false}}})");
  const Run r = run_robot("--lcm-url memq:// --config robot_quiet.json --duration 0.3 --quiet --summary robot_summary.json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json s = nlohmann::json::parse(rrr::test::slurp("robot_summary.json"));
  CHECK(s["ticks"] == 300);
  CHECK(s["stop_reason"] == "completed");
  CHECK(s["final_mode"] == "braking");
  CHECK(s["final_reason"] == "start-up: waiting for a reset");
  CHECK(s["commands"]["accepted"] == 0);
  CHECK(s["watchdog"]["timeouts"] == 0);  // never in OK: nothing to time out
  CHECK(s["first_braking_tick"] == -1);
  // Held by the damped hold g(q) - D qd from rest: it stays at rest.
  for (int i = 0; i < 3; ++i) CHECK(std::abs(s["final_qd_rad_s"][i].get<double>()) < 1e-9);
  CHECK(nlohmann::json::parse(r.out) == s);  // the same summary on stdout
}
