#pragma once
/// \file solve_times.hpp
/// The nearest-rank percentile of a list of solve times (or any sample), as
/// the planner's reports give them (median p = 0.5, p99 = 0.99, max = 1):
/// the smallest value with at least a fraction p of the sample at or below
/// it. 0 for an empty sample. Off the real-time path (it sorts a copy).

#include <algorithm>
#include <cmath>
#include <vector>

namespace rrr::planner {

inline double nearest_rank_percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
}

}  // namespace rrr::planner
