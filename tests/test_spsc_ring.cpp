// The lock-free SPSC ring: order, capacity, never blocking; the threaded
// case is what ThreadSanitizer checks (tests label "tsan").
#include <catch2/catch.hpp>
#include <thread>

#include "loop/spsc_ring.hpp"

using rrr::SpscRing;

TEST_CASE("capacity rounds up to a power of two and a full ring refuses", "[ring]") {
  SpscRing<int> ring(5);
  CHECK(ring.capacity() == 8);
  for (int i = 0; i < 8; ++i) CHECK(ring.try_push(i));
  CHECK_FALSE(ring.try_push(99));
  CHECK(ring.try_claim() == nullptr);
  int v = -1;
  CHECK(ring.try_pop(v));
  CHECK(v == 0);
  CHECK(ring.try_push(8));
}

TEST_CASE("claim and commit publish in place", "[ring]") {
  SpscRing<long> ring(4);
  long* slot = ring.try_claim();
  REQUIRE(slot != nullptr);
  *slot = 42;
  long v = 0;
  CHECK_FALSE(ring.try_pop(v));  // not visible before commit
  ring.commit();
  CHECK(ring.try_pop(v));
  CHECK(v == 42);
}

TEST_CASE("front and release read in place, in order, and free the slot only on release", "[ring]") {
  SpscRing<long> ring(2);
  CHECK(ring.try_front() == nullptr);  // empty
  REQUIRE(ring.try_push(1));
  REQUIRE(ring.try_push(2));
  CHECK_FALSE(ring.try_push(3));  // full
  const long* a = ring.try_front();
  REQUIRE(a != nullptr);
  CHECK(*a == 1);
  CHECK(ring.try_front() == a);  // the same slot until released
  CHECK_FALSE(ring.try_push(3));  // still full: reading frees nothing
  ring.release();
  REQUIRE(ring.try_push(3));  // wraps into the released slot
  long v = 0;
  REQUIRE(ring.try_pop(v));
  CHECK(v == 2);
  const long* c = ring.try_front();
  REQUIRE(c != nullptr);
  CHECK(*c == 3);
  ring.release();
  CHECK(ring.try_front() == nullptr);
}

TEST_CASE("a producer and a consumer thread pass a million values in order", "[ring][threads]") {
  SpscRing<long> ring(256);
  constexpr long kN = 1000000;
  long dropped = 0;
  std::thread producer([&] {
    for (long i = 0; i < kN; ++i) {
      while (!ring.try_push(i)) ++dropped;  // count refusals, retry (a real-time producer would drop)
    }
  });
  long expected = 0, bad = 0;
  while (expected < kN) {
    long v;
    if (ring.try_pop(v)) {
      if (v != expected) ++bad;
      ++expected;
    }
  }
  producer.join();
  CHECK(bad == 0);
  CHECK(expected == kN);
  CHECK(ring.size() == 0);
}
