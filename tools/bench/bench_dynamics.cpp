// bench_dynamics: ns per evaluation of the closed-form forward dynamics for
// each solve variant, and of the control laws. Prints a table, writes JSON.
//
//   bench_dynamics [--repeats N] [--json FILE]
#include <Eigen/Dense>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <fstream>
#include <random>

#include "bench_common.hpp"
#include "controller/computed_torque.hpp"
#include "controller/pd_gravity.hpp"
#include "core/puma560_dynamics.hpp"
#include "core/rigid_body/forward_dynamics.hpp"
#include "core/rigid_body/inverse_dynamics.hpp"
#include "core/rigid_body/mass_matrix.hpp"
#include "core/rigid_body/regressor.hpp"
#include "core/rrr_dh_chain.hpp"

using namespace rrr;

int main(int argc, char** argv) {
  bench::Flags f;
  f.repeats = 7;
  CLI::App app{"bench_dynamics: dynamics variants, ns per call", "bench_dynamics"};
  app.add_option("--repeats", f.repeats, "repetitions (median reported)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--json", f.json, "write the figures as JSON");
  bench::parse_or_exit(app, argc, argv);
  const int repeats = f.repeats;
  const RrrParameters p;
  // Precomputed random states, so nothing is constant-folded.
  constexpr int kStates = 1024;
  std::vector<Vector3> q(kStates), qd(kStates), tau(kStates);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < kStates; ++i) {
    q[i] = Vector3(u(rng), u(rng), u(rng));
    qd[i] = Vector3(u(rng), u(rng), u(rng));
    tau[i] = Vector3(u(rng), u(rng), u(rng));
  }
  const long n = 2000000;
  auto rhs = [&](int i) { return Vector3(tau[i] - velocity_terms(p, q[i], qd[i]) - gravity_terms(p, q[i])); };
  struct Row {
    const char* name;
    bench::Stats s;
  };
  std::vector<Row> rows;
  rows.push_back({"forward_dynamics (block solve)", bench::time_ns_per_call(repeats, n, [&](long i) {
                    bench::do_not_optimize(forward_dynamics(p, q[i & 1023], qd[i & 1023], tau[i & 1023]));
                  })});
  rows.push_back({"M, V, K + Matrix3d::inverse()", bench::time_ns_per_call(repeats, n, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(Vector3(mass_matrix(p, q[k]).inverse() * rhs(k)));
                  })});
  rows.push_back({"M, V, K + ldlt()", bench::time_ns_per_call(repeats, n, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(Vector3(mass_matrix(p, q[k]).ldlt().solve(rhs(k))));
                  })});
  rows.push_back({"M, V, K + partialPivLu()", bench::time_ns_per_call(repeats, n, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(Vector3(mass_matrix(p, q[k]).partialPivLu().solve(rhs(k))));
                  })});
  rows.push_back({"inverse_dynamics", bench::time_ns_per_call(repeats, n, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(inverse_dynamics(p, q[k], qd[k], tau[k]));
                  })});
  ComputedTorqueController ct(p, JointGains{});
  PdGravityController pd(p, JointGains{});
  DesiredState d;
  rows.push_back({"computed-torque law", bench::time_ns_per_call(repeats, n, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    d.q = q[(k + 1) & 1023];
                    bench::do_not_optimize(ct.compute(d, PlantState{q[k], qd[k]}));
                  })});
  rows.push_back({"PD + gravity law", bench::time_ns_per_call(repeats, n, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    d.q = q[(k + 1) & 1023];
                    bench::do_not_optimize(pd.compute(d, PlantState{q[k], qd[k]}));
                  })});
  rows.push_back({"trig only (4 x sin/cos)", bench::time_ns_per_call(repeats, n, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(std::cos(q[k][0]) + std::cos(q[k][1]) + std::cos(q[k][0] - q[k][1]) +
                                           std::sin(q[k][0] - q[k][1]));
                  })});
  // The generic algorithms (core/rigid_body) on the same RRR arm written as a
  // DH chain, and on the PUMA 560: the closed form's advantage is the ratio.
  const ChainModel<3> chain = rrr_dh_chain(p);
  ChainData<3> data3;
  rows.push_back({"RRR as DH chain: forward_dynamics", bench::time_ns_per_call(repeats, n / 4, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(forward_dynamics(chain, data3, q[k], qd[k], tau[k]));
                  })});
  rows.push_back({"RRR as DH chain: inverse_dynamics", bench::time_ns_per_call(repeats, n / 4, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(inverse_dynamics(chain, data3, q[k], qd[k], tau[k]));
                  })});
  const Puma560Model puma = puma560_model();
  ChainData<6> data6;
  std::vector<Puma560Model::JointVector> q6(kStates), qd6(kStates), t6(kStates);
  for (int i = 0; i < kStates; ++i) {
    for (int j = 0; j < 6; ++j) {
      q6[i][j] = u(rng);
      qd6[i][j] = u(rng);
      t6[i][j] = u(rng);
    }
  }
  rows.push_back({"PUMA 560 inverse_dynamics (RNEA)", bench::time_ns_per_call(repeats, n / 4, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(inverse_dynamics(puma, data6, q6[k], qd6[k], t6[k]));
                  })});
  rows.push_back({"PUMA 560 mass_matrix (CRBA)", bench::time_ns_per_call(repeats, n / 4, [&](long i) {
                    bench::do_not_optimize(mass_matrix(puma, data6, q6[i & 1023]));
                  })});
  rows.push_back({"PUMA 560 forward_dynamics", bench::time_ns_per_call(repeats, n / 4, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(forward_dynamics(puma, data6, q6[k], qd6[k], t6[k]));
                  })});
  // The regressor Y(q, qd, v, a) (6 x 72) and the Christoffel C, v != qd as in
  // the adaptive law; the target is the regressor within 3x the RNEA.
  ChainRegressor<6> Y6;
  rows.push_back({"PUMA 560 regressor Y (6 x 72)", bench::time_ns_per_call(repeats, n / 4, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    regressor(puma, data6, q6[k], qd6[k], qd6[(k + 1) & 1023], t6[k], Y6);
                    bench::do_not_optimize(Y6);
                  })});
  rows.push_back({"PUMA 560 coriolis_matrix C", bench::time_ns_per_call(repeats, n / 4, [&](long i) {
                    const int k = static_cast<int>(i & 1023);
                    bench::do_not_optimize(coriolis_matrix(puma, data6, q6[k], qd6[k]));
                  })});
  const double base = rows[0].s.median;
  std::printf("%-34s %10s %8s %8s %14s\n", "dynamics evaluation", "ns median", "min", "max", "x block solve");
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows) {
    std::printf("%-34s %10.1f %8.1f %8.1f %14.2f\n", r.name, r.s.median, r.s.min, r.s.max, r.s.median / base);
    out.push_back({{"name", r.name}, {"ns", r.s.json()}, {"ratio_to_block_solve", r.s.median / base}});
  }
  // The rows by name, not by position: adding a row must not shift the ratio.
  const auto median_of = [&](const char* name) {
    for (const auto& r : rows)
      if (std::string(r.name) == name) return r.s.median;
    std::fprintf(stderr, "bench_dynamics: no row named '%s'\n", name);
    std::exit(1);
  };
  const double regressor_ratio =
      median_of("PUMA 560 regressor Y (6 x 72)") / median_of("PUMA 560 inverse_dynamics (RNEA)");
  std::printf("PUMA 560 regressor / RNEA: %.2f (target <= 3)\n", regressor_ratio);
  out.push_back({{"name", "PUMA 560 regressor / RNEA"}, {"ratio", regressor_ratio}});
  if (!f.json.empty()) std::ofstream(f.json) << out.dump(2) << "\n";
  return 0;
}
