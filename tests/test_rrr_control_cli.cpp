// The rrr_control executable: default run, bad configurations (exit 2, key
// named), SIGTERM mid-run (summary, exit 0), and the golden trajectory.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using nlohmann::json;
using namespace rrr;

namespace {

using test::Run;
using test::slurp;

Run run_control(const std::string& args) { return test::run_command(RRR_CONTROL_EXE, args); }

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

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
      {R"({"loop": {"offline": "yes"}})", "loop.offline: must be true or false"},
      {R"({"loop": {"duration_s": -1}})", "loop.duration_s"},
      {R"({"plant": {"parameters": {"m2": -1}}})", "plant.parameters.m2 must be finite and > 0"},
      {R"({"plant": {"initial_q": [0, 0]}})", "plant.initial_q: must be an array of 3 numbers"},
      {R"({"integrator": {"method": "euler"}})", "integrator.method"},
      {R"({"integrator": {"rtol": 0}})", "integrator.rtol"},
      {R"({"controller": {"type": "lqr"}})", "controller.type"},
      {R"({"controller": {"natural_frequency": [1, 1]}})", "controller.natural_frequency"},
      {R"({"controller": {"model": {"I2": 0}}})", "controller.model.I2"},
      {R"({"limits": {"torque": [1, "a", 1]}})", "limits.torque[1]: must be a number"},
      {R"({"limits": {"q_min": [0, 0, 0], "q_max": [0, 1, 1]}})", "limits.q_min[0] < q_max[0]"},
      {R"({"trajectory": [{"q": [0, 0, 0], "duration": 0}]})", "trajectory[0].duration: must be in (0"},
      {R"({"trajectory": [{"q": [0, 0, 0]}]})", "trajectory[0].duration: required"},
      {R"({"trajectory": [{"tip": [2, 0], "duration": 1}]})", "trajectory[0].tip: tip goal"},
      {R"({"trajectory": [{"q": [9, 0, 0], "duration": 1}]})", "trajectory[0]: joint 1 goal"},
      {R"({"output": {"trace_every": 0}})", "output.trace_every"},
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
  for (const char* args : {"--speed 3", "--rate abc", "--duration", "--rate 0", "--config /nonexistent.json"}) {
    const Run r = run_control(args);
    INFO(args << "\nstderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_FALSE(r.err.empty());
  }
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
  REQUIRE(expected.size() == 300);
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
  CHECK(r.err.find("not valid JSON") != std::string::npos);
}

TEST_CASE("every key of both shipped configurations is type-checked and named (table from the file)", "[cli][config]") {
  // Walk a shipped configuration (RRR default, PUMA 560); for each leaf,
  // substitute a value of the wrong type, and for each number a value out of
  // any range (1e300 or -1e300), and expect exit 2 with the key path in the message.
  const std::string path = GENERATE(std::string(RRR_DEFAULT_CONFIG_PATH), std::string(RRR_PUMA_CONFIG_PATH));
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
