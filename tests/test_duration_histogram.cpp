// DurationHistogram: percentiles within its stated 2 % of the exact order
// statistics, exact count, mean and maximum, merge equal to recording all.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "loop/duration_histogram.hpp"

using rrr::DurationHistogram;

namespace {

// The exact p-th percentile by sorting (nearest rank), independent of the bins.
double exact_percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

}  // namespace

TEST_CASE("percentiles are within 2 % of the exact ones over six decades", "[histogram]") {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> d(std::log(50e3), 1.5);  // ~50 us median, long tail
  std::vector<double> v;
  DurationHistogram h;
  for (int i = 0; i < 200000; ++i) {
    const double x = d(rng);
    v.push_back(x);
    h.record(x);
  }
  for (double p : {1.0, 50.0, 90.0, 99.0, 99.9, 99.99}) {
    const double exact = exact_percentile(v, p);
    INFO("p" << p << ": histogram " << h.percentile_ns(p) << " ns, exact " << exact << " ns");
    // The histogram returns its bin's upper edge: never below, at most 2 % above.
    CHECK(h.percentile_ns(p) >= exact * (1 - 1e-12));
    CHECK(h.percentile_ns(p) <= exact * 1.02 * (1 + 1e-12));
  }
  CHECK(h.count() == v.size());
  CHECK(h.max_ns() == *std::max_element(v.begin(), v.end()));
  double sum = 0;
  for (double x : v) sum += x;
  CHECK(h.mean_ns() == Approx(sum / static_cast<double>(v.size())).epsilon(1e-12));
  CHECK(h.percentile_ns(100) == h.max_ns());
}

TEST_CASE("merging two histograms equals recording every sample in one", "[histogram]") {
  DurationHistogram a, b, all;
  for (int i = 1; i <= 1000; ++i) {
    const double x = 37.0 * i * i;
    (i % 3 ? a : b).record(x);
    all.record(x);
  }
  a.merge(b);
  CHECK(a.count() == all.count());
  CHECK(a.max_ns() == all.max_ns());
  for (double p : {10.0, 50.0, 99.0}) CHECK(a.percentile_ns(p) == all.percentile_ns(p));
}

TEST_CASE("empty, zero, negative, NaN and huge durations are handled", "[histogram]") {
  DurationHistogram h;
  CHECK(h.count() == 0);
  CHECK(h.percentile_ns(50) == 0.0);
  CHECK(h.mean_ns() == 0.0);
  h.record(0.0);
  h.record(-5.0);
  h.record(std::nan(""));
  CHECK(h.count() == 3);
  CHECK(h.max_ns() == 0.0);
  h.record(1e15);  // beyond the last bin: counted there, max exact
  CHECK(h.max_ns() == 1e15);
  CHECK(h.percentile_ns(100) == 1e15);
}

TEST_CASE("a percentile's range is its 2 % bin: it holds the exact value and tells apart only what the bins do",
          "[histogram]") {
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> d(std::log(50e3), 1.5);
  std::vector<double> v;
  DurationHistogram h;
  for (int i = 0; i < 100000; ++i) {
    v.push_back(d(rng));
    h.record(v.back());
  }
  for (double p : {1.0, 50.0, 99.0, 99.9}) {
    const DurationHistogram::Range r = h.percentile_range_ns(p);
    const double exact = exact_percentile(v, p);
    INFO("p" << p << ": [" << r.lo << ", " << r.hi << "] ns, exact " << exact << " ns");
    CHECK(r.lo <= exact * (1 + 1e-12));
    CHECK(r.hi >= exact * (1 - 1e-12));
    CHECK(r.hi / r.lo == Approx(1.02).epsilon(1e-9));  // 2 % wide: the precision to print
    CHECK(r.hi == h.percentile_ns(p));
  }
  // Two sets of durations 1 % apart, 59.0 and 59.6 us, both in bin k = 439:
  // [10 ns 1.02^438, 10 ns 1.02^439) = [58.46, 59.63) us (computed by hand with
  // a calculator; 59.63 us is the "p50 59.63" of both wake latency and
  // compute). One range for both: the bins cannot tell them apart.
  DurationHistogram a, b;
  for (int i = 0; i < 100; ++i) {
    a.record(59000.0);
    b.record(59600.0);
  }
  CHECK(a.percentile_range_ns(50).lo == b.percentile_range_ns(50).lo);
  CHECK(a.percentile_range_ns(50).lo == Approx(10.0 * std::pow(1.02, 438)).epsilon(1e-12));
  // The range is clamped to the exact maximum: a single value's bin ends at it.
  CHECK(a.percentile_range_ns(50).hi == 59000.0);
  CHECK(b.percentile_range_ns(50).hi == 59600.0);
  DurationHistogram c;  // unclamped: the bin's own upper edge
  c.record(59000.0);
  c.record(70000.0);
  CHECK(c.percentile_range_ns(50).hi == Approx(59631.4546).epsilon(1e-8));
  // Beyond the last bin's lower edge (10 ns 1.02^1098, about 28 s): up to the exact maximum.
  DurationHistogram big;
  big.record(1e15);
  CHECK(big.percentile_range_ns(50).lo == Approx(10.0 * std::pow(1.02, DurationHistogram::kBins - 2)));
  CHECK(big.percentile_range_ns(50).lo > 27e9);
  CHECK(big.percentile_range_ns(50).hi == 1e15);
  DurationHistogram empty;
  CHECK(empty.percentile_range_ns(50).lo == 0.0);
  CHECK(empty.percentile_range_ns(50).hi == 0.0);
}

TEST_CASE("every duration lands in the bin whose range holds it, at both edges of every bin", "[histogram]") {
  // Bin b >= 1 is [10 ns 1.02^(b-1), 10 ns 1.02^b) by definition (the header's
  // comment); record() finds it without a logarithm, so check it at each
  // bin's lower edge, just below its upper edge and in its geometric middle.
  long wrong = 0;
  for (int b = 1; b < DurationHistogram::kBins - 1; ++b) {
    const double lo = 10.0 * std::pow(1.02, b - 1), hi = 10.0 * std::pow(1.02, b);
    for (double x : {lo, std::nextafter(hi, 0.0), std::sqrt(lo * hi)}) {
      if (x <= 10.0) continue;  // 10 ns itself is in bin 0, [0, 10 ns]
      DurationHistogram h;
      h.record(x);
      const DurationHistogram::Range r = h.percentile_range_ns(50);
      if (r.lo != lo) {
        ++wrong;
        INFO("bin " << b << ": " << x << " ns reported in [" << r.lo << ", " << r.hi << "]");
        CHECK(r.lo == lo);
      }
    }
  }
  CHECK(wrong == 0);
  DurationHistogram ten;
  ten.record(10.0);
  CHECK(ten.percentile_range_ns(50).lo == 0.0);
  DurationHistogram inf;  // an infinite duration goes to the last bin, not to an overflowed index
  inf.record(std::numeric_limits<double>::infinity());
  CHECK(inf.percentile_range_ns(50).lo == Approx(10.0 * std::pow(1.02, DurationHistogram::kBins - 2)));
}
