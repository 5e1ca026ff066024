#pragma once
/// \file duration_histogram.hpp
/// Fixed-size log-spaced histogram of durations (ns) for percentiles without
/// storing every sample: bins grow by 2 % from 10 ns to beyond 10 s, so a
/// percentile is known to the width of its bin, 2 %, and no better: print it
/// as the bin's range (percentile_range_ns) or to two or three significant
/// digits, never as if exact. The maximum, count and mean are exact.
/// record() is real-time safe.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace rrr {

class DurationHistogram {
 public:
  static constexpr int kBins = 1100;
  static constexpr double kFirstNs = 10.0;
  static constexpr double kRatio = 1.02;

  void record(double ns) noexcept {
    if (!(ns >= 0)) ns = 0;  // NaN or negative (clock never goes back, but be safe)
    int bin = 0;
    if (ns > kFirstNs) bin = bin_above_first(ns);
    ++bins_[bin];
    ++count_;
    sum_ += ns;
    if (ns > max_) max_ = ns;
  }

  /// Adds another histogram's samples (for runs measured in several rounds).
  void merge(const DurationHistogram& o) noexcept {
    for (int b = 0; b < kBins; ++b) bins_[b] += o.bins_[b];
    count_ += o.count_;
    sum_ += o.sum_;
    if (o.max_ > max_) max_ = o.max_;
  }

  std::uint64_t count() const noexcept { return count_; }
  double max_ns() const noexcept { return max_; }
  double mean_ns() const noexcept { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }

  /// The p-th percentile (0 < p <= 100), ns: the upper edge of the bin that
  /// holds it, never above the exact maximum (and the maximum itself for
  /// durations beyond the last bin, about 28 s).
  double percentile_ns(double p) const noexcept { return percentile_range_ns(p).hi; }

  /// The bin holding the p-th percentile (nearest rank), ns: lo <= percentile
  /// <= hi. Bin 0 is [0, 10 ns]; bin b >= 1 is [10 ns 1.02^(b-1), 10 ns 1.02^b),
  /// so hi / lo = 1.02, hi clamped to the exact maximum; the last bin (from
  /// about 28 s) has no upper edge: hi is the maximum. Two percentiles in one
  /// bin are indistinguishable: equal ranges, not equal durations.
  struct Range {
    double lo = 0.0;
    double hi = 0.0;
  };
  Range percentile_range_ns(double p) const noexcept {
    if (count_ == 0) return {};
    const double target = std::ceil(p / 100.0 * static_cast<double>(count_));
    std::uint64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += bins_[b];
      if (static_cast<double>(seen) >= target) {
        const double lower = b == 0 ? 0.0 : kEdges[b - 1];
        if (b == kBins - 1) return {lower, max_};  // no upper edge of its own
        const double upper = kEdges[b];
        return {lower, upper < max_ ? upper : max_};
      }
    }
    return {max_, max_};
  }

 private:
  // kEdges[b] = 10 ns 1.02^b, the upper edge of bin b (b < kBins - 1).
  static std::array<double, kBins> edges() noexcept {
    std::array<double, kBins> e{};
    for (int b = 0; b < kBins; ++b) e[b] = kFirstNs * std::pow(kRatio, b);
    return e;
  }
  static inline const std::array<double, kBins> kEdges = edges();

  // The bin b >= 1 with kEdges[b - 1] <= ns < kEdges[b] (ns > 10 ns), without
  // std::log: b from log2(ns / 10 ns) = e + log2(1 + t) - log2(10) with ns =
  // 2^e (1 + t), 0 <= t < 1, log2(1 + t) ~ t (1.3466 - 0.3466 t) (its error at
  // most 0.0077, 0.27 of a bin's 0.0286: the estimate is the bin or a
  // neighbour), then set exactly by the edges, one step either way.
  static int bin_above_first(double ns) noexcept {
    static constexpr double kInvLog2Ratio = 35.0027887811465;  // 1 / log2(1.02)
    static constexpr double kLog2First = 3.321928094887362;    // log2(10)
    std::uint64_t bits;
    std::memcpy(&bits, &ns, sizeof bits);
    const int e = static_cast<int>(bits >> 52) - 1023;  // ns > 10: positive, normal or infinite
    bits = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1023} << 52);
    double m;
    std::memcpy(&m, &bits, sizeof m);  // 1 <= m < 2
    const double t = m - 1.0;
    int b = 1 + static_cast<int>((e - kLog2First + t * (1.3466 - 0.3466 * t)) * kInvLog2Ratio);
    if (b > kBins - 1) b = kBins - 1;
    b -= ns < kEdges[b - 1];
    b += ns >= kEdges[b];
    return b < kBins - 1 ? b : kBins - 1;
  }
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double max_ = 0.0;
};

}  // namespace rrr
