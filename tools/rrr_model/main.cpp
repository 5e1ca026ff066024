// rrr_model: inspect the kinematic and dynamic models from the command line.
// Prints JSON on stdout; bad arguments give one line on stderr and exit 2.
//
//   rrr_model fk       --robot puma560 --q q1,...,q6
//   rrr_model jacobian --robot puma560 --q q1,...,q6
//   rrr_model dynamics --q a,b,c --qd a,b,c --tau a,b,c [--params FILE]
//
// Units: rad, rad/s, N m in; m, rad/s^2, J out.

#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_args.hpp"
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
    } else {
      throw UsageError("unknown command '" + command + "' (fk, jacobian, dynamics, simulate)");
    }
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "rrr_model: error: " << e.what() << "\n";
    return 2;
  }
}
