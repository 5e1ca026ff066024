#include "controller/limits.hpp"

#include <sstream>

namespace rrr {

std::optional<std::string> validate(const JointLimits& l) {
  const auto n = l.tau_max.size();
  if (n == 0 || l.q_min.size() != n || l.q_max.size() != n || l.qd_max.size() != n) {
    std::ostringstream os;
    os << "torque, q_min, q_max and qd_max must have one entry per joint (got " << n << ", " << l.q_min.size()
       << ", " << l.q_max.size() << ", " << l.qd_max.size() << ")";
    return os.str();
  }
  for (int i = 0; i < n; ++i) {
    std::ostringstream os;
    const int j = i + 1;
    if (!(std::isfinite(l.tau_max[i]) && l.tau_max[i] > 0)) {
      os << "torque[" << i << "] (joint " << j << ") must be finite and > 0 (got " << l.tau_max[i] << ")";
    } else if (l.q_min[i] == HUGE_VAL || l.q_max[i] == -HUGE_VAL || !(l.q_min[i] < l.q_max[i])) {
      // Infinite bounds are a continuous joint's (no position limit); NaN fails q_min < q_max.
      os << "q_min[" << i << "] < q_max[" << i << "] (joint " << j << ") must hold, q_min < +inf, q_max > -inf (got "
         << l.q_min[i] << ", " << l.q_max[i] << ")";
    } else if (!(std::isfinite(l.qd_max[i]) && l.qd_max[i] > 0)) {
      os << "qd_max[" << i << "] (joint " << j << ") must be finite and > 0 (got " << l.qd_max[i] << ")";
    } else {
      continue;
    }
    return os.str();
  }
  return std::nullopt;
}

}  // namespace rrr
