// rrr_control: an arm (the RRR or the PUMA 560) in closed loop, in real time or offline (as fast as possible).
//
//   rrr_control [--config FILE] [--duration S] [--rate HZ] [--offline]
//               [--summary FILE] [--trace FILE] [--lcm-url URL] [--arm simulated|lcm] [--quiet]
//   rrr_control --help
//
// With no arguments it runs controller/rrr_control/config/default.json. LCM
// telemetry and commands are on when a URL is given (--lcm-url, the config's
// lcm.url, or LCM_DEFAULT_URL); never implicitly on the default multicast group.
// Exit codes: 0 completed, stopped by SIGINT/SIGTERM or a STOP command;
// 1 fault (reason printed) or an output file that could not be written;
// 2 bad command line or configuration (nothing started); 3 emergency stop, or
// (--arm lcm) the robot lost or stopped by itself.

#include <CLI/CLI.hpp>
#include <pthread.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "lcm_bridge/control_app.hpp"
#include "loop/summary.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }  // async-signal-safe: lock-free atomic store

// Installed before anything else, so that SIGINT at any moment, start-up
// included, ends in a safe stop and a summary rather than a killed process.
void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESTART;  // start-up I/O (reading the configuration) carries on; the loop's sleep ends early
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

const CLI::Validator kFinitePositive(
    [](std::string& text) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v) || !(v > 0)) return "'" + text + "' is not a finite number > 0";
      return std::string();
    },
    "POSITIVE");

}  // namespace

int main(int argc, char** argv) {
  install_signal_handlers();

  CLI::App cli{"rrr_control: an arm (the configuration's \"robot\": the RRR, the PUMA 560, a URDF's chain or a DH\n"
               "table, up to 7 joints) under computed-torque, PD + gravity, sliding-mode or adaptive control\n"
               "in a fixed-step loop, real time or offline. The summary goes to stdout, and to a\n"
               "JSON file only if asked (--summary or output.summary_json).\n"
               "Exit codes: 0 completed, signal or STOP command; 1 fault or an unwritable output; "
               "2 bad command line or configuration; 3 emergency stop, or a remote arm lost or stopped."};
  std::string config_path = RRR_DEFAULT_CONFIG;
  double duration = 0, rate = 0;
  bool offline = false, quiet = false;
  std::string summary_path, trace_path, lcm_url, arm_kind;
  cli.add_option("--config", config_path, "configuration file (JSON with // comments)")->capture_default_str();
  cli.add_option("--duration", duration, "run length, s (overrides loop.duration_s)")->check(kFinitePositive);
  cli.add_option("--rate", rate, "control rate, Hz (overrides loop.rate_hz)")->check(kFinitePositive);
  cli.add_flag("--offline", offline, "as fast as possible, no sleeping: not real time, the same results");
  auto* summary_opt = cli.add_option("--summary", summary_path, "summary JSON path (default: none, or output.summary_json)");
  auto* trace_opt = cli.add_option("--trace", trace_path, "trace CSV path");
  auto* url_opt = cli.add_option("--lcm-url", lcm_url, "LCM URL, e.g. udpm://239.255.76.67:7667?ttl=0 or memq://");
  auto* arm_opt = cli.add_option("--arm", arm_kind,
                                 "the arm (overrides arm.kind): simulated (in-process plant) or lcm (a robot over "
                                 "LCM, e.g. rrr_robot: the loop is paced by its robot_state_t)")
                      ->check(CLI::IsMember({"simulated", "lcm"}));
  cli.add_flag("--quiet", quiet, "no progress lines");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rrr_control: error: " << e.what() << " (see --help)\n";
    return 2;
  }

  rrr::LoopConfig config;
  try {
    config = rrr::load_loop_config(config_path);
    if (duration > 0) config.duration_s = duration;
    if (rate > 0) config.rate_hz = rate;
    if (offline) config.offline = true;
    if (summary_opt->count()) config.summary_path = summary_path;
    if (trace_opt->count()) config.trace_path = trace_path;
    if (quiet) config.progress = false;
    if (arm_opt->count()) config.arm.kind = arm_kind == "lcm" ? rrr::LoopConfig::Arm::kLcm : rrr::LoopConfig::Arm::kSimulated;
    if (url_opt->count()) {
      config.lcm.url = lcm_url;
    } else if (config.lcm.url.empty() && std::getenv("LCM_DEFAULT_URL")) {
      config.lcm.url = std::getenv("LCM_DEFAULT_URL");
    }
    rrr::validate_loop_config(config);
  } catch (const rrr::ConfigError& e) {
    std::cerr << "rrr_control: configuration error: " << e.what() << "\n";
    return 2;
  }

  // --- start-up: everything allocated here ---------------------------------
  // Memory is locked by default (mlockall with MCL_FUTURE), which makes every
  // thread's whole stack resident: 8 MiB each by default. 1 MiB is plenty for
  // the loop, publisher and command threads (no recursion, fixed-size data).
  {
    pthread_attr_t attr;
    if (pthread_attr_init(&attr) == 0) {
      pthread_attr_setstacksize(&attr, 1 << 20);
      pthread_setattr_default_np(&attr);
      pthread_attr_destroy(&attr);
    }
  }
  std::unique_ptr<rrr::TraceWriter> trace;
  std::unique_ptr<lcm::LCM> lcm;
  std::unique_ptr<rrr::ControlApp> app;
  try {
    if (!config.trace_path.empty()) trace = std::make_unique<rrr::TraceWriter>(config.trace_path, config.trace_every, config.dof(),
                                                  /*true_state=*/!config.sensing.ideal());
    if (!config.lcm.url.empty()) {
      lcm = std::make_unique<lcm::LCM>(config.lcm.url);
      if (!lcm->good()) {
        std::cerr << "rrr_control: error: cannot open LCM at '" << config.lcm.url
                  << "' (for multicast, a route for 224.0.0.0/4 is needed: see tools/netns_run.sh)\n";
        return 2;
      }
    }
    app = std::make_unique<rrr::ControlApp>(config, lcm.get(), trace.get());
  } catch (const std::exception& e) {
    std::cerr << "rrr_control: error: " << e.what() << "\n";
    return 2;
  }

  // Real-time settings that fall back are reported by the loop thread as they happen.
  app->start(g_stop, [](const std::string& w) { std::fprintf(stderr, "rrr_control: warning: %s\n", w.c_str()); });
  if (lcm) {
    std::cerr << "rrr_control: LCM on " << config.lcm.url << " (state " << config.lcm.state_channel << ", commands "
              << config.lcm.command_channel << ")\n";
    if (app->lcm_arm()) {
      std::cerr << "rrr_control: arm over LCM (robot_state_t on " << config.lcm.robot_state_channel
                << ", robot_command_t on " << config.lcm.robot_command_channel << ")\n";
    }
  }

  // --- progress, once a second on long runs ----------------------------------
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0 + std::chrono::seconds(1);
  const long planned = config.ticks();
  while (!app->done()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (config.progress && std::chrono::steady_clock::now() >= next) {
      next += std::chrono::seconds(1);
      const long done = static_cast<long>(app->ticks_done());
      std::fprintf(stderr, "rrr_control: t = %.1f s of %.1f s (%.0f %%), tick %ld\n", done * config.period_s(),
                   config.duration_s, 100.0 * done / planned, done);
    }
  }
  const rrr::LoopResult& result = app->wait();
  bool output_ok = true;
  if (trace && !trace->close()) {
    std::cerr << "rrr_control: error: writing trace " << config.trace_path << " failed (" << trace->write_errors()
              << " failed writes)\n";
    output_ok = false;
  }

  // --- summary: stdout always, JSON file if asked ------------------------------
  nlohmann::json summary = rrr::summary_json(config, result);
  const rrr::BridgeCounters& n = app->counters();
  summary["telemetry_published"] = n.published.load();
  summary["telemetry_publish_failures"] = n.publish_failures.load();
  summary["status_publish_failures"] = n.status_publish_failures.load();
  summary["lcm_receive_errors"] = n.receive_errors.load();
  summary["commands"] = {{"accepted", n.accepted.load()},
                         {"rejected", n.rejected.load()},
                         {"malformed", n.malformed.load()},
                         {"not_applied", n.not_applied.load()},
                         {"applied", result.commands_applied}};
  summary["trace"] = {{"path", config.trace_path},
                      {"rows", trace ? trace->rows() : 0},
                      {"write_errors", trace ? trace->write_errors() : 0},
                      {"missing_rows", trace ? trace->missing_rows() : 0}};
  if (const rrr::LinkFigures* link = app->link()) summary["link"] = rrr::link_json(*link);
  if (const rrr::PlannerReport* planner = app->planner_report()) {
    summary["planner"] = rrr::planner_summary_json(config, result, *planner);
  }
  const rrr::RealtimeGrant& g = app->realtime_grant();
  summary["realtime_granted"] = {{"sched_fifo", g.fifo},
                                 {"fifo_priority", g.fifo_priority},
                                 {"memory_locked", g.memory_locked},
                                 {"cpu_pinned", g.pinned},
                                 {"low_timer_slack", g.low_timer_slack}};
  std::cout << rrr::summary_text(summary) << std::flush;
  if (!config.summary_path.empty()) {
    std::ofstream out(config.summary_path);
    out << summary.dump(2) << "\n";
    out.close();
    if (!out) {
      std::cerr << "rrr_control: error: cannot write summary " << config.summary_path
                << " (the summary above is the run's result)\n";
      output_ok = false;
    } else {
      std::cout << "  summary written to " << config.summary_path << "\n";
    }
  }
  const auto& q = result.final_state.q;
  char final_state[160];
  std::snprintf(final_state, sizeof final_state, "final q = (%.6f, %.6f, %.6f) rad", q[0], q[1], q[2]);
  // A remote arm is sent nothing more: its robot brakes on its own watchdog.
  const char* stop_act = app->lcm_arm() ? "the robot brakes on its watchdog (no more commands)" : "zero torque commanded";
  if (result.reason == rrr::StopReason::kFault || result.reason == rrr::StopReason::kOverruns) {
    std::cerr << "rrr_control: safe stop: " << result.fault << "; " << stop_act << " at tick " << result.ticks << ", "
              << final_state << "\n";
    return 1;
  }
  if (result.reason == rrr::StopReason::kArmLost) {
    std::cerr << "rrr_control: stopped: " << result.fault << "; the robot brakes on its own watchdog, last "
              << final_state << "\n";
    return 3;
  }
  if (result.reason == rrr::StopReason::kEmergencyStop) {
    std::cerr << "rrr_control: safe stop: " << result.fault << "; " << stop_act << " at tick " << result.ticks << ", "
              << final_state << "\n";
    return 3;
  }
  if (result.reason == rrr::StopReason::kSignal || result.reason == rrr::StopReason::kStopCommand) {
    std::cerr << "rrr_control: stopped by " << (result.reason == rrr::StopReason::kSignal ? "signal" : "command") << "; "
              << stop_act << " at tick " << result.ticks << ", " << final_state << "\n";
  }
  return output_ok ? 0 : 1;
}
