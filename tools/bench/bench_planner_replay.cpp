// What the planner thread costs the 1 kHz loop when the loop makes the same
// motion with and without it. The planner demo (rrr_planner.json: the RRR
// round a sphere to its goal, 20 Hz) runs:
//   record  offline once, with the real planner thread; every answer is kept;
//   follow  in real time with the real planner thread, the plans followed;
//   replay  in real time with a stand-in thread that polls as the planner
//           thread does and answers each measured state at once with the
//           recorded answer for its tick: the loop
//           follows the same plans (offline runs are deterministic, and a
//           real-time run's states differ from them by its tracking jitter)
//           and does the same work, with no solver beside it.
// ROUNDS rounds of (follow, replay), interleaved. Prints per run the loop's
// wake latency, compute, simulated arm's step and own work (compute less the
// step, loop.profile_plant) at p99 and max, and the ratios follow / replay.
// Not a test: the figures depend on the machine's load.
//
//   build/bin/bench_planner_replay [--rounds N] [--seconds S] [--json FILE]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "bench_common.hpp"
#include "lcm_bridge/planner_worker.hpp"
#include "loop/control_loop.hpp"
#include "loop/loop_config.hpp"
#include "loop/realtime_settings.hpp"

using namespace rrr;
using planner::MeasuredState;
using planner::PlanMessage;

namespace {

using Recording = std::map<std::int64_t, std::unique_ptr<PlanMessage>>;  // by answers_tick

struct Rings {
  SpscRing<MeasuredState> states{4};
  SpscRing<PlanMessage> plans{4};
  LoopChannels channels() {
    LoopChannels c;
    c.planner_states = &states;
    c.plans = &plans;
    return c;
  }
};

void push_spinning(SpscRing<PlanMessage>& ring, const PlanMessage& m, const std::atomic<bool>& stop) {
  while (!ring.try_push(m) && !stop.load()) std::this_thread::yield();
}

/// The offline run with the real planner, its answers copied on their way
/// to the loop (worker -> tap -> loop).
Recording record(const LoopConfig& c, JointVector& final_q) {
  Rings loop_side;
  SpscRing<PlanMessage> from_worker(4);
  PlannerWorker worker(c, loop_side.states, from_worker, nullptr);
  ControlLoop loop(c, loop_side.channels());
  Recording out;
  std::atomic<bool> stop{false}, done{false};
  std::thread tap([&] {
    PlanMessage m;
    while (!done.load()) {
      if (from_worker.try_pop(m)) {
        out[m.answers_tick] = std::make_unique<PlanMessage>(m);
        push_spinning(loop_side.plans, m, done);
      } else {
        std::this_thread::yield();
      }
    }
  });
  worker.start();
  loop.run(stop);
  done.store(true);
  tap.join();
  worker.stop();
  if (loop.result().reason != StopReason::kCompleted) {
    std::cerr << "bench_planner_replay: the recording run did not complete\n";
    std::exit(1);
  }
  final_q = loop.result().final_state.q;
  return out;
}

struct Figures {
  double wake_p99, wake_max, compute_p99, compute_max, plant_p99, own_p99, own_max;
  long overruns, followed;
  JointVector final_q;  // rad
};

Figures figures_of(const LoopResult& r) {
  return {r.wake_latency.percentile_ns(99) * 1e-3, r.wake_latency.max_ns() * 1e-3, r.compute.percentile_ns(99) * 1e-3,
          r.compute.max_ns() * 1e-3,          r.plant.percentile_ns(99) * 1e-3,  r.loop_own.percentile_ns(99) * 1e-3,
          r.loop_own.max_ns() * 1e-3,         static_cast<long>(r.overruns),     static_cast<long>(r.planning.plans_followed),
          r.final_state.q};
}

/// One real-time run: the loop on a thread with the run's real-time
/// settings, answered by `answer` (a thread started before and stopped after).
template <class StartAnswers, class StopAnswers>
Figures run_realtime(const LoopConfig& c, Rings& rings, StartAnswers start_answers, StopAnswers stop_answers) {
  ControlLoop loop(c, rings.channels());
  std::atomic<bool> stop{false};
  start_answers();
  std::thread rt([&] {
    apply_realtime_settings(c.realtime, [](const std::string&) {});
    loop.run(stop);
  });
  rt.join();
  stop_answers();
  if (loop.result().reason != StopReason::kCompleted) {
    std::cerr << "bench_planner_replay: a real-time run stopped early (" << stop_reason_name(loop.result().reason)
              << ")\n";
    std::exit(1);
  }
  return figures_of(loop.result());
}

Figures follow(const LoopConfig& c) {
  Rings rings;
  PlannerWorker worker(c, rings.states, rings.plans, nullptr);
  return run_realtime(c, rings, [&] { worker.start(); }, [&] { worker.stop(); });
}

Figures replay(const LoopConfig& c, const Recording& recorded) {
  Rings rings;
  std::atomic<bool> done{false};
  std::thread answers;
  auto start = [&] {
    answers = std::thread([&] {
      MeasuredState s;
      PlanMessage refused;
      while (!done.load()) {
        if (!rings.states.try_pop(s)) {
          // Polled as the planner thread polls in real time (planner_worker.cpp).
          std::this_thread::sleep_for(std::chrono::microseconds(200));
          continue;
        }
        const auto it = recorded.find(s.tick);
        if (it != recorded.end()) {
          push_spinning(rings.plans, *it->second, done);
        } else {  // a tick the recording did not answer: a refusal, as a late solve would be
          refused.answers_tick = s.tick;
          push_spinning(rings.plans, refused, done);
        }
      }
    });
  };
  auto finish = [&] {
    done.store(true);
    answers.join();
  };
  return run_realtime(c, rings, start, finish);
}

/// The median: the middle value, or the mean of the two middle ones.
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The planner thread's cost to the loop, the same motion with and without it"};
  int rounds = 4;
  double seconds = 8.5;
  std::string json;
  app.add_option("--rounds", rounds, "rounds of (follow, replay)")->check(CLI::Range(1, 100));
  app.add_option("--seconds", seconds, "duration of each run, s")->check(CLI::Range(1.0, 600.0));
  app.add_option("--json", json, "write the figures here");
  bench::parse_or_exit(app, argc, argv);

  LoopConfig c = load_loop_config(RRR_CONFIG_DIR "/rrr_planner.json");
  c.duration_s = seconds;
  c.profile_plant = true;
  c.progress = false;
  LoopConfig offline = c;
  offline.offline = true;
  c.offline = false;
  std::cerr << "bench_planner_replay: recording the plans offline ...\n";
  JointVector offline_q;
  const Recording recorded = record(offline, offline_q);
  std::cerr << "bench_planner_replay: " << recorded.size() << " answers recorded\n";

  // The last column says how close each run ended to the offline run's
  // final q: the same motion, to the real-time runs' jitter.
  std::printf("| round | run | wake p99 us | wake max us | compute p99 us | compute max us | plant p99 us | "
              "loop's own p99 us | loop's own max us | overruns | plans followed | final q - offline's, rad |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> wake, compute, plant, own;
  nlohmann::json runs = nlohmann::json::array();
  for (int i = 1; i <= rounds; ++i) {
    std::cerr << "bench_planner_replay: round " << i << " of " << rounds << " ...\n";
    const Figures f = follow(c);
    const Figures r = replay(c, recorded);
    for (const auto& [name, x] : {std::pair{"follow", f}, std::pair{"replay", r}}) {
      const double dq = (x.final_q - offline_q).cwiseAbs().maxCoeff();
      std::printf("| %d | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %ld | %ld | %.1e |\n", i, name,
                  x.wake_p99, x.wake_max, x.compute_p99, x.compute_max, x.plant_p99, x.own_p99, x.own_max, x.overruns,
                  x.followed, dq);
      runs.push_back({{"round", i},           {"run", name},
                      {"wake_p99_us", x.wake_p99}, {"compute_p99_us", x.compute_p99},
                      {"plant_p99_us", x.plant_p99}, {"loop_own_p99_us", x.own_p99},
                      {"overruns", x.overruns},   {"plans_followed", x.followed}});
    }
    wake.push_back(f.wake_p99 / r.wake_p99);
    compute.push_back(f.compute_p99 / r.compute_p99);
    plant.push_back(f.plant_p99 / r.plant_p99);
    own.push_back(f.own_p99 / r.own_p99);
  }
  auto line = [](const char* what, const std::vector<double>& v) {
    std::printf("%s follow / replay:", what);
    for (std::size_t i = 0; i < v.size(); ++i) std::printf("%s %.2f", i ? "," : "", v[i]);
    std::printf(" (median %.2f)\n", median(v));
  };
  line("wake p99", wake);
  line("compute p99", compute);
  line("plant p99", plant);
  line("loop's own p99", own);
  if (!json.empty()) {
    nlohmann::json j{{"runs", runs},
                     {"median_ratio", {{"wake_p99", median(wake)}, {"compute_p99", median(compute)},
                                       {"plant_p99", median(plant)}, {"loop_own_p99", median(own)}}}};
    std::ofstream(json) << j.dump(2) << "\n";
  }
  return 0;
}
