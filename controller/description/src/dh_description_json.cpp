// A modified-DH table in JSON (the seed's way) as a RobotDescription:
//   {"dh": [{"alpha": rad, "a": m, "d": m, "offset": rad}, ...],
//    "links": [{"m": kg, "r": [m x3], "I": [[kg m^2 x3] x3], "Jm": kg m^2, "G": 1, "B": N m s/rad}, ...],
//    "name": "...", "gravity": [m/s^2 x3]}
// Row i is Craig's ^{i-1}_i T = Rx(alpha_{i-1}) Dx(a_{i-1}) Rz(q_i + offset_i) Dz(d_i)
// (all joints revolute); links[i] is body i in frame {i}. Every error names
// the key, e.g. "robot.links[2].I: ...".
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "description/load_robot.hpp"

namespace rrr {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& key, const std::string& what) { throw std::invalid_argument(key + ": " + what); }

void only_keys(const json& j, const std::string& where, const std::set<std::string>& allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!allowed.count(it.key())) fail(where + "." + it.key(), "unknown key");
  }
}

double number(const json& j, const std::string& key) {
  if (!j.is_number()) fail(key, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(key, "must be finite");
  return v;
}

double number_or(const json& obj, const char* name, const std::string& where, double fallback) {
  return obj.contains(name) ? number(obj.at(name), where + "." + name) : fallback;
}

Vector3 vector3(const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 3) fail(key, "must be an array of 3 numbers");
  return Vector3(number(j[0], key + "[0]"), number(j[1], key + "[1]"), number(j[2], key + "[2]"));
}

const json& required(const json& obj, const char* name, const std::string& where) {
  if (!obj.contains(name)) fail(where + "." + name, "required");
  return obj.at(name);
}

}  // namespace

RobotDescription dh_description_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "must be an object");
  only_keys(j, where, {"dh", "links", "name", "gravity"});
  const json& dh = required(j, "dh", where);
  if (!dh.is_array() || dh.empty() || static_cast<int>(dh.size()) > kMaxJoints) {
    fail(where + ".dh", "must be an array of 1.." + std::to_string(kMaxJoints) + " rows (one per revolute joint)");
  }
  const json& links = required(j, "links", where);
  if (!links.is_array() || links.size() != dh.size()) {
    fail(where + ".links", "must be an array with one entry per dh row (" + std::to_string(dh.size()) + ")");
  }
  std::vector<DhLink> rows;
  for (std::size_t i = 0; i < dh.size(); ++i) {
    const std::string w = where + ".dh[" + std::to_string(i) + "]";
    if (!dh[i].is_object()) fail(w, "must be an object {\"alpha\", \"a\", \"d\", \"offset\"}");
    only_keys(dh[i], w, {"alpha", "a", "d", "offset"});
    DhLink row;
    row.alpha = number(required(dh[i], "alpha", w), w + ".alpha");
    row.a = number(required(dh[i], "a", w), w + ".a");
    row.d = number(required(dh[i], "d", w), w + ".d");
    row.offset = number_or(dh[i], "offset", w, 0.0);
    rows.push_back(row);
  }
  std::vector<DhLinkInertia> bodies;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string w = where + ".links[" + std::to_string(i) + "]";
    if (!links[i].is_object()) fail(w, "must be an object {\"m\", \"r\", \"I\", ...}");
    only_keys(links[i], w, {"m", "r", "I", "Jm", "G", "B"});
    DhLinkInertia b;
    b.m = number(required(links[i], "m", w), w + ".m");
    if (b.m < 0) fail(w + ".m", "must be >= 0 kg");
    b.r = vector3(required(links[i], "r", w), w + ".r");
    const json& I = required(links[i], "I", w);
    if (!I.is_array() || I.size() != 3) fail(w + ".I", "must be a 3x3 array [[..], [..], [..]] (kg m^2)");
    for (int r = 0; r < 3; ++r) b.I.row(r) = vector3(I[r], w + ".I[" + std::to_string(r) + "]").transpose();
    b.Jm = number_or(links[i], "Jm", w, 0.0);
    b.G = number_or(links[i], "G", w, 1.0);
    b.B = number_or(links[i], "B", w, 0.0);
    bodies.push_back(b);
  }
  std::string name = "dh";
  if (j.contains("name")) {
    if (!j.at("name").is_string()) fail(where + ".name", "must be a string");
    name = j.at("name").get<std::string>();
  }
  RobotDescription d = dh_description(name, rows, bodies);
  d.source = where;
  if (j.contains("gravity")) d.gravity = vector3(j.at("gravity"), where + ".gravity");
  // validate() says "the body moved by joint 3 ("joint3"): inertia ..."; name the key instead.
  for (int i = 0; i < d.dof(); ++i) {
    RobotDescription one = d;
    one.joints = {d.joints[i]};
    one.bodies = {d.bodies[i]};
    auto err = validate(one);
    if (!err) continue;
    const std::size_t colon = err->find("): ");
    const std::string what = colon == std::string::npos ? *err : err->substr(colon + 3);
    const std::string w = where + ".links[" + std::to_string(i) + "]";
    if (what.rfind("inertia", 0) == 0) fail(w + ".I", what);
    if (what.rfind("mass", 0) == 0) fail(w + ".m", what);
    if (what.rfind("motor", 0) == 0) fail(w + ".Jm", what);
    if (what.rfind("gear", 0) == 0) fail(w + ".G", what);
    if (what.rfind("viscous", 0) == 0) fail(w + ".B", what);
    fail(w, what);
  }
  if (auto err = validate(d)) fail(where, *err);
  return d;
}

}  // namespace rrr
