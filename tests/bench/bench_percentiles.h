#pragma once
// The planners' benchmarks report the spread of their per-iteration times,
// not only Google Benchmark's mean: the counters median_us and p90_us.
#include <algorithm>
#include <cstddef>
#include <vector>

#include <benchmark/benchmark.h>

namespace bench {

/// Sets state.counters median_us and p90_us from the iterations' times [us]
/// (sorted in place; at least one).
inline void set_percentile_counters(benchmark::State& state, std::vector<double>& times_us) {
  std::sort(times_us.begin(), times_us.end());
  const double n = static_cast<double>(times_us.size());
  state.counters["median_us"] = times_us[times_us.size() / 2];
  state.counters["p90_us"] = times_us[static_cast<std::size_t>(0.9 * (n - 1))];
}

}  // namespace bench
