// bench_plant: cost per tick and end error of each plant integrator
// configuration, on the default closed-loop scenario (computed torque on the
// demo trajectory, 10 s at 1 kHz, batch mode), against one tight reference.
// Prints a table and writes JSON (--json FILE). Not part of the test suite.
//
//   bench_plant [--config FILE] [--repeats N] [--json FILE]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/control_loop.hpp"
#include "cli_args.hpp"

namespace {

struct Candidate {
  std::string name;
  rrr::IntegratorSettings s;
};

struct Run {
  rrr::LoopResult result;
  std::vector<rrr::TickSample> samples;
};

// Closed loop in batch mode; every tick's sample kept (ring larger than the run).
Run run_closed_loop(rrr::LoopConfig c, const rrr::IntegratorSettings& s) {
  c.integrator = s;
  c.batch = true;
  c.progress = false;
  rrr::SpscRing<rrr::TickSample> ring(static_cast<std::size_t>(c.ticks()) + 2);
  rrr::ControlLoop loop(c, &ring);
  std::atomic<bool> stop{false};
  loop.run(stop);
  Run r{loop.result(), {}};
  rrr::TickSample t;
  while (ring.try_pop(t)) r.samples.push_back(t);
  return r;
}

double max_deviation(const Run& a, const Run& b) {
  double m = 0;
  const std::size_t n = std::min(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < n; ++k)
    for (int i = 0; i < 3; ++i) m = std::max(m, std::abs(a.samples[k].q[i] - b.samples[k].q[i]));
  return a.samples.size() == b.samples.size() ? m : INFINITY;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const rrr::cli::FlagSet flags(argc, argv, 1, {"--config", "--repeats", "--json"});
    const rrr::LoopConfig base = rrr::load_loop_config(flags.get("--config", RRR_DEFAULT_CONFIG));
    const int repeats = static_cast<int>(rrr::cli::parse_count(flags.get("--repeats", "5"), "--repeats"));

    using M = rrr::IntegratorMethod;
    auto mk = [](M m, double rtol, double atol, bool reinit, double h0 = 0, int substeps = 1) {
      rrr::IntegratorSettings s;
      s.method = m;
      s.rtol = rtol;
      s.atol = atol;
      s.reinit_each_tick = reinit;
      s.initial_step = h0;
      s.rk4_substeps = substeps;
      s.max_steps_per_tick = 5000;
      return s;
    };
    rrr::IntegratorSettings ref = mk(M::kRk4, 1e-3, 1e-3, false, 0, 100);
    rrr::IntegratorSettings ref2 = mk(M::kCvodeAdams, 1e-13, 1e-15, true);
    const std::vector<Candidate> candidates = {
        {"adams rtol1e-8 keep", mk(M::kCvodeAdams, 1e-8, 1e-10, false)},
        {"adams rtol1e-8 reinit", mk(M::kCvodeAdams, 1e-8, 1e-10, true)},
        {"adams rtol1e-10 keep", mk(M::kCvodeAdams, 1e-10, 1e-12, false)},
        {"adams rtol1e-10 reinit", mk(M::kCvodeAdams, 1e-10, 1e-12, true)},
        {"adams rtol1e-10 reinit h0=1e-4", mk(M::kCvodeAdams, 1e-10, 1e-12, true, 1e-4)},
        {"adams rtol1e-9 reinit h0=2.5e-4", mk(M::kCvodeAdams, 1e-9, 1e-11, true, 2.5e-4)},
        {"adams rtol1e-8 reinit h0=2.5e-4", mk(M::kCvodeAdams, 1e-8, 1e-10, true, 2.5e-4)},
        {"bdf rtol1e-8 keep", mk(M::kCvodeBdf, 1e-8, 1e-10, false)},
        {"bdf rtol1e-10 keep", mk(M::kCvodeBdf, 1e-10, 1e-12, false)},
        {"bdf rtol1e-10 reinit", mk(M::kCvodeBdf, 1e-10, 1e-12, true)},
        {"rk4 1 step/tick", mk(M::kRk4, 1e-3, 1e-3, false, 0, 1)},
        {"rk4 2 steps/tick", mk(M::kRk4, 1e-3, 1e-3, false, 0, 2)},
    };
    const Run r_ref = run_closed_loop(base, ref);
    const Run r_ref2 = run_closed_loop(base, ref2);
    std::printf("scenario: %s, %.0f Hz, %.1f s (%ld ticks)\n", RRR_DEFAULT_CONFIG, base.rate_hz, base.duration_s,
                base.ticks());
    std::printf("closed loop: computed torque on the demo trajectory, batch mode, full tick cost\n");
    std::printf("error: max |q - q_ref| over every tick of the run; q_ref from rk4 at 100 steps/tick, which\n"
                "differs from cvode-adams rtol 1e-13 (re-initialised each tick) by %.1e rad\n\n",
                max_deviation(r_ref, r_ref2));
    std::printf("%-32s %11s %8s %8s %11s %9s %10s\n", "configuration", "us/tick med", "min", "max", "max err rad",
                "rhs/tick", "steps/tick");
    nlohmann::json out = nlohmann::json::array();
    for (const Candidate& cand : candidates) {
      std::vector<double> us;
      Run last;
      for (int i = 0; i < repeats; ++i) {
        last = run_closed_loop(base, cand.s);
        us.push_back(last.result.wall_s * 1e6 / static_cast<double>(last.result.ticks));
      }
      std::sort(us.begin(), us.end());
      const double err = max_deviation(last, r_ref);
      const double n = static_cast<double>(last.result.ticks);
      const double rhs = static_cast<double>(last.result.rhs_evals) / n;
      std::string note;
      if (last.result.reason != rrr::StopReason::kCompleted) note += "  closed loop: " + last.result.fault;
      const double steps = static_cast<double>(last.result.steps) / n;
      std::printf("%-32s %11.2f %8.2f %8.2f %11.2e %9.2f %10.2f%s\n", cand.name.c_str(), us[us.size() / 2],
                  us.front(), us.back(), err, rhs, steps, note.c_str());
      out.push_back({{"name", cand.name},
                     {"closed_loop_us_per_tick", {{"median", us[us.size() / 2]}, {"min", us.front()}, {"max", us.back()}}},
                     {"closed_loop_max_error_rad", err},
                     {"rhs_evals_per_tick", rhs},
                     {"steps_per_tick", steps},
                     {"note", note}});
    }
    if (flags.has("--json")) std::ofstream(flags.required("--json")) << out.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plant: error: %s\n", e.what());
    return 2;
  }
}
