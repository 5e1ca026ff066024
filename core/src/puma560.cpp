#include "core/puma560.hpp"

#include <cmath>

namespace rrr {

Puma560Chain puma560_chain() noexcept {
  constexpr double kDeg = M_PI / 180.0;
  constexpr double kMm = 1e-3;
  const std::array<DhLink, 6> links{{
      {0.0 * kDeg, 0.0 * kMm, 0.0 * kMm, 0.0, JointType::kRevolute},
      {-90.0 * kDeg, 0.0 * kMm, 243.5 * kMm, 0.0, JointType::kRevolute},
      {0.0 * kDeg, 431.8 * kMm, -93.4 * kMm, 0.0, JointType::kRevolute},
      {90.0 * kDeg, -20.3 * kMm, 433.1 * kMm, 0.0, JointType::kRevolute},
      {-90.0 * kDeg, 0.0 * kMm, 0.0 * kMm, 0.0, JointType::kRevolute},
      {90.0 * kDeg, 0.0 * kMm, 0.0 * kMm, 0.0, JointType::kRevolute},
  }};
  return Puma560Chain(links, DhConvention::kModified);
}

}  // namespace rrr
