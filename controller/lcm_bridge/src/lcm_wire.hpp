#pragma once
// Big-endian reads of LCM's wire format (integers are big-endian): the
// decoders read a message's header (fingerprint, seq, array counts) before
// decoding the rest, so a huge count costs nothing.
#include <cstdint>

namespace rrr::lcm_wire {

inline std::int64_t be64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<std::int64_t>(v);
}

inline std::int32_t be32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | p[i];
  return static_cast<std::int32_t>(v);
}

}  // namespace rrr::lcm_wire
