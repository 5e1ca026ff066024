#include "core/rrr_parameters.hpp"

#include <cmath>
#include <sstream>

namespace rrr {
namespace {

std::optional<std::string> check(const char* name, double value, bool allow_zero) {
  const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
  if (ok) return std::nullopt;
  std::ostringstream os;
  os << name << " must be finite and " << (allow_zero ? ">= 0" : "> 0") << " (got " << value << ")";
  return os.str();
}

}  // namespace

std::optional<std::string> validate(const RrrParameters& p) {
  const struct {
    const char* name;
    double value;
    bool allow_zero;
  } fields[] = {
      {"m1", p.m1, false}, {"m2", p.m2, false}, {"m3", p.m3, false},
      {"L1", p.L1, false}, {"L2", p.L2, false}, {"L3", p.L3, false},
      {"I1", p.I1, false}, {"I2", p.I2, false}, {"I3", p.I3, false},
      {"g", p.g, true},    {"b1", p.b1, true},  {"b2", p.b2, true},
      {"b3", p.b3, true},
  };
  for (const auto& f : fields) {
    if (auto err = check(f.name, f.value, f.allow_zero)) return err;
  }
  return std::nullopt;
}

}  // namespace rrr
