#pragma once
/// \file load_robot.hpp
/// Reads an arm into a RobotDescription (core/robot_description.hpp), the
/// form every other layer uses:
///   - a URDF file, parsed by liburdfdom: the chain from base_link to
///     tip_link (load_urdf_description);
///   - a modified-DH table in JSON, the seed's way (dh_description_from_json);
///   - a shipped arm by name: "rrr", "puma560", "ur5", "panda"
///     (shipped_description).
/// Every error is a std::invalid_argument whose message names what is wrong
/// (the file, the link, the joint, the key); the configuration reader turns
/// it into a ConfigError (exit 2). Start-up only.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/robot_description.hpp"

namespace rrr {

/// The serial chain of `path` from `base_link` to `tip_link`.
/// - Each revolute or continuous joint on the path becomes a chain joint; its
///   axis is turned onto z by the placement (exact). A prismatic joint on the
///   path is refused, naming it; fixed joints on the path are folded into
///   the placements.
/// - Bodies beyond the tip link, or attached by joints off the path, are
///   lumped (joints held at zero) into the chain body they hang from, as
///   Pinocchio's buildReducedModel does with those joints locked at 0.
/// - Limits (position, velocity, effort) come from the URDF; a continuous
///   joint has no position limit (+-inf).
/// - The tool frame is the tip link's own frame. Gravity -9.81 m/s^2 along
///   the base link's z.
RobotDescription load_urdf_description(const std::string& path, const std::string& base_link,
                                       const std::string& tip_link);

/// {"dh": [{"alpha": rad, "a": m, "d": m, "offset": rad}, ...],
///  "links": [{"m": kg, "r": [m x3], "I": [[kg m^2 x3] x3], "Jm": kg m^2, "G": 1, "B": N m s/rad}, ...],
///  "name": "...", "gravity": [m/s^2 x3]}; Jm, G, B, name and gravity optional.
/// `where` prefixes the key paths in errors ("robot").
RobotDescription dh_description_from_json(const nlohmann::json& j, const std::string& where);

/// "rrr", "puma560", "ur5" (example-robot-data's ur5_robot.urdf, base_link
/// to tool0), "panda" (panda.urdf, panda_link0 to panda_link8).
RobotDescription shipped_description(const std::string& name);
/// The names shipped_description() knows.
std::vector<std::string> shipped_robot_names();

/// The folder of example-robot-data's robots/ (found at build time in the
/// project's virtualenv), or "" when it is not installed.
std::string example_robot_data_dir();

}  // namespace rrr
