// bench_robot_echo: the smallest controller of the robot's wire, for the
// round-trip benchmark (bench_robot_link.sh). It answers each robot_state_t
// at once: a RESET while the robot is not OK, else a TORQUE equal to the
// torque the robot applies in that state (at start-up its own damped hold,
// so the arm holds, within the limits by construction). No model, no
// computation: the figure is the wire's and the two processes' own.
//
//   bench_robot_echo SECONDS   (LCM_DEFAULT_URL; channels RRR_ROBOT_STATE / RRR_ROBOT_COMMAND)
#include <chrono>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>

#include "rrr_msgs/robot_command_t.hpp"
#include "rrr_msgs/robot_state_t.hpp"

struct Echo {
  lcm::LCM* lcm = nullptr;
  long states = 0, answered = 0, resets = 0, gaps = 0;
  long long last_seq = -1;
  rrr_msgs::robot_command_t cmd;
  void on_state(const lcm::ReceiveBuffer*, const std::string&, const rrr_msgs::robot_state_t* s) {
    ++states;
    if (last_seq >= 0 && s->seq != last_seq + 1) ++gaps;
    last_seq = s->seq;
    cmd.answers_seq = s->seq;
    cmd.num_joints = s->num_joints;
    cmd.tau = s->tau;
    cmd.kind = s->mode == rrr_msgs::robot_state_t::OK ? rrr_msgs::robot_command_t::TORQUE : rrr_msgs::robot_command_t::RESET;
    if (cmd.kind == rrr_msgs::robot_command_t::RESET) ++resets;
    lcm->publish("RRR_ROBOT_COMMAND", &cmd);
    ++answered;
  }
};

int main(int argc, char** argv) {
  double seconds = 10.0;
  CLI::App app{"bench_robot_echo: answers every robot_state_t at once for SECONDS s", "bench_robot_echo"};
  app.add_option("seconds", seconds, "how long to answer, s")->capture_default_str()->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  lcm::LCM lcm;  // LCM_DEFAULT_URL: inside tools/netns_run.sh only
  if (!lcm.good()) return 2;
  Echo e;
  e.lcm = &lcm;
  lcm.subscribe("RRR_ROBOT_STATE", &Echo::on_state, &e);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) lcm.handleTimeout(20);
  std::printf("{\"states\": %ld, \"answered\": %ld, \"resets\": %ld, \"seq_gaps\": %ld}\n", e.states, e.answered, e.resets,
              e.gaps);
  return 0;
}
