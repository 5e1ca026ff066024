// rrr_model: inspect the kinematic and dynamic models from the command line.
// Prints JSON on stdout; bad arguments give one line on stderr and exit 2.
//
//   rrr_model fk       --robot puma560 --q q1,...,q6
//   rrr_model jacobian --robot puma560 --q q1,...,q6
//   rrr_model dynamics --q a,b,c --qd a,b,c --tau a,b,c [--params FILE]
//   rrr_model simulate --q a,b,c --qd a,b,c --tau a,b,c --duration T [--dt 0.001]
//                      [--tau-file FILE] [--integrator cvode-adams|cvode-bdf|rk4]
//                      [--params FILE] [--every N] [--rtol R] [--atol A]
//
// Units: rad, rad/s, N m in; m, rad/s^2, J out.

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_args.hpp"
#include "core/plant.hpp"
#include "core/puma560.hpp"
#include "core/rrr_dynamics.hpp"
#include "parameters_json.hpp"

namespace {

using nlohmann::json;
using rrr::cli::UsageError;

constexpr const char* kUsage =
    "usage: rrr_model fk       --robot puma560 --q q1,...,q6\n"
    "       rrr_model jacobian --robot puma560 --q q1,...,q6\n"
    "       rrr_model dynamics --q a,b,c --qd a,b,c --tau a,b,c [--params FILE]\n"
    "       rrr_model simulate --q a,b,c --qd a,b,c --tau a,b,c --duration T [--dt 0.001]\n"
    "                          [--tau-file FILE] [--integrator cvode-adams|cvode-bdf|rk4]\n"
    "                          [--params FILE] [--every N]\n";

template <typename Derived>
json matrix_json(const Eigen::MatrixBase<Derived>& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

template <typename Derived>
json vector_json(const Eigen::MatrixBase<Derived>& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

rrr::Vector3 vec3(const rrr::cli::FlagSet& flags, const std::string& flag) {
  const auto v = rrr::cli::parse_list(flags.required(flag), 3, flag);
  return rrr::Vector3(v[0], v[1], v[2]);
}

rrr::Puma560Chain::JointVector puma_q(const rrr::cli::FlagSet& flags) {
  const std::string robot = flags.required("--robot");
  if (robot != "puma560") throw UsageError("unknown robot '" + robot + "' (known: puma560)");
  const auto v = rrr::cli::parse_list(flags.required("--q"), 6, "--q");
  rrr::Puma560Chain::JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = v[i];
  return q;
}

rrr::RrrParameters load_params(const rrr::cli::FlagSet& flags) {
  if (!flags.has("--params")) return rrr::RrrParameters{};
  const std::string path = flags.required("--params");
  try {
    return rrr::cli::parameters_from_json(rrr::cli::read_json_file(path), path);
  } catch (const rrr::cli::ConfigError& e) {
    throw UsageError(std::string("--params ") + e.what());
  }
}

json command_fk(int argc, char** argv) {
  const rrr::cli::FlagSet flags(argc, argv, 2, {"--robot", "--q"});
  const auto frames = rrr::puma560_chain().forward_kinematics(puma_q(flags));
  json origins = json::array();
  for (std::size_t i = 1; i < frames.size(); ++i) origins.push_back(vector_json(rrr::translation_of(frames[i])));
  return {{"T", matrix_json(frames.back())}, {"frames", origins}};
}

json command_jacobian(int argc, char** argv) {
  const rrr::cli::FlagSet flags(argc, argv, 2, {"--robot", "--q"});
  return {{"J", matrix_json(rrr::puma560_chain().geometric_jacobian(puma_q(flags)))}};
}

json command_dynamics(int argc, char** argv) {
  const rrr::cli::FlagSet flags(argc, argv, 2, {"--q", "--qd", "--tau", "--params"});
  const rrr::Vector3 q = vec3(flags, "--q"), qd = vec3(flags, "--qd"), tau = vec3(flags, "--tau");
  const rrr::RrrParameters p = load_params(flags);
  return {{"M", matrix_json(rrr::mass_matrix(p, q))},
          {"V", vector_json(rrr::velocity_terms(p, q, qd))},
          {"K", vector_json(rrr::gravity_terms(p, q))},
          {"F", vector_json(rrr::friction_terms(p, qd))},
          {"qdd", vector_json(rrr::forward_dynamics(p, q, qd, tau))},
          {"kinetic", rrr::kinetic_energy(p, q, qd)},
          {"potential", rrr::potential_energy(p, q)}};
}

// Torque rows from a CSV file: three numbers per line (N m); blank lines and
// lines starting with '#' or a letter (a header) are skipped.
std::vector<rrr::Vector3> read_tau_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError("--tau-file " + path + ": cannot be opened");
  std::vector<rrr::Vector3> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    const auto v = rrr::cli::parse_list(line, 3, "--tau-file " + path + " line " + std::to_string(line_no));
    rows.emplace_back(v[0], v[1], v[2]);
  }
  return rows;
}

json sample_json(const rrr::RrrParameters& p, const rrr::Plant& plant, long steps, long rhs_evals) {
  const rrr::PlantState& x = plant.state();
  return {{"t", plant.time()},
          {"q", vector_json(x.q)},
          {"qd", vector_json(x.qd)},
          {"energy", rrr::kinetic_energy(p, x.q, x.qd) + rrr::potential_energy(p, x.q)},
          {"steps", steps},
          {"rhs_evals", rhs_evals}};
}

// Open-loop simulation with zero-order-hold torque; prints the final sample,
// or every Nth sample (and the final one) as a list with --every N.
json command_simulate(int argc, char** argv) {
  const rrr::cli::FlagSet flags(argc, argv, 2,
                                {"--q", "--qd", "--tau", "--duration", "--dt", "--tau-file", "--integrator",
                                 "--params", "--every", "--rtol", "--atol"});
  rrr::PlantState x0;
  x0.q = vec3(flags, "--q");
  x0.qd = vec3(flags, "--qd");
  const double duration = rrr::cli::parse_number(flags.required("--duration"), "--duration");
  const double dt = rrr::cli::parse_number(flags.get("--dt", "0.001"), "--dt");
  if (!(dt > 0)) throw UsageError("--dt must be > 0");
  if (!(duration > 0)) throw UsageError("--duration must be > 0");
  const double ticks_real = duration / dt;
  const long ticks = std::lround(ticks_real);
  if (std::abs(ticks_real - ticks) > 1e-6 || ticks < 1) {
    throw UsageError("--duration must be a positive whole multiple of --dt");
  }
  if (ticks > 100000000) throw UsageError("--duration / --dt exceeds 1e8 ticks");
  std::vector<rrr::Vector3> tau_rows;
  if (flags.has("--tau-file")) {
    if (flags.has("--tau")) throw UsageError("give either --tau or --tau-file, not both");
    tau_rows = read_tau_file(flags.required("--tau-file"));
    if (static_cast<long>(tau_rows.size()) < ticks) {
      throw UsageError("--tau-file has " + std::to_string(tau_rows.size()) + " rows, the run needs " +
                       std::to_string(ticks) + " (one per tick)");
    }
  } else {
    tau_rows.push_back(vec3(flags, "--tau"));
  }
  const long every = flags.has("--every") ? rrr::cli::parse_count(flags.required("--every"), "--every") : 0;
  if (flags.has("--every") && every < 1) throw UsageError("--every must be >= 1");
  rrr::IntegratorSettings settings;
  const std::string method = flags.get("--integrator", "cvode-adams");
  const auto m = rrr::parse_integrator_method(method);
  if (!m) throw UsageError("--integrator: unknown '" + method + "' (cvode-adams, cvode-bdf, rk4)");
  settings.method = *m;
  if (flags.has("--rtol")) settings.rtol = rrr::cli::parse_number(flags.required("--rtol"), "--rtol");
  if (flags.has("--atol")) settings.atol = rrr::cli::parse_number(flags.required("--atol"), "--atol");
  if (auto err = rrr::validate(settings)) throw UsageError("integrator: " + *err);
  const rrr::RrrParameters p = load_params(flags);
  auto plant = rrr::make_plant(p, settings, 0.0, x0);

  json samples = json::array();
  long steps = 0, rhs_evals = 0;
  if (every) samples.push_back(sample_json(p, *plant, steps, rhs_evals));
  for (long k = 0; k < ticks; ++k) {
    const rrr::Vector3& tau = tau_rows.size() == 1 ? tau_rows[0] : tau_rows[k];
    const rrr::StepResult r = plant->step_to(tau, static_cast<double>(k + 1) * dt);
    steps += r.stats.steps;
    rhs_evals += r.stats.rhs_evals;
    if (!r.ok) {
      throw std::runtime_error("integration failed at t = " + std::to_string(plant->time()) + " s: " +
                               rrr::plant_flag_name(settings.method, r.flag));
    }
    if (!plant->state().q.allFinite() || !plant->state().qd.allFinite()) {
      throw std::runtime_error("state became non-finite at t = " + std::to_string(plant->time()) + " s");
    }
    if (every && ((k + 1) % every == 0 || k + 1 == ticks)) samples.push_back(sample_json(p, *plant, steps, rhs_evals));
  }
  return every ? samples : sample_json(p, *plant, steps, rhs_evals);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw UsageError("missing command (fk, jacobian, dynamics, simulate)");
    const std::string command = argv[1];
    if (command == "--help" || command == "-h") {
      std::cout << kUsage;
      return 0;
    }
    json out;
    if (command == "fk") {
      out = command_fk(argc, argv);
    } else if (command == "jacobian") {
      out = command_jacobian(argc, argv);
    } else if (command == "dynamics") {
      out = command_dynamics(argc, argv);
    } else if (command == "simulate") {
      out = command_simulate(argc, argv);
    } else {
      throw UsageError("unknown command '" + command + "' (fk, jacobian, dynamics, simulate)");
    }
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "rrr_model: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rrr_model: failed: " << e.what() << "\n";
    return 1;
  }
}
