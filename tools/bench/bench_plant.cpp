// bench_plant: cost per tick and end error of each plant integrator
// configuration, on the default closed-loop scenario (computed torque on the
// demo trajectory, 10 s at 1 kHz, offline mode), against one tight reference.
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

#include "loop/control_loop.hpp"
#include "bench_common.hpp"

namespace {

struct Candidate {
  std::string name;
  rrr::IntegratorSettings s;
};

struct Run {
  rrr::LoopResult result;
  std::vector<rrr::TickSample> samples;
};

// Closed loop in offline mode; every tick's sample kept (ring larger than the run).
Run run_closed_loop(rrr::LoopConfig c, const rrr::IntegratorSettings& s) {
  c.integrator = s;
  c.offline = true;
  c.progress = false;
  c.profile_plant = true;
  rrr::SpscRing<rrr::TickSample> ring(static_cast<std::size_t>(c.ticks()) + 2);
  rrr::ControlLoop loop(c, &ring);
  std::atomic<bool> stop{false};
  loop.run(stop);
  Run r{loop.result(), {}};
  rrr::TickSample t;
  while (ring.try_pop(t)) r.samples.push_back(t);
  return r;
}

// Open loop, not chaotic: the arm hanging near q = (-pi/2, -pi/2) swings under
// smooth torques for the whole run (zero-order hold at the loop rate).
rrr::Vector3 open_loop_torque(double t) {
  return rrr::Vector3(0.3 * std::sin(2 * M_PI * 0.5 * t), 0.1 * std::cos(3.0 * t), 0.01 * std::sin(5.0 * t));
}

struct OpenLoop {
  rrr::Vector3 q_end = rrr::Vector3::Zero();
  double us_per_tick = 0;
  bool ok = true;
};

OpenLoop run_open_loop(const rrr::LoopConfig& c, const rrr::IntegratorSettings& s) {
  rrr::PlantState x0(3);
  x0.q = rrr::Vector3(-1.2, -2.0, 0.0);
  auto plant = rrr::make_plant(*c.robot.rrr_closed_form, s, 0.0, x0);
  OpenLoop out;
  const long n = c.ticks();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k) {
    if (!plant->step_to(open_loop_torque(static_cast<double>(k) * c.period_s()), static_cast<double>(k + 1) * c.period_s()).ok) {
      out.ok = false;
      break;
    }
  }
  out.us_per_tick = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
                    static_cast<double>(n);
  out.q_end = plant->state().q;
  return out;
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
    rrr::bench::Flags f;
    f.config = RRR_DEFAULT_CONFIG;
    CLI::App app{"bench_plant: integrator cost against accuracy, closed and open loop", "bench_plant"};
    app.add_option("--repeats", f.repeats, "repetitions (median reported)")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--json", f.json, "write the figures as JSON");
    app.add_option("--config", f.config, "loop configuration")->capture_default_str();
    app.add_flag("--sweep", f.sweep, "also a grid over rtol, initial step, order and re-initialisation");
    rrr::bench::parse_or_exit(app, argc, argv);
    const rrr::LoopConfig base = rrr::load_loop_config(f.config);
    const int repeats = f.repeats;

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
    std::vector<Candidate> candidates = {
        {"adams rtol1e-7 reinit", mk(M::kCvodeAdams, 1e-7, 1e-9, true)},
        {"adams rtol1e-7 keep", mk(M::kCvodeAdams, 1e-7, 1e-9, false)},
        {"adams rtol1e-6 keep", mk(M::kCvodeAdams, 1e-6, 1e-8, false)},
        {"adams rtol1e-8 keep", mk(M::kCvodeAdams, 1e-8, 1e-10, false)},
        {"adams rtol1e-8 reinit", mk(M::kCvodeAdams, 1e-8, 1e-10, true)},
        {"adams rtol1e-10 keep", mk(M::kCvodeAdams, 1e-10, 1e-12, false)},
        {"adams rtol1e-10 reinit", mk(M::kCvodeAdams, 1e-10, 1e-12, true)},
        {"adams rtol1e-11 reinit (default)", mk(M::kCvodeAdams, 1e-11, 1e-13, true)},
        {"adams rtol1e-12 reinit", mk(M::kCvodeAdams, 1e-12, 1e-14, true)},
        {"adams rtol1e-11 reinit, no fused ops", [&] {
           auto x = mk(M::kCvodeAdams, 1e-11, 1e-13, true);
           x.fused_vector_ops = false;
           return x;
         }()},
        {"adams rtol1e-9 reinit", mk(M::kCvodeAdams, 1e-9, 1e-11, true)},
        {"adams rtol1e-9 keep", mk(M::kCvodeAdams, 1e-9, 1e-11, false)},
        {"adams rtol1e-8 reinit h0=2.5e-4", mk(M::kCvodeAdams, 1e-8, 1e-10, true, 2.5e-4)},
        {"bdf rtol1e-8 keep", mk(M::kCvodeBdf, 1e-8, 1e-10, false)},
        {"bdf rtol1e-8 keep, DQ Jacobian", [&] { auto x = mk(M::kCvodeBdf, 1e-8, 1e-10, false); x.analytic_jacobian = false; return x; }()},
        {"bdf rtol1e-10 keep", mk(M::kCvodeBdf, 1e-10, 1e-12, false)},
        {"bdf rtol1e-10 reinit", mk(M::kCvodeBdf, 1e-10, 1e-12, true)},
        {"rk4 1 step/tick", mk(M::kRk4, 1e-3, 1e-3, false, 0, 1)},
        {"rk4 2 steps/tick", mk(M::kRk4, 1e-3, 1e-3, false, 0, 2)},
    };
    if (f.sweep) {
      // A grid over the CVODE knobs, to find the Pareto front (README).
      candidates.clear();
      for (double rtol : {1e-6, 5e-7, 3e-7, 2e-7, 1e-7, 5e-8, 3e-8, 1e-8, 1e-9})
        for (double h0 : {0.0, 2.5e-4})
          for (int order : {0, 2, 3, 4, 5})
            for (bool reinit : {true, false}) {
              auto st = mk(M::kCvodeAdams, rtol, rtol * 1e-2, reinit, h0);
              st.max_order = order;
              char name[96];
              std::snprintf(name, sizeof name, "adams %.0e %s h0=%.1e ord=%d", rtol, reinit ? "reinit" : "keep", h0,
                            order);
              candidates.push_back({name, st});
            }
    }
    const Run r_ref = run_closed_loop(base, ref);
    const Run r_ref2 = run_closed_loop(base, ref2);
    const OpenLoop ol_ref = run_open_loop(base, ref), ol_ref2 = run_open_loop(base, ref2);
    std::printf("scenario: %s, %.0f Hz, %.1f s (%ld ticks)\n", RRR_DEFAULT_CONFIG, base.rate_hz, base.duration_s,
                base.ticks());
    std::printf("closed loop (CL): computed torque on the demo trajectory, offline mode; cost of the whole tick and of\n"
                "  the plant alone; error: max |q - q_ref| over every tick\n");
    std::printf("open loop (OL): the arm hanging near (-pi/2, -pi/2), swinging under smooth zero-order-hold torques;\n"
                "  plant cost; error: |q(10 s) - q_ref(10 s)|\n");
    std::printf("q_ref: rk4 at 100 steps/tick; it differs from cvode-adams rtol 1e-13 (re-initialised each tick) by\n"
                "  %.1e rad (CL) and %.1e rad (OL)\n\n",
                max_deviation(r_ref, r_ref2), (ol_ref.q_end - ol_ref2.q_end).cwiseAbs().maxCoeff());
    std::printf("%-32s %10s %7s %7s %9s %11s %9s | %9s %11s\n", "configuration", "CL us/tick", "min", "max",
                "plant us", "CL max err", "rhs/tick", "OL us/tick", "OL end err");
    nlohmann::json out = nlohmann::json::array();
    for (const Candidate& cand : candidates) {
      std::vector<double> us, plant_us, ol_us;
      OpenLoop ol;
      Run last;
      for (int i = 0; i < repeats; ++i) {
        last = run_closed_loop(base, cand.s);
        us.push_back(last.result.wall_s * 1e6 / static_cast<double>(last.result.ticks));
        plant_us.push_back(last.result.plant.mean_ns() * 1e-3);
        ol = run_open_loop(base, cand.s);
        ol_us.push_back(ol.us_per_tick);
      }
      std::sort(us.begin(), us.end());
      std::sort(plant_us.begin(), plant_us.end());
      std::sort(ol_us.begin(), ol_us.end());
      const double ol_err = ol.ok ? (ol.q_end - ol_ref.q_end).cwiseAbs().maxCoeff() : INFINITY;
      const double err = max_deviation(last, r_ref);

      const double n = static_cast<double>(last.result.ticks);
      const double rhs = static_cast<double>(last.result.rhs_evals) / n;
      std::string note;
      if (last.result.reason != rrr::StopReason::kCompleted) note += "  closed loop: " + last.result.fault;
      const double steps = static_cast<double>(last.result.steps) / n;
      std::printf("%-32s %10.2f %7.2f %7.2f %9.2f %11.2e %9.2f | %9.2f %11.2e%s\n", cand.name.c_str(),
                  us[us.size() / 2], us.front(), us.back(), plant_us[plant_us.size() / 2], err, rhs,
                  ol_us[ol_us.size() / 2], ol_err, note.c_str());
      (void)steps;
      out.push_back({{"name", cand.name},
                     {"closed_loop_us_per_tick", {{"median", us[us.size() / 2]}, {"min", us.front()}, {"max", us.back()}}},
                     {"closed_loop_max_error_rad", err},
                     {"open_loop_end_error_rad", ol_err},
                     {"open_loop_us_per_tick", ol_us[ol_us.size() / 2]},
                     {"plant_us_per_tick", plant_us[plant_us.size() / 2]},
                     {"rhs_evals_per_tick", rhs},
                     {"steps_per_tick", steps},
                     {"note", note}});
    }
    if (!f.json.empty()) std::ofstream(f.json) << out.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plant: error: %s\n", e.what());
    return 2;
  }
}
