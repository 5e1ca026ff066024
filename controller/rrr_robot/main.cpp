// rrr_robot: a simulated robot that behaves like a real one. The plant of a
// configuration (arm, friction, sensors) on its own servo clock, publishing
// robot_state_t every tick and applying the robot_command_t answers it gets,
// with the watchdog and brake of controller/hardware/README.md.
//
//   rrr_robot --lcm-url URL [--config FILE] [--duration S] [--summary FILE] [--quiet]
//
// The URL is required (or LCM_DEFAULT_URL): never the default multicast group
// implicitly. --duration 0 runs until SIGINT / SIGTERM.
// Exit codes: 0 completed or stopped by a signal; 1 the plant failed or the
// summary could not be written; 2 bad command line or configuration.

#include <CLI/CLI.hpp>
#include <pthread.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include "lcm_bridge/robot_node.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  install_signal_handlers();
  CLI::App cli{"rrr_robot: a simulated robot on its own servo clock (the configuration's arm, plant and sensors),\n"
               "publishing robot_state_t every tick and taking robot_command_t, with a watchdog that brakes\n"
               "(controller/hardware/README.md). Exit codes: 0 completed or signal; 1 plant failure or an\n"
               "unwritable summary; 2 bad command line or configuration."};
  std::string config_path = RRR_DEFAULT_CONFIG;
  double duration = -1;
  bool quiet = false;
  std::string summary_path, lcm_url;
  cli.add_option("--config", config_path, "configuration file (JSON with // comments)")->capture_default_str();
  cli.add_option("--duration", duration, "run length, s (overrides loop.duration_s; 0: until a signal)")
      ->check(CLI::Range(0.0, 1e6));
  cli.add_option("--summary", summary_path, "summary JSON path");
  auto* url_opt = cli.add_option("--lcm-url", lcm_url, "LCM URL (required, or LCM_DEFAULT_URL), e.g. udpm://239.255.76.67:7667?ttl=0");
  cli.add_flag("--quiet", quiet, "no start-up line");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rrr_robot: error: " << e.what() << " (see --help)\n";
    return 2;
  }

  rrr::LoopConfig config;
  try {
    config = rrr::load_loop_config(config_path);
    if (duration >= 0) config.duration_s = duration;
    if (url_opt->count()) config.lcm.url = lcm_url;
    else if (config.lcm.url.empty() && std::getenv("LCM_DEFAULT_URL")) config.lcm.url = std::getenv("LCM_DEFAULT_URL");
    if (config.lcm.url.empty()) throw rrr::ConfigError("--lcm-url: required (or lcm.url, or LCM_DEFAULT_URL): a robot talks over LCM");
    rrr::validate_loop_config(config);
  } catch (const rrr::ConfigError& e) {
    std::cerr << "rrr_robot: configuration error: " << e.what() << "\n";
    return 2;
  }
  {
    pthread_attr_t attr;  // 1 MiB stacks: memory is locked (as in rrr_control)
    if (pthread_attr_init(&attr) == 0) {
      pthread_attr_setstacksize(&attr, 1 << 20);
      pthread_setattr_default_np(&attr);
      pthread_attr_destroy(&attr);
    }
  }
  std::unique_ptr<lcm::LCM> lcm;
  std::unique_ptr<rrr::RobotNode> robot;
  try {
    lcm = std::make_unique<lcm::LCM>(config.lcm.url);
    if (!lcm->good()) {
      std::cerr << "rrr_robot: error: cannot open LCM at '" << config.lcm.url << "'\n";
      return 2;
    }
    robot = std::make_unique<rrr::RobotNode>(config, *lcm);
  } catch (const std::exception& e) {
    std::cerr << "rrr_robot: configuration error: " << e.what() << "\n";
    return 2;
  }
  if (!quiet) {
    std::cerr << "rrr_robot: " << config.robot.name << " at " << config.rate_hz << " Hz on " << config.lcm.url << " (states "
              << config.lcm.robot_state_channel << ", commands " << config.lcm.robot_command_channel << ")\n";
  }
  const rrr::RobotRunResult r = robot->run(g_stop);
  const nlohmann::json summary = rrr::robot_summary_json(config, r);
  std::cout << summary.dump(2) << "\n" << std::flush;
  bool ok = r.stop_reason == "completed" || r.stop_reason == "signal";
  if (!ok) std::cerr << "rrr_robot: stopped: " << r.stop_reason << "\n";
  if (!summary_path.empty()) {
    std::ofstream out(summary_path);
    out << summary.dump(2) << "\n";
    out.close();
    if (!out) {
      std::cerr << "rrr_robot: error: cannot write summary " << summary_path << " (the summary above is the run's result)\n";
      ok = false;
    }
  }
  return ok ? 0 : 1;
}
