#include "loop/parameters_json.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <utility>

namespace rrr {
namespace {

// One table of fields, so reading, writing and validation cannot disagree.
constexpr std::pair<const char*, double RrrParameters::*> kFields[] = {
    {"m1", &RrrParameters::m1}, {"m2", &RrrParameters::m2}, {"m3", &RrrParameters::m3},
    {"L1", &RrrParameters::L1}, {"L2", &RrrParameters::L2}, {"L3", &RrrParameters::L3},
    {"I1", &RrrParameters::I1}, {"I2", &RrrParameters::I2}, {"I3", &RrrParameters::I3},
    {"g", &RrrParameters::g},   {"b1", &RrrParameters::b1}, {"b2", &RrrParameters::b2},
    {"b3", &RrrParameters::b3},
};

// The path of `key` inside `where`: "controller.model.m3", or for a file
// "p.json: m3" (a file name is not a key).
std::string child(const std::string& where, const std::string& key) {
  const bool file = where.size() > 5 && where.compare(where.size() - 5, 5, ".json") == 0;
  return where + (file ? ": " : ".") + key;
}

}  // namespace

std::string json_error_text(const std::string& origin, const nlohmann::json::exception& e) {
  // nlohmann throws out_of_range (406) for a number a double cannot hold (1e999).
  if (dynamic_cast<const nlohmann::json::out_of_range*>(&e)) {
    return origin + ": a number is out of range (not finite as a double, beyond +-1.8e308): " + e.what();
  }
  return origin + ": not valid JSON: " + e.what();
}

RrrParameters parameters_from_json(const nlohmann::json& j, const std::string& where,
                                   const RrrParameters& defaults) {
  if (!j.is_object()) throw ConfigError(where + ": must be an object of parameter values");
  RrrParameters p = defaults;
  for (const auto& [key, value] : j.items()) {
    bool found = false;
    for (const auto& [name, member] : kFields) {
      if (key != name) continue;
      found = true;
      if (!value.is_number()) throw ConfigError(child(where, key) + ": must be a number");
      p.*member = value.get<double>();
    }
    if (!found) throw ConfigError(child(where, key) + ": unknown key");
  }
  if (auto err = validate(p)) throw ConfigError(child(where, *err));
  return p;
}

nlohmann::json parse_json_text(const std::string& text, const std::string& origin) {
  // JSON allows a key twice in one object and nlohmann keeps the last, so a
  // configuration that sets "kp" twice would lose the first silently. The
  // parser's callback sees every key as it is read; each open object or
  // array is a frame, so the error can name the key's whole path.
  struct Frame {
    bool object;
    std::vector<std::string> keys;  // an object's keys so far
    long index = 0;                 // an array's next element
  };
  std::vector<Frame> frames;
  std::string duplicate;
  const auto path_of = [&frames](const std::string& key) {
    std::string path;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      const bool last = i + 1 == frames.size();
      if (f.object) {
        const std::string& k = last ? key : f.keys.back();
        path += (path.empty() ? "" : ".") + k;
      } else {
        path += "[" + std::to_string(f.index) + "]";
      }
    }
    return path;
  };
  const auto element_done = [&frames] {
    if (!frames.empty() && !frames.back().object) ++frames.back().index;
  };
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event,
                                                      nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames.push_back(Frame{event == E::object_start, {}, 0});
        break;
      case E::object_end:
      case E::array_end:
        frames.pop_back();
        element_done();
        break;
      case E::key: {
        const std::string key = parsed.get<std::string>();
        Frame& f = frames.back();
        if (duplicate.empty() && std::find(f.keys.begin(), f.keys.end(), key) != f.keys.end()) {
          duplicate = path_of(key);
        }
        f.keys.push_back(key);
        break;
      }
      case E::value:
        element_done();
        break;
    }
    return true;
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, check, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for numbers like 1e999
    throw ConfigError(json_error_text(origin, e));
  }
  if (!duplicate.empty()) {
    throw ConfigError(origin + ": \"" + duplicate + "\" is given twice (JSON would keep only the last; remove one)");
  }
  return j;
}

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, not a configuration file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot be opened");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_json_text(buffer.str(), path);
}

nlohmann::json parameters_to_json(const RrrParameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, member] : kFields) j[name] = p.*member;
  return j;
}

}  // namespace rrr
