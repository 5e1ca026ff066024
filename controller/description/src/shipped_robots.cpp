// The shipped arms by name: the RRR and the PUMA 560 (core's built-in
// descriptions), and two URDFs of the example-robot-data wheel (PyPI,
// pinned in tools/install_deps.sh; its robots/ folder is found in .venv at
// configure time, controller/description/CMakeLists.txt).
#include <fstream>
#include <stdexcept>

#include "description/load_robot.hpp"

#ifndef RRR_EXAMPLE_ROBOT_DATA_DIR
#define RRR_EXAMPLE_ROBOT_DATA_DIR ""
#endif

namespace rrr {
namespace {

struct ShippedUrdf {
  const char* name;
  const char* file;  // under example-robot-data's robots/
  const char* base_link;
  const char* tip_link;
};

// UR5: base_link -> tool0 (the flange frame; fixed joint wrist_3_link-tool0_fixed_joint).
// Panda: panda_link0 -> panda_link8 (the flange; the hand and fingers beyond
// it are lumped into link 7 with the finger joints at 0).
constexpr ShippedUrdf kShipped[] = {
    {"ur5", "ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"},
    {"panda", "panda_description/urdf/panda.urdf", "panda_link0", "panda_link8"},
};

}  // namespace

std::string example_robot_data_dir() {
  const std::string dir = RRR_EXAMPLE_ROBOT_DATA_DIR;
  if (dir.empty()) return "";
  // Installed when configured, but possibly removed since.
  std::ifstream probe(dir + "/" + kShipped[0].file);
  return probe ? dir : "";
}

std::vector<std::string> shipped_robot_names() {
  std::vector<std::string> names{"rrr", "puma560"};
  for (const ShippedUrdf& s : kShipped) names.emplace_back(s.name);
  return names;
}

RobotDescription shipped_description(const std::string& name) {
  if (name == "rrr") return rrr_description();
  if (name == "puma560") return puma560_description();
  for (const ShippedUrdf& s : kShipped) {
    if (name != s.name) continue;
    const std::string dir = example_robot_data_dir();
    if (dir.empty()) {
      throw std::invalid_argument("robot \"" + name +
                                  "\": its URDF comes from example-robot-data, which is not installed in .venv "
                                  "(run tools/install_deps.sh, then re-run cmake)");
    }
    RobotDescription d = load_urdf_description(dir + "/" + s.file, s.base_link, s.tip_link);
    d.name = s.name;
    return d;
  }
  std::string known;
  for (const std::string& n : shipped_robot_names()) known += (known.empty() ? "\"" : ", \"") + n + "\"";
  throw std::invalid_argument("robot: must be one of " + known + ", a {\"urdf\": ...} or a {\"dh\": ...} object (got \"" +
                              name + "\")");
}

}  // namespace rrr
