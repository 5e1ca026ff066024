// rrr_control: the arm in closed loop, in real time or as fast as possible.
//
//   rrr_control [--config FILE] [--duration S] [--rate HZ] [--batch]
//               [--summary FILE] [--trace FILE] [--lcm-url URL] [--quiet]
//
// With no arguments it runs app/config/default.json. LCM telemetry and
// commands are on when a URL is given (--lcm-url, the config's lcm.url, or
// LCM_DEFAULT_URL); never implicitly on the default multicast group.
// Exit codes: 0 completed, stopped by SIGINT/SIGTERM or a STOP command;
// 1 fault (reason printed) or an output file that could not be written;
// 2 bad command line or configuration (nothing started); 3 emergency stop.

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "app/control_app.hpp"
#include "app/summary.hpp"
#include "cli_args.hpp"
#include "parameters_json.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }  // async-signal-safe: lock-free atomic store

constexpr const char* kUsage =
    "usage: rrr_control [--config FILE] [--duration S] [--rate HZ] [--batch]\n"
    "                   [--summary FILE] [--trace FILE] [--lcm-url URL] [--quiet]\n";

}  // namespace

int main(int argc, char** argv) {
  rrr::LoopConfig config;
  try {
    if (argc > 1 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
      std::cout << kUsage;
      return 0;
    }
    const rrr::cli::FlagSet flags(argc, argv, 1,
                                  {"--config", "--duration", "--rate", "--summary", "--trace", "--lcm-url"},
                                  {"--batch", "--quiet"});
    config = rrr::load_loop_config(flags.get("--config", RRR_DEFAULT_CONFIG));
    if (flags.has("--duration")) config.duration_s = rrr::cli::parse_number(flags.required("--duration"), "--duration");
    if (flags.has("--rate")) config.rate_hz = rrr::cli::parse_number(flags.required("--rate"), "--rate");
    if (flags.has("--batch")) config.batch = true;
    if (flags.has("--summary")) config.summary_path = flags.required("--summary");
    if (flags.has("--trace")) config.trace_path = flags.required("--trace");
    if (flags.has("--quiet")) config.progress = false;
    if (flags.has("--lcm-url")) {
      config.lcm.url = flags.required("--lcm-url");
    } else if (config.lcm.url.empty() && std::getenv("LCM_DEFAULT_URL")) {
      config.lcm.url = std::getenv("LCM_DEFAULT_URL");
    }
    rrr::validate_loop_config(config);
  } catch (const rrr::cli::UsageError& e) {
    std::cerr << "rrr_control: error: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const rrr::cli::ConfigError& e) {
    std::cerr << "rrr_control: configuration error: " << e.what() << "\n";
    return 2;
  }

  // --- start-up: everything allocated here ---------------------------------
  std::FILE* trace = nullptr;
  if (!config.trace_path.empty()) {
    trace = std::fopen(config.trace_path.c_str(), "w");
    if (!trace) {
      std::cerr << "rrr_control: error: cannot write trace " << config.trace_path << ": " << std::strerror(errno) << "\n";
      return 2;
    }
    std::fprintf(trace, "t_s,tick,q1_rad,q2_rad,q3_rad,qd1_rad_s,qd2_rad_s,qd3_rad_s,tau1_nm,tau2_nm,tau3_nm,"
                        "q1_des_rad,q2_des_rad,q3_des_rad\n");
  }
  std::unique_ptr<lcm::LCM> lcm;
  if (!config.lcm.url.empty()) {
    lcm = std::make_unique<lcm::LCM>(config.lcm.url);
    if (!lcm->good()) {
      std::cerr << "rrr_control: error: cannot open LCM at '" << config.lcm.url
                << "' (for multicast, a route for 224.0.0.0/4 is needed: see tools/netns_run.sh)\n";
      return 2;
    }
  }
  std::unique_ptr<rrr::ControlApp> app;
  try {
    app = std::make_unique<rrr::ControlApp>(config, lcm.get(), trace);
  } catch (const std::exception& e) {
    std::cerr << "rrr_control: error: " << e.what() << "\n";
    return 2;
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  app->start(g_stop);
  if (lcm) {
    std::cerr << "rrr_control: LCM on " << config.lcm.url << " (state " << config.lcm.state_channel << ", commands "
              << config.lcm.command_channel << ")\n";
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
  if (!app->warnings().empty()) std::cerr << app->warnings();  // real-time settings that fell back
  bool output_ok = true;
  if (trace && std::fclose(trace) != 0) {
    std::cerr << "rrr_control: error: writing trace " << config.trace_path << " failed\n";
    output_ok = false;
  }

  // --- summary: stdout always, JSON file if asked ------------------------------
  nlohmann::json summary = rrr::summary_json(config, result);
  summary["telemetry_published"] = app->published();
  summary["telemetry_publish_failures"] = app->publish_failures();
  summary["commands"] = {{"accepted", app->counters().accepted.load()},
                         {"rejected", app->counters().rejected.load()},
                         {"malformed", app->counters().malformed.load()},
                         {"applied", result.commands_applied}};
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
  if (result.reason == rrr::StopReason::kFault || result.reason == rrr::StopReason::kOverruns) {
    std::cerr << "rrr_control: safe stop: " << result.fault << " (torque set to zero)\n";
    return 1;
  }
  if (result.reason == rrr::StopReason::kEmergencyStop) {
    std::cerr << "rrr_control: safe stop: " << result.fault << " (torque set to zero)\n";
    return 3;
  }
  if (result.reason == rrr::StopReason::kSignal) std::cerr << "rrr_control: stopped by signal\n";
  if (result.reason == rrr::StopReason::kStopCommand) std::cerr << "rrr_control: stopped by command\n";
  return output_ok ? 0 : 1;
}
