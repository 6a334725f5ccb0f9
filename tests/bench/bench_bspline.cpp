// Relaxed B-spline: the per-tick closest-point query (warm-started, as the
// guidance calls it at 1 kHz), the global query, arc-length evaluation, and
// building the curve from 200 waypoints (issue 5: <= 0.2 us per warm query,
// <= 50 us per build).

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "../../plugins/trajectory/relaxed_bspline/relaxed_bspline_curve.cpp"

namespace {

using vsnet::plugins::RelaxedBSplineCurve;
using V3 = Eigen::Vector3d;

// a planner-like path: a random walk with 2-6 cm legs, turning gently
std::vector<V3> waypoints(int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> leg(0.02, 0.06), u(-1.0, 1.0);
  std::vector<V3> b = {V3(0.3, 0.0, 0.4)};
  V3 dir(1, 0, 0);
  for (int i = 1; i < count; ++i) {
    dir = (dir + 0.6 * V3(u(rng), u(rng), u(rng))).normalized();
    b.push_back(b.back() + leg(rng) * dir);
  }
  return b;
}

// A tool moving along the curve at 0.15 m/s sampled at 1 kHz, a few mm off it.
std::vector<V3> tool_track(const RelaxedBSplineCurve& c) {
  std::vector<V3> track;
  const double step = 0.15e-3;  // [m] per tick
  for (double s = 0.0; s <= c.length(); s += step) {
    const double k = track.size();
    track.push_back(c.position(s) + 0.003 * V3(std::sin(0.01 * k), std::cos(0.013 * k), std::sin(0.007 * k)));
  }
  return track;
}

void BM_ClosestWarm(benchmark::State& state) {
  RelaxedBSplineCurve c;
  c.assign(waypoints(200));
  const auto track = tool_track(c);
  std::size_t i = 0;
  double s = 0.0;
  for (auto _ : state) {
    s = c.closest(track[i], s);
    benchmark::DoNotOptimize(s);
    if (++i == track.size()) {
      i = 0;
      s = 0.0;
    }
  }
  state.counters["ticks_per_lap"] = static_cast<double>(track.size());
}
BENCHMARK(BM_ClosestWarm);

void BM_ClosestGlobal(benchmark::State& state) {
  RelaxedBSplineCurve c;
  c.assign(waypoints(200));
  const auto track = tool_track(c);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.closest(track[i], std::nan("")));
    i = (i + 997) % track.size();
  }
}
BENCHMARK(BM_ClosestGlobal)->Unit(benchmark::kMicrosecond);

void BM_Position(benchmark::State& state) {
  RelaxedBSplineCurve c;
  c.assign(waypoints(200));
  double s = 0.0;
  const double step = 0.15e-3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.position(s));
    s += step;
    if (s > c.length()) s = 0.0;
  }
}
BENCHMARK(BM_Position);

void BM_Build(benchmark::State& state) {
  const auto b = waypoints(static_cast<int>(state.range(0)));
  RelaxedBSplineCurve c;
  for (auto _ : state) {
    c.assign(b);
    benchmark::DoNotOptimize(c.length());
  }
}
BENCHMARK(BM_Build)->Arg(200)->Arg(2000)->Unit(benchmark::kMicrosecond);

}  // namespace
