// bench_loop: the whole tick in offline mode (controller + plant + checks +
// telemetry hand-off to a ring drained by another thread), per integrator;
// the ring drained as TelemetryPublisher::run drains it with LCM off and no
// trace (all that is there, then 100 us of sleep when it is empty; the
// publisher's own work per sample is on its thread, not timed here), and,
// as a worst case, by a thread that spins on it and takes each sample as
// soon as it is committed;
// the batch real-time factor; the plant's share; the cost of one right-hand
// side (the plant model's forward dynamics) and the share of the plant's
// time spent in right-hand sides (the rest is the integrator's own work);
// heap allocations per tick (malloc and operator new are counted in this
// binary); peak resident memory; each tick against an outside anchor, a
// bare RK4 step of the same arm timed in the same run (tick/anchor); the
// law's compute() alone (law us). Any shipped configuration (--config): the
// RRR default, config/puma560.json, ... For a configuration whose law is not
// computed torque (config/puma560_adaptive_payload.json), the same
// configuration with computed torque in its place, timed in turn with the
// first --integrator: the whole tick's ratio and the law's.
//
//   bench_loop [--repeats N] [--json FILE] [--config FILE]... [--integrator NAME]...
#include <sys/resource.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "loop/control_loop.hpp"
#include "bench_common.hpp"

#include "alloc_counter.hpp"  // tools/common: counts malloc and operator new in this binary

using namespace rrr;

namespace {

// CPU time of the calling thread, ns.
double thread_cpu_ns() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

struct Timed {
  double wall_ns, cpu_ns;  // per call
};

// Every row of one configuration (one robot): appended to `out`.
void bench_config(const std::string& path, int repeats, const std::vector<IntegratorMethod>& methods,
                  nlohmann::json& out) {
  LoopConfig base = load_loop_config(path);
  base.offline = true;
  base.progress = false;
  base.profile_plant = false;  // the whole tick as in production; the plant is timed in a second run
  // One right-hand side: the plant model's forward dynamics at states along a swing.
  const std::unique_ptr<ArmModel> arm = base.plant_model();
  const int dof = arm->dof();
  std::vector<JointVector> qs;
  for (int k = 0; k < 64; ++k) qs.push_back(JointVector::Constant(dof, 0.1 * k - 3.0).cwiseProduct(JointVector::LinSpaced(dof, 0.3, 1.0)));
  const bench::Stats rhs = bench::time_ns_per_call(repeats, 200000, [&](long i) {
    const JointVector& q = qs[i & 63];
    bench::do_not_optimize(arm->forward_dynamics(q, q, q));
  });
  std::printf("%s (%d joints): one right-hand side (forward dynamics) %.1f ns\n", arm->name(), dof, rhs.median);
  // The outside anchor: one bare RK4 step of the same arm, written here and
  // not through the plant (y = [q; qd], y' = [qd; FD(q, qd, tau)], tau held,
  // h = one period; four forward dynamics and the vector updates). Timed again
  // just before and after each loop run, so that the tick / anchor ratio is
  // measured under the same load as the tick: the ratio is what the targets are
  // about (issue 16: the RRR's RK4 tick with telemetry <= 3.5x), the
  // microseconds vary with the machine. Both in wall time (what LoopResult
  // reports) and in this thread's CPU time (CLOCK_THREAD_CPUTIME_ID: without
  // the time the thread waited for a core, which a loaded machine adds to both
  // sides unequally).
  const double h = base.period_s();
  auto anchor = [&] {
    constexpr long kCalls = 100000;
    const double c0 = thread_cpu_ns();
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < kCalls; ++i) {
      const JointVector& q = qs[i & 63];
      const JointVector& qd = qs[(i + 7) & 63];
      const JointVector& tau = qs[(i + 13) & 63];
      const JointVector a1 = arm->forward_dynamics(q, qd, tau);
      const JointVector v2 = qd + 0.5 * h * a1;
      const JointVector a2 = arm->forward_dynamics(q + 0.5 * h * qd, v2, tau);
      const JointVector v3 = qd + 0.5 * h * a2;
      const JointVector a3 = arm->forward_dynamics(q + 0.5 * h * v2, v3, tau);
      const JointVector v4 = qd + h * a3;
      const JointVector a4 = arm->forward_dynamics(q + h * v3, v4, tau);
      const JointVector q1 = q + h / 6.0 * (qd + 2.0 * v2 + 2.0 * v3 + v4);
      const JointVector qd1 = qd + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
      bench::do_not_optimize(q1);
      bench::do_not_optimize(qd1);
    }
    const double wall = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    return Timed{wall / kCalls, (thread_cpu_ns() - c0) / kCalls};
  };
  {
    const Timed a = anchor();
    std::printf("%s: one bare RK4 step (outside anchor, 4 right-hand sides) %.1f ns wall, %.1f ns CPU\n", arm->name(),
                a.wall_ns, a.cpu_ns);
  }
  std::printf("%s: the law is %s\n", arm->name(), controller_type_name(base.controller));
  std::printf("%-26s %-9s %11s %8s %8s %10s %8s %8s %10s %10s %12s %12s %12s %13s\n", "integrator", "telemetry", "us/tick med", "min",
              "max", "plant us", "law us", "RHS/tick", "RHS share", "RT factor", "allocs/tick", "tick/anchor", "CPU us/tick",
              "CPU t/anchor");
  for (IntegratorMethod m : methods) {
    // off: no ring; ring: drained as the publisher does; ring-spin: drained
    // by a spinning thread (each tick's slot and the ring's head then move to
    // the other core while the loop runs: the worst case for the loop).
    for (const char* drain : {"off", "ring", "ring-spin"}) {
      const std::string_view d(drain);
      const bool telemetry = d != "off";
      const bool spin = d == "ring-spin";
      std::vector<double> us, plant_us, law_us, rtf, rhs_per_tick, ratio, cpu_us, cpu_ratio;
      long allocs = 0, ticks = 0;
      for (int r = 0; r < repeats; ++r) {
        LoopConfig c = base;
        c.integrator.method = m;
        SpscRing<TickSample> ring(1 << 13);  // rrr_control's own capacity (ControlApp)
        ControlLoop loop(c, telemetry ? &ring : nullptr);
        std::atomic<bool> stop{false}, done{false};
        std::thread consumer;
        if (telemetry) {
          consumer = std::thread([&] {
            TickSample s;
            long n = 0;
            while (!done.load() || ring.size()) {
              bool any = false;
              while (ring.try_pop(s)) {
                ++n;
                any = true;
              }
              if (spin) {
                std::this_thread::yield();
              } else if (!any) {
                std::this_thread::sleep_for(std::chrono::microseconds(100));  // TelemetryPublisher::run
              }
            }
            bench::do_not_optimize(n);
          });
        }
        const Timed anchor_before = anchor();
        const double cpu0 = thread_cpu_ns();
        {
          test::AllocationScope scope;
          loop.run(stop);
          allocs = scope.count();
        }
        const double cpu_tick_ns = (thread_cpu_ns() - cpu0) / static_cast<double>(loop.result().ticks);
        const Timed anchor_after = anchor();
        done = true;
        if (consumer.joinable()) consumer.join();
        const LoopResult& res = loop.result();
        ticks = res.ticks;
        us.push_back(res.wall_s * 1e6 / static_cast<double>(res.ticks));
        rtf.push_back(res.sim_s / res.wall_s);
        // This repeat's tick against the anchor timed just before and after it.
        ratio.push_back(us.back() * 1e3 / (0.5 * (anchor_before.wall_ns + anchor_after.wall_ns)));
        cpu_us.push_back(cpu_tick_ns * 1e-3);
        cpu_ratio.push_back(cpu_tick_ns / (0.5 * (anchor_before.cpu_ns + anchor_after.cpu_ns)));
        // The plant alone, from a profiled run of the same configuration.
        LoopConfig cp = c;
        cp.profile_plant = true;
        ControlLoop profiled(cp, nullptr);
        profiled.run(stop);
        plant_us.push_back(profiled.result().plant.mean_ns() * 1e-3);
        law_us.push_back(profiled.result().law.mean_ns() * 1e-3);
        rhs_per_tick.push_back(static_cast<double>(res.rhs_evals) / static_cast<double>(res.ticks));
      }
      const auto s = bench::stats_of(us), sp = bench::stats_of(plant_us), sr = bench::stats_of(rtf),
                 sa = bench::stats_of(ratio), sc = bench::stats_of(cpu_us), sca = bench::stats_of(cpu_ratio);
      const double evals = bench::stats_of(rhs_per_tick).median;
      // The plant's time in right-hand sides; the rest is CVODE's (or RK4's) own bookkeeping.
      const double rhs_share = evals * rhs.median * 1e-3 / sp.median;
      const char* name = integrator_method_name(m);
      std::printf("%-26s %-9s %11.3f %8.3f %8.3f %10.3f %8.3f %8.2f %9.0f%% %10.0f %12.4f %11.2fx %12.3f %12.2fx\n", name,
                  drain, s.median, s.min, s.max, sp.median, bench::stats_of(law_us).median, evals, 100.0 * rhs_share, sr.median,
                  static_cast<double>(allocs) / static_cast<double>(ticks), sa.median, sc.median, sca.median);
      out.push_back({{"integrator", name},
                     {"telemetry", telemetry},
                     {"drain", drain},
                     {"us_per_tick", s.json()},
                     {"plant_us_per_tick", sp.json()},
                     {"law_us_per_tick", bench::stats_of(law_us).json()},
                     {"law", controller_type_name(base.controller)},
                     {"tick_over_plant", s.median / sp.median},
                     {"robot", arm->name()},
                     {"rhs_ns", rhs.median},
                     {"rhs_evals_per_tick", evals},
                     {"rhs_share_of_plant", rhs_share},
                     {"real_time_factor", sr.json()},
                     {"tick_over_bare_rk4_step", sa.json()},
                     {"cpu_us_per_tick", sc.json()},
                     {"cpu_tick_over_bare_rk4_step", sca.json()},
                     {"allocations_per_tick", static_cast<double>(allocs) / static_cast<double>(ticks)}});
    }
  }
}

// The configured law against computed torque on the same arm, plant and
// trajectory (controller.type switched, every other key as configured),
// timed in turn under the same load: the whole tick (no telemetry) and the
// law's compute() alone (loop.profile_plant). The target (17): an
// adaptive PUMA tick within 2x a computed-torque tick.
void compare_with_computed_torque(const std::string& path, int repeats, IntegratorMethod m, nlohmann::json& out) {
  LoopConfig law = load_loop_config(path);
  if (law.controller == ControllerType::kComputedTorque) return;
  law.offline = true;
  law.progress = false;
  law.profile_plant = false;
  law.integrator.method = m;
  LoopConfig ct = law;
  ct.controller = ControllerType::kComputedTorque;
  std::vector<double> tick[2], alone[2];
  const std::atomic<bool> stop{false};
  for (int r = 0; r < repeats; ++r) {
    for (int which = 0; which < 2; ++which) {  // interleaved: both see the same drift in load
      LoopConfig c = which == 0 ? law : ct;
      for (bool profile : {false, true}) {
        c.profile_plant = profile;
        ControlLoop loop(c, nullptr);
        loop.run(stop);
        const LoopResult& res = loop.result();
        if (res.reason != StopReason::kCompleted) {
          std::fprintf(stderr, "bench_loop: %s with %s did not complete: %s\n", path.c_str(),
                       controller_type_name(c.controller), res.fault.c_str());
          std::exit(1);
        }
        if (profile) alone[which].push_back(res.law.mean_ns() * 1e-3);
        else tick[which].push_back(res.wall_s * 1e6 / static_cast<double>(res.ticks));
      }
    }
  }
  const auto t0 = bench::stats_of(tick[0]), t1 = bench::stats_of(tick[1]);
  const auto a0 = bench::stats_of(alone[0]), a1 = bench::stats_of(alone[1]);
  const char* name = controller_type_name(law.controller);
  std::printf("%s against computed torque (%s, no telemetry): whole tick %.3f us against %.3f us, %.2fx "
              "(target <= 2); the law alone %.3f us against %.3f us, %.2fx\n",
              name, integrator_method_name(m), t0.median, t1.median, t0.median / t1.median, a0.median, a1.median,
              a0.median / a1.median);
  out.push_back({{"comparison", std::string(name) + " / computed_torque"},
                 {"integrator", integrator_method_name(m)},
                 {"us_per_tick", t0.json()},
                 {"computed_torque_us_per_tick", t1.json()},
                 {"tick_ratio", t0.median / t1.median},
                 {"law_us", a0.json()},
                 {"computed_torque_law_us", a1.json()},
                 {"law_ratio", a0.median / a1.median}});
}

}  // namespace

int main(int argc, char** argv) {
  bench::Flags f;
  std::vector<std::string> configs{RRR_DEFAULT_CONFIG};
  std::vector<std::string> integrators{"rk4", "cvode-adams", "cvode-bdf"};
  CLI::App app{"bench_loop: full tick offline, with allocation counting", "bench_loop"};
  app.add_option("--repeats", f.repeats, "repetitions (median reported)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--json", f.json, "write the figures as JSON");
  app.add_option("--config", configs, "loop configuration; repeat it for several robots in one run")
      ->capture_default_str();
  app.add_option("--integrator", integrators, "rk4, cvode-adams, cvode-bdf (repeatable)")->capture_default_str();
  bench::parse_or_exit(app, argc, argv);
  std::vector<IntegratorMethod> methods;
  for (const std::string& name : integrators) {
    const auto m = parse_integrator_method(name);
    if (!m) {
      std::fprintf(stderr, "bench_loop: error: --integrator %s: expected rk4, cvode-adams or cvode-bdf\n", name.c_str());
      return 2;
    }
    methods.push_back(*m);
  }
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& path : configs) {
    bench_config(path, f.repeats, methods, out);
    compare_with_computed_torque(path, f.repeats, methods.front(), out);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak resident memory of this process: %.1f MiB\n", ru.ru_maxrss / 1024.0);
  if (!f.json.empty()) {
    std::ofstream(f.json) << nlohmann::json{{"rows", out}, {"peak_rss_mib", ru.ru_maxrss / 1024.0}}.dump(2)
                                            << "\n";
  }
  return 0;
}
