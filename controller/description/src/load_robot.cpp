// Placeholder until the URDF and DH readers land: the shipped RRR and PUMA only.
#include "description/load_robot.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rrr {

RobotDescription load_urdf_description(const std::string& path, const std::string&, const std::string&) {
  throw std::invalid_argument(path + ": URDF robots are not supported yet");
}

RobotDescription dh_description_from_json(const nlohmann::json&, const std::string& where) {
  throw std::invalid_argument(where + ".dh: DH tables are not supported yet");
}

std::vector<std::string> shipped_robot_names() { return {"rrr", "puma560"}; }

RobotDescription shipped_description(const std::string& name) {
  if (name == "rrr") return rrr_description();
  if (name == "puma560") return puma560_description();
  throw std::invalid_argument("robot: must be \"rrr\" or \"puma560\" (got \"" + name + "\")");
}

std::string example_robot_data_dir() { return ""; }

}  // namespace rrr
