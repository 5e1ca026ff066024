// rrr_control: the arm in closed loop, in real time or as fast as possible.
//
//   rrr_control [--config FILE] [--duration S] [--rate HZ] [--batch]
//               [--summary FILE] [--trace FILE] [--quiet]
//
// With no arguments it runs app/config/default.json. Exit codes: 0 completed
// or stopped by SIGINT/SIGTERM; 1 fault (the reason is printed) or output
// failure; 2 bad command line or configuration (nothing was started).

#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <thread>

#include "app/control_loop.hpp"
#include "app/summary.hpp"
#include "cli_args.hpp"
#include "parameters_json.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }  // async-signal-safe: lock-free atomic store

constexpr const char* kUsage =
    "usage: rrr_control [--config FILE] [--duration S] [--rate HZ] [--batch]\n"
    "                   [--summary FILE] [--trace FILE] [--quiet]\n";

// Drains the ring on a normal thread and writes the trace CSV.
void drain_telemetry(rrr::SpscRing<rrr::TickSample>& ring, const std::atomic<bool>& loop_done, std::FILE* trace,
                     long every) {
  rrr::TickSample s;
  for (;;) {
    bool any = false;
    while (ring.try_pop(s)) {
      any = true;
      if (trace && s.tick % every == 0) {
        std::fprintf(trace, "%.9f,%lld", s.t, static_cast<long long>(s.tick));
        for (const double* a : {s.q, s.qd, s.tau, s.q_d})
          for (int i = 0; i < 3; ++i) std::fprintf(trace, ",%.17g", a[i]);
        std::fputc('\n', trace);
      }
    }
    if (!any) {
      if (loop_done.load(std::memory_order_acquire) && ring.size() == 0) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  rrr::LoopConfig config;
  try {
    if (argc > 1 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
      std::cout << kUsage;
      return 0;
    }
    const rrr::cli::FlagSet flags(argc, argv, 1, {"--config", "--duration", "--rate", "--summary", "--trace"},
                                  {"--batch", "--quiet"});
    config = rrr::load_loop_config(flags.get("--config", RRR_DEFAULT_CONFIG));
    if (flags.has("--duration")) config.duration_s = rrr::cli::parse_number(flags.required("--duration"), "--duration");
    if (flags.has("--rate")) config.rate_hz = rrr::cli::parse_number(flags.required("--rate"), "--rate");
    if (flags.has("--batch")) config.batch = true;
    if (flags.has("--summary")) config.summary_path = flags.required("--summary");
    if (flags.has("--trace")) config.trace_path = flags.required("--trace");
    if (flags.has("--quiet")) config.progress = false;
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
  std::unique_ptr<rrr::ControlLoop> loop;
  rrr::SpscRing<rrr::TickSample> ring(1 << 14);
  try {
    loop = std::make_unique<rrr::ControlLoop>(config, trace ? &ring : nullptr);
  } catch (const std::exception& e) {
    std::cerr << "rrr_control: error: " << e.what() << "\n";
    return 2;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::atomic<bool> loop_done{false};
  std::thread telemetry;
  if (trace) telemetry = std::thread(drain_telemetry, std::ref(ring), std::cref(loop_done), trace, config.trace_every);
  std::thread rt([&] {
    if (!config.batch) {
      const std::string warnings = rrr::apply_realtime_settings(config.realtime);
      if (!warnings.empty()) std::cerr << warnings;
    }
    loop->run(g_stop);
    loop_done.store(true, std::memory_order_release);
  });

  // --- progress, once a second on long runs ----------------------------------
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0 + std::chrono::seconds(1);
  const long planned = config.ticks();
  while (!loop_done.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (config.progress && std::chrono::steady_clock::now() >= next) {
      next += std::chrono::seconds(1);
      const long done = static_cast<long>(loop->ticks_done());
      std::fprintf(stderr, "rrr_control: t = %.1f s of %.1f s (%.0f %%), tick %ld\n", done * config.period_s(),
                   config.duration_s, 100.0 * done / planned, done);
    }
  }
  rt.join();
  if (telemetry.joinable()) telemetry.join();
  bool output_ok = true;
  if (trace && std::fclose(trace) != 0) {
    std::cerr << "rrr_control: error: writing trace " << config.trace_path << " failed\n";
    output_ok = false;
  }

  // --- summary: stdout always, JSON file if asked ------------------------------
  const rrr::LoopResult& result = loop->result();
  const nlohmann::json summary = rrr::summary_json(config, result);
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
  if (result.reason == rrr::StopReason::kSignal) std::cerr << "rrr_control: stopped by signal\n";
  return output_ok ? 0 : 1;
}
