// The squared EDT at 100^3 and 256^3 on one and two threads, and OctoMap's
// DynamicEDT3D on the same grids when it is linked (VSNET_HAVE_DYNAMICEDT3D).
// Grids: $VSNET_EDT_GRID_DIR/grid_<n>.u8 (n^3 bytes, x fastest, nonzero =
// occupied; scripts/bench_edt.py writes them so scipy sees the same ones),
// else random boxes generated here. The `checksum` counter (sum of squared
// distances) lets the script check that every implementation agrees.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "vsnet/world/distance_field.h"

#ifdef VSNET_HAVE_DYNAMICEDT3D
#include <dynamicEDT3D/dynamicEDT3D.h>
#endif

namespace {

using vsnet::DistanceField;
using vsnet::VoxelGrid;

VoxelGrid make_grid(int n) {
  VoxelGrid g(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.02 * n), 0.02);
  if (const char* dir = std::getenv("VSNET_EDT_GRID_DIR")) {
    const std::string path = std::string(dir) + "/grid_" + std::to_string(n) + ".u8";
    std::ifstream file(path, std::ios::binary);
    if (!file.read(reinterpret_cast<char*>(g.data().data()), static_cast<std::streamsize>(g.size())))
      throw std::runtime_error(path + ": cannot read " + std::to_string(g.size()) + " bytes");
    return g;
  }
  // some 40 boxes of 2..20% of the edge, and the floor layer
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> pos(0, n - 1), len(n / 50 + 1, n / 5 + 1);
  for (int b = 0; b < 40; ++b) {
    const int x = pos(rng), y = pos(rng), z = pos(rng), lx = len(rng), ly = len(rng), lz = len(rng);
    for (int k = z; k < std::min(n, z + lz); ++k)
      for (int j = y; j < std::min(n, y + ly); ++j)
        for (int i = x; i < std::min(n, x + lx); ++i) g.set_occupied(i, j, k);
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.set_occupied(i, j, 0);
  return g;
}

const VoxelGrid& grid(int n) {
  static std::map<int, VoxelGrid> cache;  // benchmark-local, built once per size
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, make_grid(n)).first;
  return it->second;
}

void BM_Edt(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const VoxelGrid& g = grid(n);
  double checksum = 0;
  for (auto _ : state) {
    state.PauseTiming();
    VoxelGrid copy = g;  // the field takes its grid by value
    state.ResumeTiming();
    DistanceField f(std::move(copy), threads);
    benchmark::DoNotOptimize(f.squared_data().data());
    state.PauseTiming();
    std::int64_t sum = 0;  // integer: exact, and fast enough not to dominate the run
    for (std::int32_t v : f.squared_data()) sum += v;
    checksum = double(sum);
    state.ResumeTiming();
  }
  state.counters["checksum"] = checksum;
  state.counters["voxels"] = double(g.size());
}
BENCHMARK(BM_Edt)->Args({100, 1})->Args({100, 2})->Args({256, 1})->Args({256, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef VSNET_HAVE_DYNAMICEDT3D
void BM_DynamicEdt3d(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const VoxelGrid& g = grid(n);
  double checksum = 0;
  for (auto _ : state) {
    state.PauseTiming();
    // DynamicEDT3D takes (and frees) a bool*** indexed [x][y][z]
    bool*** map = new bool**[n];
    for (int i = 0; i < n; ++i) {
      map[i] = new bool*[n];
      for (int j = 0; j < n; ++j) {
        map[i][j] = new bool[n];
        for (int k = 0; k < n; ++k) map[i][j][k] = g.occupied(i, j, k);
      }
    }
    state.ResumeTiming();
    DynamicEDT3D edt(3 * n * n + 1);  // max squared distance: the whole grid
    edt.initializeMap(n, n, n, map);
    edt.update(false);  // squared cell distances only, like ours
    state.PauseTiming();
    checksum = 0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) checksum += edt.getSQCellDistance(i, j, k);
    state.ResumeTiming();
  }
  state.counters["checksum"] = checksum;
  state.counters["voxels"] = double(g.size());
}
BENCHMARK(BM_DynamicEdt3d)->Arg(100)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()
    ->Iterations(2);
#endif

}  // namespace
