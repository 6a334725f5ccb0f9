// The map of a run, piece by piece: the occupancy grid (allocation +
// rasterisation of every shape, the base column, the ground), the exact EDT
// on one and two threads, and both together as `vsnet run` builds them
// (build_distance_field, what timing.edt_ms measures).
//
// Scenes: every *.yaml in $VSNET_MAP_SCENES (e.g. scripts/random_clutter
// --scenes-only output), else the default scenario and the thesis cell; one
// benchmark per scene, the argument is the scene's index (names in the log).
// With $VSNET_MAP_GRID_OUT set, each scene's occupancy is written there as
// <index>.u8 (uint8, x fastest, then y, then z; the floor layer the EDT adds
// under the grid is NOT included) and <index>.txt ("nx ny nz floor_occupied
// scene_path"), for scripts/bench_real_runs's scipy comparison.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/world/occupancy.h"

namespace {

using namespace vsnet;

struct Scene {
  std::string path;
  Scenario scenario;
  std::vector<Obstacle> obstacles;
};

std::vector<std::string> scene_paths() {
  std::vector<std::string> paths;
  if (const char* dir = std::getenv("VSNET_MAP_SCENES"); dir != nullptr && *dir != '\0') {
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".yaml") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
  } else {
    paths = {VSNET_SOURCE_DIR "/assets/scenarios/default.yaml",
             VSNET_SOURCE_DIR "/assets/scenarios/thesis/5_1_2_obstacles.yaml"};
  }
  return paths;
}

const std::vector<Scene>& scenes() {
  static const std::vector<Scene> all = [] {
    std::vector<Scene> out;
    for (const std::string& p : scene_paths()) {
      Scene s{p, load_scenario(p), {}};
      s.obstacles = build_obstacles(s.scenario);
      out.push_back(std::move(s));
    }
    const char* dump = std::getenv("VSNET_MAP_GRID_OUT");
    for (std::size_t i = 0; dump != nullptr && *dump != '\0' && i < out.size(); ++i) {
      const VoxelGrid grid = build_occupancy_grid(out[i].scenario, out[i].obstacles);
      const std::string base = std::string(dump) + "/" + std::to_string(i);
      std::ofstream(base + ".u8", std::ios::binary)
          .write(reinterpret_cast<const char*>(grid.data().data()), std::streamsize(grid.data().size()));
      std::ofstream(base + ".txt") << grid.dims().x() << " " << grid.dims().y() << " " << grid.dims().z() << " "
                                   << int(grid.floor_occupied()) << " " << out[i].path << "\n";
    }
    for (std::size_t i = 0; i < out.size(); ++i) std::fprintf(stderr, "scene %zu: %s\n", i, out[i].path.c_str());
    return out;
  }();
  return all;
}

void scene_args(benchmark::internal::Benchmark* b) {
  for (std::size_t i = 0; i < scenes().size(); ++i) b->Arg(static_cast<int>(i));
}

void counters(benchmark::State& state, const VoxelGrid& grid) {
  state.counters["voxels"] = double(grid.size());
  state.counters["occupied"] = double(grid.count_occupied());
}

void BM_Occupancy(benchmark::State& state) {
  const Scene& s = scenes()[state.range(0)];
  for (auto _ : state) benchmark::DoNotOptimize(build_occupancy_grid(s.scenario, s.obstacles).data().data());
  counters(state, build_occupancy_grid(s.scenario, s.obstacles));
}
BENCHMARK(BM_Occupancy)->Apply(scene_args)->Unit(benchmark::kMillisecond);

// the transform alone, on a copy of the grid made outside the timing
void BM_Edt(benchmark::State& state) {
  const Scene& s = scenes()[state.range(0)];
  const VoxelGrid grid = build_occupancy_grid(s.scenario, s.obstacles);
  const int threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    state.PauseTiming();
    VoxelGrid copy = grid;
    state.ResumeTiming();
    benchmark::DoNotOptimize(DistanceField(std::move(copy), threads).squared_data().data());
  }
  counters(state, grid);
}
BENCHMARK(BM_Edt)->Apply([](benchmark::internal::Benchmark* b) {
  for (std::size_t i = 0; i < scenes().size(); ++i) b->Args({static_cast<int>(i), 1})->Args({static_cast<int>(i), 2});
})->Unit(benchmark::kMillisecond);

// what the runner calls: grid, rasterisation and transform
void BM_MapAndEdt(benchmark::State& state) {
  const Scene& s = scenes()[state.range(0)];
  for (auto _ : state) benchmark::DoNotOptimize(build_distance_field(s.scenario, s.obstacles).squared_data().data());
  counters(state, build_occupancy_grid(s.scenario, s.obstacles));
}
BENCHMARK(BM_MapAndEdt)->Apply(scene_args)->Unit(benchmark::kMillisecond);

}  // namespace
