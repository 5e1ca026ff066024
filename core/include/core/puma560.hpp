#pragma once
/// \file puma560.hpp
/// The PUMA 560 arm, modified DH parameters after B. Armstrong (seed table,
/// given there in mm and degrees; stored here in m and rad):
///
///   i | alpha_{i-1} | a_{i-1} (mm) | d_i (mm)
///   1 |      0      |     0        |    0
///   2 |    -90      |     0        |  243.5
///   3 |      0      |   431.8      |  -93.4
///   4 |     90      |   -20.3      |  433.1
///   5 |    -90      |     0        |    0
///   6 |     90      |     0        |    0
///
/// All six joints revolute, no theta offsets.

#include "core/dh_chain.hpp"

namespace rrr {

using Puma560Chain = DhChain<6>;

/// The seed's PUMA 560 table as a modified-DH chain (SI units).
Puma560Chain puma560_chain() noexcept;

}  // namespace rrr
