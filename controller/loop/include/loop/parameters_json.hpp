#pragma once
/// \file parameters_json.hpp
/// Reads RrrParameters from JSON: an object whose keys are the field names of
/// RrrParameters (m1..m3 kg, L1..L3 m, I1..I3 kg m^2, g m/s^2, b1..b3
/// N m s/rad). Missing keys keep their defaults; unknown keys, non-numbers
/// and values that fail rrr::validate are errors naming the key.
/// Start-up code only.

#include <nlohmann/json.hpp>
#include <string>

#include "core/rrr_parameters.hpp"
#include "loop/config_error.hpp"

namespace rrr {

/// Parses `j` (key path `where`, e.g. "plant") over `defaults`.
RrrParameters parameters_from_json(const nlohmann::json& j, const std::string& where,
                                   const RrrParameters& defaults = RrrParameters{});

/// The message for a JSON error of `origin` (a file or a name): "not valid
/// JSON", or for a number a double cannot hold (1e999) "out of range".
std::string json_error_text(const std::string& origin, const nlohmann::json::exception& e);

/// Parses JSON text (comments allowed). Errors name `origin`; a key given
/// twice in one object is an error naming its path ("controller.kp"), not
/// silently the last value.
nlohmann::json parse_json_text(const std::string& text, const std::string& origin);

/// Reads a whole file as JSON (parse_json_text); errors name the file, and
/// a directory is refused as such.
nlohmann::json read_json_file(const std::string& path);

/// Serialises parameters, every field.
nlohmann::json parameters_to_json(const RrrParameters& p);

}  // namespace rrr
