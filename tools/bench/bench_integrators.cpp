// bench_integrators: where CVODE earns its place. On the flexible RRR arm
// (Spong's elastic joints) over a range of stiffness, and again with exact
// stick-slip friction on the motors, the cheapest setting of each integrator
// that ends within 1e-6 rad of a tight reference:
//
//   - RK4: the fewest substeps per 1 ms tick;
//   - CVODE Adams, BDF with the analytic Jacobian, BDF with difference
//     quotients: the loosest rtol (atol = rtol / 100), with and without a
//     restart at every tick, whichever is cheaper.
//
// Base case (the issue's): Kj = (1e5, 5e4, 2e4) N m/rad, Dj = (5, 2, 0.5)
// N m s/rad, B = (0.05, 0.02, 0.002) kg m^2; also overdamped, and with
// stick-slip friction (see options()). The stiffness is scaled by
// 1e-2 .. 1e3 around it (the range is 1e-2 .. 1e1). 1 s open loop, torque held per tick, the arm hanging
// and swinging (not chaotic). Prints a table, writes JSON (--json) and a
// Markdown table (--markdown). Not part of the test suite.
//
//   bench_integrators [--repeats N] [--json FILE] [--markdown FILE] [--quick]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "core/plant.hpp"
#include "core/rrr_arm_model.hpp"

namespace {

using rrr::IntegratorMethod;
using rrr::IntegratorSettings;
using rrr::JointVector;

constexpr double kDt = 1e-3;      // s, one tick
constexpr int kTicks = 1000;      // 1 s
constexpr double kTarget = 1e-6;  // rad, end error
bool verbose = false;

JointVector v3(double a, double b, double c) {
  JointVector v(3);
  v << a, b, c;
  return v;
}

// The plants: "lightly damped" is the (Dj = (5, 2, 0.5), damping
// ratio of the joint modes about 0.04); "overdamped" has Dj = 20 sqrt(Kj B),
// a fast mode that is stiff and dissipative; "stick-slip" is the lightly
// damped one with exact stick-slip friction on the motors.
enum class Variant { kLightlyDamped, kOverdamped, kStickSlip };
const char* variant_name(Variant v) {
  return v == Variant::kLightlyDamped ? "lightly damped" : v == Variant::kOverdamped ? "overdamped" : "stick-slip";
}

rrr::PlantOptions options(double scale, Variant v) {
  rrr::PlantOptions o;
  o.flexible = true;
  o.joints = {scale * v3(1e5, 5e4, 2e4), v3(5, 2, 0.5), v3(0.05, 0.02, 0.002)};
  if (v == Variant::kOverdamped) {
    for (int i = 0; i < 3; ++i) o.joints.damping[i] = 20 * std::sqrt(o.joints.stiffness[i] * o.joints.motor_inertia[i]);
  }
  if (v == Variant::kStickSlip) {
    // On the motors: Coulomb levels the torques below cross, so they stick
    // and break away several times a second.
    o.friction.model = rrr::FrictionModel::kStickSlip;
    o.friction.viscous = v3(0.01, 0.01, 0.001);
    o.friction.coulomb_positive = o.friction.coulomb_negative = v3(0.15, 0.05, 0.004);
    o.friction.static_ratio = 1.3;
  }
  return o;
}

// Hanging near q = (-pi/2, -pi/2) and swinging under smooth torques, held per tick.
JointVector torque(int k) {
  const double t = k * kDt;
  return v3(0.3 * std::sin(2 * M_PI * 0.5 * t), 0.1 * std::cos(3.0 * t), 0.01 * std::sin(5.0 * t));
}

struct Result {
  bool ok = false;
  JointVector q_end;
  double us_per_tick = 0;
  double steps = 0, rhs = 0, jac = 0, events = 0;  // per tick
};

Result simulate(const IntegratorSettings& s, const rrr::PlantOptions& o, int repeats) {
  const rrr::RrrArmModel arm{rrr::RrrParameters{}};
  rrr::PlantState x0(3);
  x0.q = v3(-M_PI / 2 + 0.2, -M_PI / 2 - 0.1, 0.0);
  Result r;
  std::vector<double> times;
  for (int rep = 0; rep < repeats; ++rep) {
    auto plant = rrr::make_plant(arm, s, 0.0, x0, o);
    long steps = 0, rhs = 0, jac = 0, events = 0;
    bool ok = true;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kTicks && ok; ++k) {
      const rrr::StepResult step = plant->step_to(torque(k), (k + 1) * kDt);
      ok = step.ok && plant->state().q.allFinite();
      steps += step.stats.steps;
      rhs += step.stats.rhs_evals;
      jac += step.stats.jacobian_evals;
      events += step.stats.events;
    }
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / kTicks);
    r.ok = ok;
    r.q_end = plant->state().q;
    r.steps = static_cast<double>(steps) / kTicks;
    r.rhs = static_cast<double>(rhs) / kTicks;
    r.jac = static_cast<double>(jac) / kTicks;
    r.events = static_cast<double>(events) / kTicks;
    if (!ok) break;
  }
  r.us_per_tick = rrr::bench::stats_of(times).median;
  return r;
}

double error_of(const Result& r, const JointVector& ref) {
  return r.ok ? (r.q_end - ref).cwiseAbs().maxCoeff() : INFINITY;
}

struct Best {
  std::string integrator, setting;
  double error = INFINITY;
  Result run;
  bool found = false;
};

// RK4: doubling, then bisection, for the fewest substeps within the target.
Best cheapest_rk4(const rrr::PlantOptions& o, const JointVector& ref, int repeats) {
  IntegratorSettings s;
  s.method = IntegratorMethod::kRk4;
  auto error_at = [&](int n) {
    s.rk4_substeps = n;
    return error_of(simulate(s, o, 1), ref);
  };
  int hi = 1;
  while (hi <= 10000 && !(error_at(hi) <= kTarget)) hi *= 2;
  Best b;
  b.integrator = "rk4";
  if (hi > 10000) return b;
  int lo = hi / 2;  // fails (or 0)
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (error_at(mid) <= kTarget) hi = mid;
    else lo = mid;
  }
  s.rk4_substeps = hi;
  b.run = simulate(s, o, repeats);
  b.error = error_of(b.run, ref);
  b.setting = std::to_string(hi) + " substeps";
  b.found = b.error <= kTarget;
  return b;
}

// CVODE: the loosest rtol (half decades 1e-4 .. 1e-13) within the target,
// restarting every tick or keeping the history, whichever is cheaper.
Best cheapest_cvode(const std::string& name, IntegratorMethod m, bool analytic, const rrr::PlantOptions& o,
                    const JointVector& ref, int repeats) {
  Best b;
  b.integrator = name;
  // BDF of order 3-5 is stable only in a sector around the negative real
  // axis (A(alpha), alpha = 86, 73, 51 degrees); lightly damped joint modes
  // sit near the imaginary axis, so order 2 (A-stable) is tried too.
  const std::vector<int> orders = m == IntegratorMethod::kCvodeBdf ? std::vector<int>{0, 2} : std::vector<int>{0};
  for (int order : orders)
  for (bool reinit : {true, false}) {
    for (int e2 = 8; e2 <= 26; ++e2) {  // rtol = 10^(-e2 / 2)
      IntegratorSettings s;
      s.method = m;
      s.max_order = order;
      s.analytic_jacobian = analytic;
      s.reinit_each_tick = reinit;
      s.rtol = std::pow(10.0, -0.5 * e2);
      s.atol = s.rtol * 1e-2;
      s.max_steps_per_tick = 1000000;
      const Result probe = simulate(s, o, 1);
      const double err = error_of(probe, ref);
      if (verbose) {
        std::printf("  probe %s order %d reinit %d rtol %.0e: error %.1e, %.1f us/tick, %.1f steps, %.1f RHS\n",
                    name.c_str(), order, reinit, s.rtol, err, probe.us_per_tick, probe.steps, probe.rhs);
      }
      if (!(err <= kTarget)) continue;
      const Result r = simulate(s, o, repeats);
      if (!b.found || r.us_per_tick < b.run.us_per_tick) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "rtol %.0e, %s%s", s.rtol, reinit ? "restart each tick" : "history kept",
                      order == 2 ? ", order <= 2" : "");
        b = Best{name, buf, err, r, true};
      }
      break;  // tighter is dearer
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_integrators: cost of each integrator at 1e-6 rad end error, flexible RRR, over stiffness"};
  rrr::bench::Flags f;
  std::string markdown;
  bool quick = false;
  app.add_option("--repeats", f.repeats, "timed repeats of each chosen setting (median)")->check(CLI::PositiveNumber);
  app.add_option("--json", f.json, "write the table as JSON");
  app.add_option("--markdown", markdown, "write the table as Markdown");
  app.add_flag("--quick", quick, "two stiffness settings only");
  app.add_flag("--verbose", verbose, "print every setting tried");
  std::string only;
  app.add_option("--plant", only, "one plant only: lightly_damped | overdamped | stick_slip");
  rrr::bench::parse_or_exit(app, argc, argv);

  // The range (Kj1 = 1e3 .. 1e6) and beyond it, to find where RK4's
  // sqrt(Kj) growth in substeps meets CVODE.
  std::vector<double> scales = {1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3};
  if (quick) scales = {1e-2, 1.0};
  nlohmann::json out = nlohmann::json::array();
  std::string md =
      "| plant | Kj1 (N m/rad) | integrator | setting | us/tick | steps/tick | RHS/tick | Jac/tick | events/tick | end error (rad) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  std::printf("%-16s %-9s %-22s %-44s %9s %9s %9s %8s %7s %10s\n", "plant", "Kj1", "integrator", "setting", "us/tick",
              "steps", "RHS", "Jac", "events", "error");
  for (Variant variant : {Variant::kLightlyDamped, Variant::kOverdamped, Variant::kStickSlip}) {
    for (double scale : scales) {
      const std::string key = variant == Variant::kLightlyDamped ? "lightly_damped"
                              : variant == Variant::kOverdamped  ? "overdamped"
                                                                 : "stick_slip";
      if (!only.empty() && only != key) continue;
      const rrr::PlantOptions o = options(scale, variant);
      // Reference: BDF at rtol 1e-13, checked against Adams at the same tolerance.
      IntegratorSettings tight;
      tight.method = IntegratorMethod::kCvodeBdf;
      tight.rtol = 1e-13;
      tight.atol = 1e-15;
      tight.reinit_each_tick = true;
      tight.max_steps_per_tick = 10000000;
      const Result ref = simulate(tight, o, 1);
      tight.method = IntegratorMethod::kCvodeAdams;
      const Result ref2 = simulate(tight, o, 1);
      const double ref_spread = error_of(ref2, ref.q_end);
      const std::string plant = variant_name(variant);
      std::printf("# %s, Kj x %.0e: reference BDF rtol 1e-13; Adams at 1e-13 differs by %.1e rad\n", plant.c_str(),
                  scale, ref_spread);
      if (ref_spread > 0.1 * kTarget) {
        // Two tight solutions disagree: a stick or breakaway decision flips
        // between them (the holding torque grazes its breakaway level), so
        // no end error of 1e-6 rad is meaningful for this plant.
        std::printf("%-16s %-9.0e reference not converged: skipped\n", plant.c_str(), scale * 1e5);
        char line[200];
        std::snprintf(line, sizeof line, "| %s | %.0e | (reference not converged: Adams and BDF at rtol 1e-13 differ by %.1e rad) | | | | | | | |\n",
                      plant.c_str(), scale * 1e5, ref_spread);
        md += line;
        out.push_back({{"plant", plant}, {"stiffness_scale", scale}, {"reference_spread_rad", ref_spread},
                       {"reference_converged", false}});
        continue;
      }
      std::vector<Best> rows = {cheapest_rk4(o, ref.q_end, f.repeats),
                                cheapest_cvode("cvode-adams", IntegratorMethod::kCvodeAdams, false, o, ref.q_end, f.repeats),
                                cheapest_cvode("cvode-bdf analytic", IntegratorMethod::kCvodeBdf, true, o, ref.q_end, f.repeats),
                                cheapest_cvode("cvode-bdf diff. quot.", IntegratorMethod::kCvodeBdf, false, o, ref.q_end,
                                               f.repeats)};
      double rk4_us = rows[0].found ? rows[0].run.us_per_tick : INFINITY;
      for (const Best& b : rows) {
        const double k1 = scale * 1e5;
        char line[320];
        if (!b.found) {
          std::printf("%-16s %-9.0e %-22s %-44s %9s\n", plant.c_str(), k1, b.integrator.c_str(), "none within 1e-6 rad", "-");
          std::snprintf(line, sizeof line, "| %s | %.0e | %s | none within 1e-6 rad | | | | | | |\n", plant.c_str(), k1,
                        b.integrator.c_str());
          md += line;
          out.push_back({{"plant", plant}, {"stiffness_scale", scale}, {"integrator", b.integrator}, {"found", false}});
          continue;
        }
        const Result& r = b.run;
        std::printf("%-16s %-9.0e %-22s %-44s %9.1f %9.1f %9.1f %8.2f %7.3f %10.1e  (%.2fx RK4)\n", plant.c_str(), k1,
                    b.integrator.c_str(), b.setting.c_str(), r.us_per_tick, r.steps, r.rhs, r.jac, r.events, b.error,
                    r.us_per_tick / rk4_us);
        std::snprintf(line, sizeof line, "| %s | %.0e | %s | %s | %.1f | %.1f | %.1f | %.2f | %.3f | %.1e |\n",
                      plant.c_str(), k1, b.integrator.c_str(), b.setting.c_str(), r.us_per_tick, r.steps, r.rhs, r.jac,
                      r.events, b.error);
        md += line;
        out.push_back({{"plant", plant},
                       {"stiffness_scale", scale},
                       {"stiffness_1", k1},
                       {"integrator", b.integrator},
                       {"setting", b.setting},
                       {"found", true},
                       {"us_per_tick", r.us_per_tick},
                       {"steps_per_tick", r.steps},
                       {"rhs_per_tick", r.rhs},
                       {"jacobians_per_tick", r.jac},
                       {"events_per_tick", r.events},
                       {"end_error_rad", b.error},
                       {"cost_vs_rk4", r.us_per_tick / rk4_us},
                       {"reference_spread_rad", ref_spread}});
      }
    }
  }
  if (!f.json.empty()) std::ofstream(f.json) << out.dump(2) << "\n";
  if (!markdown.empty()) std::ofstream(markdown) << md;
  return 0;
}
