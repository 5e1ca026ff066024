#pragma once
/// \file monotonic_clock.hpp
/// The clock of every fixed-step loop here (the control loop, the simulated
/// robot's servo): absolute deadlines on CLOCK_MONOTONIC, in ns.
/// Real-time safe (no allocation, no locks).

#include <time.h>

#include <cstdint>

namespace rrr {

inline constexpr std::int64_t kNsPerS = 1000000000;

/// Now on `clock`, ns.
inline std::int64_t now_ns(clockid_t clock) noexcept {
  timespec ts;
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

/// Sleeps until CLOCK_MONOTONIC reaches t (ns). A signal (EINTR) ends the
/// sleep early: the caller checks its stop flag next.
inline void sleep_until_ns(std::int64_t t) noexcept {
  timespec ts;
  ts.tv_sec = t / kNsPerS;
  ts.tv_nsec = t % kNsPerS;
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

}  // namespace rrr
