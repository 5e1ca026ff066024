#pragma once
// Test helper: an LCM message's bytes as its generated type encodes them
// (what a sender puts on the wire), checked to fill the buffer exactly.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

namespace rrr::test {

template <typename M>
std::vector<std::uint8_t> encode(const M& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  return buf;
}

}  // namespace rrr::test
