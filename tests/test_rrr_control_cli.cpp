// The rrr_control executable: default run, bad configurations (exit 2, key
// named), SIGTERM mid-run (summary, exit 0), and the golden trajectory.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "read_csv.hpp"
#include "run_command.hpp"

using nlohmann::json;
using namespace rrr;

namespace {

using test::Run;
using test::slurp;

Run run_control(const std::string& args) { return test::run_command(RRR_CONTROL_EXE, args); }

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

using rrr::test::read_csv;

// Starts a 30 s real-time run in the background (stdout and stderr to
// NAME.out / NAME.err, summary to NAME_summary.json); returns its pid.
pid_t start_long_run(const std::string& name) {
  std::remove((name + "_summary.json").c_str());
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen((name + ".out").c_str(), "w", stdout);
    std::freopen((name + ".err").c_str(), "w", stderr);
    const std::string summary = name + "_summary.json";
    execl(RRR_CONTROL_EXE, RRR_CONTROL_EXE, "--duration", "30", "--summary", summary.c_str(), "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Whether rrr_control, as process `pid`, catches `sig` now (main has installed
// its handler): bit sig - 1 of SigCgt in /proc/PID/status, read from outside.
// Only once `pid` runs rrr_control: the forked child before its exec is a
// copy of this test, Catch's own SIGINT handler included.
bool catches(pid_t pid, int sig) {
  char exe[4096];
  const ssize_t n = readlink(("/proc/" + std::to_string(pid) + "/exe").c_str(), exe, sizeof exe - 1);
  char want[4096];
  if (n <= 0 || !realpath(RRR_CONTROL_EXE, want) || std::string(exe, static_cast<std::size_t>(n)) != want) return false;
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1;
  }
  return false;
}

// Waits (up to 20 s: a sanitized build starts slowly) until `pid` catches `sig`.
bool wait_until_catches(pid_t pid, int sig) {
  for (int i = 0; i < 20000; ++i) {
    if (catches(pid, sig)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// Waits for it; its exit code, or -1 if it did not exit normally.
int wait_exit_code(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

}  // namespace

TEST_CASE("the default configuration in offline mode exits 0 with a sane summary", "[cli][loop]") {
  const Run r = run_control("--offline --quiet --summary default_summary.json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("rrr_control summary") != std::string::npos);
  const json s = json::parse(slurp("default_summary.json"));
  CHECK(s["stop_reason"] == "completed");
  CHECK(s["ticks"] == 10000);
  CHECK(s["overruns"] == 0);
  CHECK(s["real_time_factor"].get<double>() > 1.0);
  CHECK(s["tracking_error_rad"]["final"][0].get<double>() == Approx(0).margin(1e-6));
  for (int i = 0; i < 3; ++i) {
    CHECK(s["peak_torque_nm"][i].get<double>() <= s["torque_limit_nm"][i].get<double>());
    CHECK(s["tracking_error_rad"]["max"][i].get<double>() < 1e-3);
  }
  CHECK(s["compute_us"]["p50"].get<double>() > 0);
  CHECK(s["integrator_cost"]["rhs_evals_per_tick"].get<double>() >= 1);
}

TEST_CASE("each class of bad configuration exits 2 naming the key", "[cli][config]") {
  const struct {
    const char* json;
    const char* key;
  } cases[] = {
      {R"({"loop": {"rate_hz": 0}})", "loop.rate_hz: must be in"},
      {R"({"loop": {"rate": 1000}})", "loop.rate: unknown key"},
      // A key given twice: JSON would keep the last silently; the error names its path.
      {R"({"controller": {"kp": [1, 2, 3], "kd": [1, 1, 1], "kp": [4, 5, 6]}})",
       "\"controller.kp\" is given twice (JSON would keep only the last; remove one)"},
      {R"({"trajectory": [{"q": [0.1, 0.2, 0.3], "duration": 1}, {"q": [0, 0, 0], "duration": 1, "duration": 2}]})",
       "\"trajectory[1].duration\" is given twice"},
      {R"({"loop": {"duration_s": 1}, "loop": {"duration_s": 2}})", "\"loop\" is given twice"},
      {R"({"loop": {"offline": "yes"}})", "loop.offline: must be true or false"},
      {R"({"loop": {"duration_s": -1}})", "loop.duration_s"},
      {R"({"plant": {"parameters": {"m2": -1}}})", "plant.parameters.m2 must be finite and > 0"},
      {R"({"plant": {"initial_q": [0, 0]}})", "plant.initial_q: must be an array of 3 numbers"},
      {R"({"integrator": {"method": "euler"}})", "integrator.method"},
      {R"({"integrator": {"rtol": 0}})", "integrator.rtol"},
      {R"({"controller": {"type": "lqr"}})", "controller.type"},
      {R"({"controller": {"natural_frequency": [1, 1]}})", "controller.natural_frequency"},
      {R"({"controller": {"model": {"I2": 0}}})", "controller.model.I2"},
      {R"({"controller": {"type": "sliding_mode", "phi": [0.03, 0.05, 0.04]}})",
       "controller.k: sliding_mode needs the robust gain per joint, N m"},
      {R"({"controller": {"type": "sliding_mode", "k": [1.5, 0.5, 0.1]}})",
       "controller.phi: sliding_mode needs the boundary layer's width per joint, rad/s"},
      {R"({"controller": {"type": "sliding_mode", "k": [1.5, 0.5, 0.1], "phi": [0.03, 0.05, 0.04], "kp": [1, 1, 1]}})",
       "controller.kp: not a key of sliding_mode (its gains are lambda, k, phi)"},
      {R"({"controller": {"type": "adaptive", "gamma_relative": 100}})",
       "controller.damping: adaptive needs K_D per joint, N m s/rad"},
      {R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1]}})",
       "controller.gamma: adaptive needs the adaptation gain Gamma"},
      {R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1], "gamma": [1, 2, 3]}})",
       "controller.gamma: 3 entries for the controller model's 8 parameters"},
      {R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1], "gamma": 1, "gamma_relative": 1}})",
       "controller: give gamma or gamma_relative, not both"},
      {R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1], "gamma": 1, "k": [1, 1, 1]}})",
       "controller.k: not a key of adaptive (its gains are lambda, damping, gamma)"},
      {R"({"controller": {"type": "adaptive", "damping": [2.6, 0, 0.1], "gamma": 1}})",
       "controller.damping[1]: must be in (0"},
      {R"({"controller": {"friction_compensation": {"viscous": [0.1, 0.1, 0.1]}}})",
       "controller.friction_compensation.coulomb_positive: required for robot \"rrr\""},
      {R"({"controller": {"friction_compensation": {"coulomb_positive": [1, 1, 1], "velocity": "true"}}})",
       "controller.friction_compensation.velocity: must be \"desired\" or \"measured\""},
      {R"({"controller": {"friction_compensation": {"coulomb_positive": [1, 1, 1], "scale": 0}}})",
       "controller.friction_compensation.scale: must be in (0"},
      {R"({"controller": {"friction_compensation": {"coulomb_positive": [1, -1, 1]}}})",
       "controller.friction_compensation.coulomb_positive[1]: must be in [0"},
      {R"({"controller": {"friction_compensation": {"coulomb_positive": [1, 1, 1], "coulomb": 1}}})",
       "controller.friction_compensation.coulomb: unknown key"},
      {R"({"plant": {"flexible": {"stiffness": [1e3, 1e3, 1e3]}},
           "controller": {"friction_compensation": {"coulomb_positive": [1, 1, 1]}}})",
       "controller.friction_compensation: for rigid joints only"},
      {R"({"controller": {"observer": {}}})", "controller.observer.gain: required (K_O, 1/s per joint)"},
      {R"({"controller": {"observer": {"gain": [100, 2000, 100]}}})",
       "controller.observer.gain[1]: must be in (0, loop.rate_hz = 1000"},
      {R"({"controller": {"disturbance_feedforward": true}})",
       "controller.disturbance_feedforward: needs controller.observer"},
      {R"({"controller": {"observer": {"gain": [100, 100, 100], "k": 1}}})", "controller.observer.k: unknown key"},
      {R"({"controller": {"type": "adaptive", "damping": [2.6, 0.6, 0.1], "gamma": 1,
                          "observer": {"gain": [100, 100, 100]}, "disturbance_feedforward": true}})",
       "controller.disturbance_feedforward: not with the adaptive law"},
      {R"({"limits": {"torque": [1, "a", 1]}})", "limits.torque[1]: must be a number"},
      {R"({"limits": {"q_min": [0, 0, 0], "q_max": [0, 1, 1]}})", "limits.q_min[0] < q_max[0]"},
      {R"({"trajectory": [{"q": [0, 0, 0], "duration": 0}]})", "trajectory[0].duration: must be in (0"},
      {R"({"trajectory": [{"q": [0, 0, 0]}]})", "trajectory[0].duration: required"},
      {R"({"trajectory": [{"tip": [2, 0], "duration": 1}]})", "trajectory[0].tip: tip goal"},
      {R"({"trajectory": [{"q": [9, 0, 0], "duration": 1}]})", "trajectory[0]: joint 1 goal"},
      {R"({"output": {"trace_every": 0}})", "output.trace_every"},
      {R"({"arm": {"kind": "wire"}})", "arm.kind: must be \"simulated\" or \"lcm\" (got \"wire\")"},
      {R"({"arm": {"state_timeout_ms": 0}})", "arm.state_timeout_ms: must be in (0"},
      {R"({"arm": {"kind": "lcm"}})", "arm.kind: \"lcm\" runs on the robot's clock, in real time: not with loop.offline"},
      {R"({"loop": {)", "not valid JSON"},
  };
  for (const auto& c : cases) {
    write("bad_config.json", c.json);
    const Run r = run_control("--config bad_config.json --offline --quiet");
    INFO(c.json << "\nstderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.key) != std::string::npos);
    CHECK(r.out.empty());
  }
}

TEST_CASE("bad flags exit 2 with a usage error", "[cli][config]") {
  for (const char* args : {"--speed 3", "--rate abc", "--duration", "--rate 0", "--config /nonexistent.json", "--arm wire"}) {
    const Run r = run_control(args);
    INFO(args << "\nstderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_FALSE(r.err.empty());
  }
}

TEST_CASE("rrr_control --arm lcm refuses what a remote arm cannot do, and a robot that never answers, naming why", "[cli][config]") {
  // memq:// is in-process: there is no robot on it, and nothing leaves the process.
  write("arm_quick.json", R"({"arm": {"connect_timeout_ms": 200}})");
  Run r = run_control("--arm lcm --lcm-url memq:// --config arm_quick.json --duration 1 --quiet");
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("no robot_state_t on RRR_ROBOT_STATE at 'memq://' within arm.connect_timeout_ms = 200 ms") !=
        std::string::npos);
  write("arm_delay.json", R"({"arm": {"kind": "lcm"}, "controller": {"torque_delay_ticks": 1}})");
  r = run_control("--lcm-url memq:// --config arm_delay.json --duration 1 --quiet");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("controller.torque_delay_ticks: must be 0 with arm.kind \"lcm\" (the wire is the delay)") !=
        std::string::npos);
  write("arm_flexible.json", R"({"arm": {"kind": "lcm"}, "plant": {"flexible": {"stiffness": [1e3, 1e3, 1e3]}}})");
  r = run_control("--lcm-url memq:// --config arm_flexible.json --duration 1 --quiet");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("plant.flexible: not with arm.kind \"lcm\"") != std::string::npos);
}

TEST_CASE("SIGTERM mid-run: a safe stop, the summary written, exit 0, and the time from signal to exit", "[cli][loop]") {
  const pid_t pid = start_long_run("sigterm");
  REQUIRE(pid > 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto t_signal = std::chrono::steady_clock::now();
  REQUIRE(kill(pid, SIGTERM) == 0);
  kill(pid, SIGTERM);  // a second signal while stopping must not corrupt the output
  CHECK(wait_exit_code(pid) == 0);
  const double exit_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_signal).count();
  // The loop stops at its next tick (1 ms); the rest is joining the threads
  // and writing the summary. Measured here: 3-10 ms. Bound: 250 ms, for a
  // loaded machine; a loop that ran on to its 30 s end would take seconds.
  WARN("SIGTERM to exit: " << exit_ms << " ms");
  CHECK(exit_ms < 250.0);
  const json s = json::parse(slurp("sigterm_summary.json"));
  CHECK(s["stop_reason"] == "signal");
  CHECK(s["safe_stop"] == true);
  CHECK(s["ticks"].get<long>() > 100);
  CHECK(s["ticks"].get<long>() < 30000);
  CHECK(s["final_torque_nm"] == json::array({0.0, 0.0, 0.0}));
  CHECK(slurp("sigterm.err").find("zero torque commanded at tick") != std::string::npos);
}

TEST_CASE("a real-time setting that is refused is warned about when it happens, and the summary says what was granted",
          "[cli][loop]") {
  write("no_cpu.json", R"({"loop": {"duration_s": 1.5, "realtime": {"cpu": 1023}}})");
  const Run r = run_control("--config no_cpu.json --summary granted.json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto warning = r.err.find("warning: could not pin the loop thread to CPU 1023");
  const auto progress = r.err.find("rrr_control: t = ");
  REQUIRE(warning != std::string::npos);
  REQUIRE(progress != std::string::npos);
  CHECK(warning < progress);  // at start-up, not at the end of the run
  const json s = json::parse(slurp("granted.json"));
  CHECK(s["realtime_granted"]["cpu_pinned"] == false);
  CHECK(s["realtime_granted"]["sched_fifo"] == true);  // asked for by default (root here)
  CHECK(s["realtime_granted"]["fifo_priority"] == 50);
  CHECK(s["realtime_granted"]["memory_locked"] == true);
}

TEST_CASE("a trace that cannot be written is an error, and the run's result is still printed", "[cli][loop]") {
  const Run r = run_control("--offline --quiet --duration 2 --summary s.json --trace /dev/full");
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("rrr_control summary") != std::string::npos);
  CHECK(r.err.find("writing trace /dev/full failed") != std::string::npos);
  const json s = json::parse(slurp("s.json"));
  CHECK(s["trace"]["write_errors"].get<long>() > 0);
  CHECK(s["trace"]["rows"] == 2000);
}

TEST_CASE("an unwritable summary path is a clear error and the result is still printed", "[cli][loop]") {
  const Run r = run_control("--offline --quiet --duration 0.5 --summary /nonexistent/dir/summary.json");
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("rrr_control summary") != std::string::npos);
  CHECK(r.err.find("cannot write summary /nonexistent/dir/summary.json") != std::string::npos);
}

TEST_CASE("the golden scenario reproduces its stored reference trajectory", "[cli][golden]") {
  // Tolerance: 1e-9 rad, 1e-9 rad/s, 1e-7 N m; the integrator runs at rtol 1e-10,
  // so this absorbs libm and compiler differences, and nothing else.
  const Run r = run_control(std::string("--config ") + RRR_SCENARIO_DIR + "/golden_scenario.json --trace golden_run.csv");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto actual = read_csv("golden_run.csv");
  const auto expected = read_csv(std::string(RRR_GOLDEN_DIR) + "/golden_trajectory.csv");
  REQUIRE(expected.size() == 301);  // every 10th tick of 3000, and the last (2999)
  REQUIRE(actual.size() == expected.size());
  double worst_q = 0, worst_tau = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    REQUIRE(actual[k].size() == expected[k].size());
    CHECK(actual[k][1] == expected[k][1]);  // tick
    for (int c = 2; c < 8; ++c) worst_q = std::max(worst_q, std::abs(actual[k][c] - expected[k][c]));
    for (int c = 8; c < 11; ++c) worst_tau = std::max(worst_tau, std::abs(actual[k][c] - expected[k][c]));
  }
  INFO("worst state difference " << worst_q << ", worst torque difference " << worst_tau);
  CHECK(worst_q < 1e-9);
  CHECK(worst_tau < 1e-7);
}

TEST_CASE("a number too large for a double is a configuration error, not a crash", "[cli][config]") {
  // Found by fuzz_config: nlohmann::json throws out_of_range, not parse_error, for 1e999.
  write("huge_number.json", R"({"loop": {"rate_hz": 1e999}})");
  const Run r = run_control("--config huge_number.json --offline --quiet");
  CHECK(r.exit_code == 2);
  INFO(r.err);
  CHECK(r.err.find("huge_number.json: a number is out of range (not finite as a double") != std::string::npos);
  CHECK(r.err.find("1e999") != std::string::npos);
  CHECK(r.err.find("not valid JSON") == std::string::npos);  // it is valid JSON
}

TEST_CASE("every key of the shipped configurations is type-checked and named (table from the file)", "[cli][config]") {
  // Walk a shipped configuration (RRR default, PUMA 560, UR5, Panda, the adaptive PUMA); for each leaf,
  // substitute a value of the wrong type, and for each number a value out of
  // any range (1e300 or -1e300), and expect exit 2 with the key path in the message.
  const std::string dir = std::filesystem::path(RRR_DEFAULT_CONFIG_PATH).parent_path().string();
  const std::string path = GENERATE_COPY(std::string(RRR_DEFAULT_CONFIG_PATH), std::string(RRR_PUMA_CONFIG_PATH),
                                         dir + "/ur5.json", dir + "/panda.json", dir + "/puma560_adaptive_payload.json");
  INFO("configuration " << path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const json config = json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  const json flat = config.flatten();  // "/loop/rate_hz" -> 1000, ...
  int checked = 0;
  for (const auto& [pointer, value] : flat.items()) {
    // "/trajectory/1/tip/0" -> "trajectory[1].tip[0]"
    std::string key;
    std::stringstream ss(pointer.substr(1));
    std::string part;
    while (std::getline(ss, part, '/')) {
      if (!part.empty() && std::isdigit(static_cast<unsigned char>(part[0]))) key += "[" + part + "]";
      else key += (key.empty() ? "" : ".") + part;
    }
    std::vector<json> bad = {value.is_string() ? json(5) : json("not the right type")};
    if (value.is_number()) bad.push_back(value.get<double>() >= 0 ? -1e300 : 1e300);
    for (const json& b : bad) {
      json broken = flat;
      broken[pointer] = b;
      if (value.is_string() && pointer.find("url") != std::string::npos) continue;  // "" is a valid URL setting
      write("every_key.json", broken.unflatten().dump());
      const Run r = run_control("--config every_key.json --offline --quiet --summary ''");
      INFO(pointer << " = " << b.dump() << "\nstderr: " << r.err);
      CHECK(r.exit_code == 2);
      // The message names the key (a waypoint's vector may be named by its element or as a whole).
      const std::string whole = key.substr(0, key.find_last_of('[') == std::string::npos ? key.size() : key.rfind('['));
      CHECK((r.err.find(key) != std::string::npos || r.err.find(whole) != std::string::npos));
      ++checked;
    }
  }
  CHECK(checked > 60);
}

TEST_CASE("SIGINT during start-up still gives a safe stop, a summary and exit 0", "[cli][loop]") {
  // Start-up is held at a known point: the configuration is a named pipe, so
  // rrr_control blocks reading it until the signal has been delivered. The
  // handlers must already be installed then (main's first line).
  REQUIRE(mkfifo("held_config.json", 0600) == 0);
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("held.out", "w", stdout);
    std::freopen("held.err", "w", stderr);
    execl(RRR_CONTROL_EXE, RRR_CONTROL_EXE, "--config", "held_config.json", "--summary", "held_summary.json", "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  REQUIRE(pid > 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // blocked in open() of the pipe by now
  REQUIRE(kill(pid, SIGINT) == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  // Non-blocking: if rrr_control died of the signal there is no reader, and
  // the open fails (ENXIO) instead of waiting for ever.
  const int fd = open("held_config.json", O_WRONLY | O_NONBLOCK);
  CHECK(fd >= 0);
  if (fd >= 0) {
    const std::string text = R"({"loop": {"duration_s": 30}})";
    CHECK(::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()));
    ::close(fd);
  }
  CHECK(wait_exit_code(pid) == 0);
  INFO(slurp("held.err"));
  const json s = json::parse(slurp("held_summary.json"));
  CHECK(s["stop_reason"] == "signal");
  CHECK(s["ticks"] == 0);
  CHECK(s["safe_stop"] == true);
  // And a signal early in the start-up, as soon as main has installed its
  // handlers. A fixed delay (it was 60 ms after exec) is a race: a sanitized
  // build under load may not have reached main by then, and a SIGINT there
  // kills it (the default disposition), which no code of ours can prevent.
  const pid_t pid2 = start_long_run("sigint");
  REQUIRE(pid2 > 0);
  REQUIRE(wait_until_catches(pid2, SIGINT));
  REQUIRE(kill(pid2, SIGINT) == 0);
  CHECK(wait_exit_code(pid2) == 0);
  CHECK(json::parse(slurp("sigint_summary.json"))["stop_reason"] == "signal");
}

TEST_CASE("a full disk for the summary is a clear error and the result is still printed", "[cli][loop]") {
  const Run r = run_control("--offline --quiet --duration 0.2 --summary /dev/full");
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("rrr_control summary") != std::string::npos);
  CHECK(r.err.find("cannot write summary /dev/full") != std::string::npos);
}

TEST_CASE("a payload set under plant.* is not in the controller's model: the summary names it and tracking suffers",
          "[cli][config]") {
  // The RRR: 1 kg more on link 3 (m3 0.5 -> 1.5 kg) under plant.parameters.
  // The controller keeps the nominal m3 = 0.5 kg, so at rest after the move
  // (t = 2..3 s) computed torque leaves the offset that balances the weight it
  // does not know: tau = M^(q) Kp e + g^(q) = g(q), i.e.
  //   e = Kp^-1 M^(q)^-1 (g(q) - g^(q)),  g - g^ = dm3 g (L2 cos q1, L3/2 cos q2, 0),
  // with M^ the seed's mass matrix at the nominal parameters (rrr_dynamics.hpp).
  const std::string move = R"("trajectory": [{"q": [0.8, 0.2, 1.5], "duration": 2.0}], "loop": {"duration_s": 3.0})";
  const std::string gains = R"("kp": [400, 400, 400], "kd": [40, 40, 40])";
  write("payload_nominal.json", R"({"controller": {)" + gains + "}, " + move + "}");
  write("payload_unknown.json", R"({"plant": {"parameters": {"m3": 1.5}}, "controller": {)" + gains + "}, " + move + "}");
  write("payload_known.json", R"({"plant": {"parameters": {"m3": 1.5}}, "controller": {"model": {"m3": 1.5}, )" + gains +
                                  "}, " + move + "}");
  auto run = [](const std::string& name) {
    const Run r = run_control("--config " + name + ".json --offline --quiet --summary " + name + "_summary.json");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return std::make_pair(r.out, json::parse(slurp(name + "_summary.json")));
  };
  const auto [nominal_out, nominal] = run("payload_nominal");
  const auto [unknown_out, unknown] = run("payload_unknown");
  const auto [known_out, known] = run("payload_known");
  // The summary prints both models and names the one parameter that differs.
  CHECK(unknown["plant_parameters"]["m3"] == 1.5);
  CHECK(unknown["controller_model"]["m3"] == 0.5);
  CHECK(unknown["model_differences"] == json::parse(R"([{"name": "m3", "plant": 1.5, "controller": 0.5}])"));
  CHECK(unknown_out.find("model differences  m3 (plant 1.5, controller 0.5)") != std::string::npos);
  CHECK(known["model_differences"].empty());
  CHECK(nominal["model_differences"].empty());
  CHECK(known_out.find("model differences  none") != std::string::npos);
  // The offset the unknown weight leaves, in closed form at the final q.
  const double m2 = 0.8, m3 = 0.5, L2 = 0.4, L3 = 0.35, I1 = 0.02, I2 = 0.015, g = 9.81, dm3 = 1.0, kp = 400.0;
  const double q1 = unknown["final_state"]["q"][0], q2 = unknown["final_state"]["q"][1];
  const double a = I1 + 0.25 * L2 * L2 * m2 + L2 * L2 * m3, b = 0.5 * L2 * L3 * m3 * std::cos(q1 - q2),
               d = I2 + 0.25 * L3 * L3 * m3;
  const double dg1 = dm3 * g * L2 * std::cos(q1), dg2 = dm3 * g * 0.5 * L3 * std::cos(q2);
  const double det = a * d - b * b;
  const double e1 = (d * dg1 - b * dg2) / det / kp, e2 = (a * dg2 - b * dg1) / det / kp;
  const double f1 = unknown["tracking_error_rad"]["final"][0], f2 = unknown["tracking_error_rad"]["final"][1];
  INFO("final error " << f1 << ", " << f2 << " rad; closed form " << e1 << ", " << e2 << " rad");
  // Measured agreement 3e-7 rad (of 0.03 and 0.11 rad); margin 1e-6 rad.
  CHECK(f1 == Approx(e1).margin(1e-6));
  CHECK(f2 == Approx(e2).margin(1e-6));
  // Known to the controller, the payload costs next to nothing: what is left
  // is the sampled loop's own error. Measured max 2.6e-5 and 3.4e-5 rad on
  // joints 1 and 2 (nominal arm: 1.9e-5, 1.5e-5; unknown payload: 0.03, 0.11
  // rad); bound 1e-4 rad, 3x the figure and 300x below the unknown case.
  for (int i = 0; i < 2; ++i) {
    INFO("joint " << i + 1);
    CHECK(known["tracking_error_rad"]["max"][i].get<double>() < 1e-4);
    CHECK(nominal["tracking_error_rad"]["max"][i].get<double>() < 1e-4);
    CHECK(unknown["tracking_error_rad"]["max"][i].get<double>() > 0.02);
  }
  // The PUMA: the payload under plant.puma560 stays out of the controller too.
  write("puma_payload.json", R"({"robot": "puma560", "plant": {"puma560": {"payload_kg": 2.0}},
      "trajectory": [{"q": [0.5, -0.6, 0.4, 0.6, 0.5, -0.5], "duration": 1.0}], "loop": {"duration_s": 1.5}})");
  const Run p = run_control("--config puma_payload.json --offline --quiet --summary puma_payload_summary.json");
  INFO(p.err);
  REQUIRE(p.exit_code == 0);
  const json ps = json::parse(slurp("puma_payload_summary.json"));
  CHECK(ps["controller_model"]["payload_kg"] == 0.0);
  CHECK(ps["model_differences"] == json::parse(R"([{"name": "payload_kg", "plant": 2.0, "controller": 0.0}])"));
  CHECK(p.out.find("model differences  payload_kg (plant 2.0, controller 0.0)") != std::string::npos);
}

TEST_CASE("the trace always ends with the run's last sample, and carries the true state when the sensors are not ideal",
          "[cli][loop]") {
  // A fault: joint 1 driven past qd_max = 2 rad/s; every 7th tick traced.
  write("trace_fault.json", R"({"trajectory": [{"q": [3.0, 0, 0], "duration": 0.5}], "loop": {"duration_s": 1.0},
      "limits": {"qd_max": [2, 15, 30]}, "sensing": {"counts_per_rev": 1024},
      "output": {"trace_every": 7, "progress": false}})");
  const Run r = run_control("--config trace_fault.json --offline --summary trace_fault_summary.json --trace trace_fault.csv");
  INFO(r.err);
  REQUIRE(r.exit_code == 1);
  const json s = json::parse(slurp("trace_fault_summary.json"));
  const long ticks = s["ticks"];
  const auto rows = read_csv("trace_fault.csv");
  REQUIRE(rows.size() >= 2);
  CHECK(ticks % 7 != 0);  // else this would not test the point
  CHECK(rows.back()[1] == ticks);   // the safe-stop row, at tick k = ticks
  CHECK(rows.back().back() == 1);   // safe_stop
  CHECK(rows[rows.size() - 2][1] == (ticks - 1) / 7 * 7);
  CHECK(s["trace"]["rows"] == static_cast<long>(rows.size()));
  // Encoders: q, qd are measured; q_true, qd_true follow. One count is
  // 2 pi / 1024 rad on the motor (gear ratio 1): |q - q_true| below it.
  std::ifstream in("trace_fault.csv");
  std::string header;
  std::getline(in, header);
  CHECK(header.find(",q1_des_rad,q2_des_rad,q3_des_rad,q1_true_rad,q2_true_rad,q3_true_rad,qd1_true_rad_s,") !=
        std::string::npos);
  double worst = 0;
  bool differs = false;
  for (const auto& row : rows) {
    REQUIRE(row.size() == 2 + 6 * 3 + 1);
    worst = std::max(worst, std::abs(row[2] - row[14]));
    differs = differs || row[2] != row[14];
  }
  CHECK(differs);
  CHECK(worst <= 2 * M_PI / 1024);
  // A completed run with trace_every 7: its last tick too, and no true-state columns on ideal sensors.
  write("trace_done.json", R"({"loop": {"duration_s": 0.1}, "output": {"trace_every": 7}})");
  const Run c = run_control("--config trace_done.json --offline --quiet --trace trace_done.csv");
  REQUIRE(c.exit_code == 0);
  const auto done = read_csv("trace_done.csv");
  REQUIRE_FALSE(done.empty());
  CHECK(done.back()[1] == 99);  // not a multiple of 7
  CHECK(done.size() == 100 / 7 + 1 + 1);  // ticks 0, 7, .., 98, and 99
  CHECK(done.back().size() == 2 + 4 * 3 + 1);
}

TEST_CASE("rough edges: a directory as --config, --help names both arms, no summary file unless asked, a typo named",
          "[cli][config]") {
  // A directory is said to be one (it read "unexpected end of input").
  std::filesystem::create_directory("a_directory");
  const Run dir = run_control("--config a_directory --offline --quiet");
  CHECK(dir.exit_code == 2);
  CHECK(dir.err.find("a_directory: is a directory, not a configuration file") != std::string::npos);
  // --help: every robot, not "the RRR arm".
  const Run help = run_control("--help");
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("the RRR arm") == std::string::npos);
  CHECK(help.out.find("PUMA 560") != std::string::npos);
  // Without --summary or output.summary_json: the summary on stdout, no file.
  std::filesystem::create_directory("clean_cwd");
  // (A subshell, so that run_command's output files stay out of clean_cwd.)
  const Run run = test::run_command("(cd clean_cwd && " + std::string(RRR_CONTROL_EXE), "--offline --quiet --duration 0.1)");
  CHECK(run.exit_code == 0);
  CHECK(run.out.find("rrr_control summary") != std::string::npos);
  CHECK(run.out.find("summary written to") == std::string::npos);
  CHECK(std::filesystem::is_empty("clean_cwd"));
  // The default demo has a trajectory; a configuration without one says the arm only holds.
  CHECK(run.out.find("only holds") == std::string::npos);
  write("hold_only.json", R"({"loop": {"duration_s": 0.1}})");
  const Run hold = run_control("--config hold_only.json --offline --quiet");
  CHECK(hold.out.find("note               no trajectory: the arm only holds its initial pose") != std::string::npos);
  // A typo'd key names its full path.
  write("typo.json", R"({"plant": {"parameters": {"mm2": 1}}})");
  const Run typo = run_control("--config typo.json --offline --quiet");
  CHECK(typo.exit_code == 2);
  CHECK(typo.err.find("plant.parameters.mm2: unknown key") != std::string::npos);
}

TEST_CASE("every shipped configuration runs offline to completion, without a fault, within its limits", "[cli][loop]") {
  // Every *.json in controller/rrr_control/config/ (the folder of default.json),
  // so a configuration added there is covered without editing this test.
  // Each writes out its limits (a reader can check them); the trace is checked
  // against those, not against what the loop itself enforces.
  const std::filesystem::path dir = std::filesystem::path(RRR_DEFAULT_CONFIG_PATH).parent_path();
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  // default, panda, puma560, ur5 at least (a file lost would go unnoticed otherwise).
  REQUIRE(files.size() >= 4);
  for (const auto& path : files) {
    const std::string name = path.stem().string();
    INFO("configuration " << path.string());
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const json config = json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
    if (config.contains("planner") && config["planner"].value("enabled", false)) {
      // The planner's demos (rrr_planner, puma560_planner) need CasADi's
      // solvers, which AddressSanitizer cannot run (this test is under it);
      // test_planner_thread checks them the same way, and against their spheres.
      continue;
    }
    REQUIRE(config.contains("limits"));
    const json& lim = config["limits"];
    REQUIRE(config.contains("trajectory"));  // a shipped demo moves the arm
    const Run r = run_control("--config " + path.string() + " --offline --quiet --summary shipped_" + name +
                              ".json --trace shipped_" + name + ".csv");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const json s = json::parse(slurp("shipped_" + name + ".json"));
    CHECK(s["stop_reason"] == "completed");
    CHECK(s["fault"] == "");
    CHECK(s["ticks"] == s["ticks_planned"]);
    CHECK(s["saturation"]["joint_ticks"] == 0);
    const int n = s["joints"].get<int>();
    // Measured (offline): worst max |e| 1.4e-4 rad (panda), worst peak torque
    // 35 % of the limit (panda joint 2). Bounds: 1e-3 rad (7x) and 80 % of
    // the limit (a margin a demo should keep).
    for (int i = 0; i < n; ++i) {
      INFO("joint " << i + 1);
      CHECK(s["tracking_error_rad"]["max"][i].get<double>() < 1e-3);
      CHECK(s["peak_torque_nm"][i].get<double>() <= 0.8 * lim["torque"][i].get<double>());
    }
    // The trace: position and speed inside the file's limits at every sample.
    const auto rows = read_csv("shipped_" + name + ".csv");
    REQUIRE(rows.size() >= 2);
    REQUIRE(rows.front().size() >= static_cast<std::size_t>(2 + 2 * n));
    std::vector<double> q_lo(n, 1e300), q_hi(n, -1e300), qd_abs(n, 0.0);
    for (const auto& row : rows) {
      if (row.size() < static_cast<std::size_t>(2 + 2 * n)) FAIL("a short trace row");
      for (int i = 0; i < n; ++i) {
        q_lo[i] = std::min(q_lo[i], row[2 + i]);  // columns: t_s, tick, q1..qn, qd1..qdn, ...
        q_hi[i] = std::max(q_hi[i], row[2 + i]);
        qd_abs[i] = std::max(qd_abs[i], std::abs(row[2 + n + i]));
      }
    }
    for (int i = 0; i < n; ++i) {
      INFO("joint " << i + 1 << ": q in [" << q_lo[i] << ", " << q_hi[i] << "] rad, peak |qd| " << qd_abs[i]
                    << " rad/s");
      CHECK(q_lo[i] >= lim["q_min"][i].get<double>());
      CHECK(q_hi[i] <= lim["q_max"][i].get<double>());
      CHECK(qd_abs[i] <= lim["qd_max"][i].get<double>());
    }
  }
}
