#pragma once
// Benchmark helpers: repeated timing with median/min/max, a sink the
// optimiser cannot remove.
#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <vector>

namespace rrr::bench {

struct Stats {
  double median = 0, min = 0, max = 0;
  nlohmann::json json() const { return {{"median", median}, {"min", min}, {"max", max}}; }
};

inline Stats stats_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

template <typename T>
inline void do_not_optimize(const T& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

/// Runs `body(i)` n times per repeat; returns ns per call over the repeats.
template <typename F>
Stats time_ns_per_call(int repeats, long n, F&& body) {
  std::vector<double> out;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < n; ++i) body(i);
    const auto t1 = std::chrono::steady_clock::now();
    out.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n));
  }
  return stats_of(out);
}

}  // namespace rrr::bench
