// bench_pinocchio: the PUMA 560's inverse dynamics, mass matrix and forward
// dynamics, ours (core/rigid_body, fixed-size) against Pinocchio's RNEA,
// CRBA and ABA on the same model, in the same run. Both are first checked to
// compute the same torques, mass matrix and accelerations.
//
//   bench_pinocchio [--repeats N] [--json FILE]
// Built only with -DRRR_PINOCCHIO_BENCH=ON, after `tools/install_deps.sh --with-pinocchio`
// (the PyPI wheel pin==4.1.0; its headers are instantiated here, with our flags).
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include "bench_common.hpp"
#include "core/puma560_dynamics.hpp"
#include "core/rigid_body/forward_dynamics.hpp"
#include "core/rigid_body/inverse_dynamics.hpp"
#include "core/rigid_body/mass_matrix.hpp"

using namespace rrr;
namespace pin = pinocchio;

namespace {

// The same arm in Pinocchio: each joint is its placement X_i (for modified DH,
// Rx(alpha) Dx(a) Dz(d) Rz(offset); chain_model.hpp) followed by a revolute
// joint about z. Inertias at the COM, the motor inertia as armature.
pin::Model pinocchio_puma(const Puma560Model& m) {
  pin::Model model;
  pin::JointIndex parent = 0;
  for (int i = 0; i < 6; ++i) {
    const pin::SE3 placement(m.joints[i].E, m.joints[i].p);
    parent = model.addJoint(parent, pin::JointModelRZ(), placement, "joint" + std::to_string(i + 1));
    const DhLinkInertia& b = m.bodies[i];
    model.appendBodyToJoint(parent, pin::Inertia(b.m, b.r, b.I), pin::SE3::Identity());
  }
  model.armature = m.reflected_motor_inertia();
  model.gravity.linear(m.gravity);
  return model;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Flags f;
  f.repeats = 15;
  CLI::App app{"bench_pinocchio: PUMA 560 dynamics, ours against Pinocchio 4.1", "bench_pinocchio"};
  app.add_option("--repeats", f.repeats, "repetitions (median reported)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--json", f.json, "write the figures as JSON");
  bench::parse_or_exit(app, argc, argv);

  const Puma560Model ours = puma560_model();
  ChainData<6> data6;
  const pin::Model pmodel = pinocchio_puma(ours);
  pin::Data pdata(pmodel);
  using V6 = Puma560Model::JointVector;
  constexpr int kStates = 1024;
  std::vector<V6> q(kStates), qd(kStates), qdd(kStates);
  std::vector<Eigen::VectorXd> qx(kStates), qdx(kStates), qddx(kStates);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < kStates; ++i) {
    for (int j = 0; j < 6; ++j) {
      q[i][j] = u(rng);
      qd[i][j] = u(rng);
      qdd[i][j] = u(rng);
    }
    qx[i] = q[i];
    qdx[i] = qd[i];
    qddx[i] = qdd[i];
  }
  // Same results first.
  double worst_tau = 0, worst_M = 0, worst_qdd = 0;
  for (int i = 0; i < kStates; ++i) {
    const V6 tau = inverse_dynamics(ours, data6, q[i], qd[i], qdd[i]);
    pin::rnea(pmodel, pdata, qx[i], qdx[i], qddx[i]);
    worst_tau = std::max(worst_tau, (tau - pdata.tau).cwiseAbs().maxCoeff());
    const Puma560Model::JointMatrix M = mass_matrix(ours, data6, q[i]);
    pin::crba(pmodel, pdata, qx[i]);
    pdata.M.triangularView<Eigen::StrictlyLower>() = pdata.M.transpose().triangularView<Eigen::StrictlyLower>();
    worst_M = std::max(worst_M, (M - pdata.M).cwiseAbs().maxCoeff());
    const V6 a = forward_dynamics(ours, data6, q[i], qd[i], tau);
    pin::aba(pmodel, pdata, qx[i], qdx[i], Eigen::VectorXd(tau));
    worst_qdd = std::max(worst_qdd, (a - pdata.ddq).cwiseAbs().maxCoeff());
  }
  std::printf("agreement over %d random states: tau %.1e N m, M %.1e kg m^2, qdd %.1e rad/s^2\n", kStates, worst_tau,
              worst_M, worst_qdd);
  if (!(worst_tau < 1e-9 && worst_M < 1e-9 && worst_qdd < 1e-6)) {
    std::fprintf(stderr, "bench_pinocchio: the two models disagree; not timing them\n");
    return 1;
  }

  // Each row: ours and Pinocchio in alternating rounds of n calls; the ratio
  // is the median of the rounds' own ratios (min..max across rounds).
  const long n = 200000;
  struct Row {
    const char* name;
    bench::PairStats t;
  };
  std::vector<Row> rows;
  rows.push_back({"inverse dynamics (RNEA)", bench::time_pair_ns_per_call(
                                                 f.repeats, n,
                                                 [&](long i) {
                                                   const int k = static_cast<int>(i & 1023);
                                                   bench::do_not_optimize(inverse_dynamics(ours, data6, q[k], qd[k], qdd[k]));
                                                 },
                                                 [&](long i) {
                                                   const int k = static_cast<int>(i & 1023);
                                                   bench::do_not_optimize(pin::rnea(pmodel, pdata, qx[k], qdx[k], qddx[k]));
                                                 })});
  rows.push_back({"mass matrix (CRBA)",
                  bench::time_pair_ns_per_call(
                      f.repeats, n, [&](long i) { bench::do_not_optimize(mass_matrix(ours, data6, q[i & 1023])); },
                      [&](long i) { bench::do_not_optimize(pin::crba(pmodel, pdata, qx[i & 1023])); })});
  rows.push_back({"forward dynamics (ours CRBA + LLT, Pinocchio ABA)",
                  bench::time_pair_ns_per_call(
                      f.repeats, n,
                      [&](long i) {
                        const int k = static_cast<int>(i & 1023);
                        bench::do_not_optimize(forward_dynamics(ours, data6, q[k], qd[k], qdd[k]));
                      },
                      [&](long i) {
                        const int k = static_cast<int>(i & 1023);
                        bench::do_not_optimize(pin::aba(pmodel, pdata, qx[k], qdx[k], qddx[k]));
                      })});
  std::printf("%-52s %10s %14s %8s %14s\n", "PUMA 560 (median of rounds)", "ours ns", "Pinocchio ns", "ratio",
              "ratio range");
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows) {
    std::printf("%-52s %10.1f %14.1f %8.2f %7.2f..%.2f\n", r.name, r.t.a.median, r.t.b.median, r.t.ratio.median,
                r.t.ratio.min, r.t.ratio.max);
    out.push_back({{"name", r.name},
                   {"ours_ns", r.t.a.json()},
                   {"pinocchio_ns", r.t.b.json()},
                   {"ratio", r.t.ratio.median},
                   {"ratio_range", {r.t.ratio.min, r.t.ratio.max}}});
  }
  if (!f.json.empty()) std::ofstream(f.json) << out.dump(2) << "\n";
  return 0;
}
