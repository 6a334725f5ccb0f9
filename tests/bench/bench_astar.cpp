// edt_astar on the thesis's chapter 5 cell (thesis/5_1_2_obstacles.yaml: ground, pallet,
// control box, robot base, two boxes, a pole) at 2 cm over 2 x 2 x 1.3 m:
// a cross-workspace query and the 5.1.2 task, admissible (c = K / v_max)
// and weighted; counters: expanded nodes, path cost [s], waypoints.

#include <benchmark/benchmark.h>

#include "../unit/stage_harness.h"

#include "../../plugins/planner/edt_astar/edt_astar.cpp"  // the plugin's class, without dlopen
#include "vsnet/model/robot_model.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/world_setup.h"

namespace {

using namespace vsnet;

const DistanceField& thesis_field() {
  static const DistanceField field = [] {
    const Scenario s = load_scenario(VSNET_SOURCE_DIR "/assets/scenarios/thesis/5_1_2_obstacles.yaml");
    return build_distance_field(s, build_obstacles(s));
  }();
  return field;
}

Params params(const PluginInfo& info, const std::string& c, const std::string& heuristic) {
  return make_params(info, {{"c", c}, {"heuristic", heuristic}});
}

void run(benchmark::State& state, const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  const DistanceField& field = thesis_field();
  static const std::string cs[] = {"6.6666666666666667", "10", "20"};
  static const std::string hs[] = {"octile", "euclidean"};
  plugins::EdtAstar planner(params(plugins::kInfo, cs[state.range(0)], hs[state.range(1)]));
  test::PlannerCase input;
  input.field = &field;
  input.start_tool.translation() = start;
  input.task.goal = make_pose(goal, {3.14159, 0, 0});
  input.task.approach_distance = 0.1;
  Path path;
  for (auto _ : state) {
    if (test::plan(planner, input, path) != PlanStatus::Ok) state.SkipWithError(planner.reason().c_str());
  }
  state.counters["expanded"] = double(planner.expanded());
  state.counters["cost_s"] = planner.cost();
  state.counters["waypoints"] = double(path.waypoints.size());
}

// c index (K/v_max, 1.5x, 3x), heuristic index (octile, euclidean)
void BM_AstarCrossWorkspace(benchmark::State& state) {
  // behind-left of the robot to front-right over the pallet, around the base
  run(state, Eigen::Vector3d(-0.7, 0.7, 0.3), Eigen::Vector3d(0.7, -0.6, 0.45));
}
BENCHMARK(BM_AstarCrossWorkspace)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({2, 0})
    ->Unit(benchmark::kMillisecond);

void BM_AstarCrossHard(benchmark::State& state) {
  // low in the far corner behind the control box to between the two boxes on
  // the pallet: the path climbs the pallet's edge and threads the clutter
  run(state, Eigen::Vector3d(-0.85, -0.85, 0.12), Eigen::Vector3d(0.66, -0.26, 0.33));
}
BENCHMARK(BM_AstarCrossHard)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({2, 0})
    ->Unit(benchmark::kMillisecond);

void BM_AstarThesis512(benchmark::State& state) {
  run(state, Eigen::Vector3d(0.3069, 0.0, 0.4869), Eigen::Vector3d(0.45, -0.40, 0.30));
}
BENCHMARK(BM_AstarThesis512)->Args({0, 0})->Args({0, 1})->Unit(benchmark::kMillisecond);

void BM_MapAndEdtThesisCell(benchmark::State& state) {
  const Scenario s = load_scenario(VSNET_SOURCE_DIR "/assets/scenarios/thesis/5_1_2_obstacles.yaml");
  const auto obstacles = build_obstacles(s);
  for (auto _ : state) benchmark::DoNotOptimize(build_distance_field(s, obstacles).squared_data().data());
}
BENCHMARK(BM_MapAndEdtThesisCell)->Unit(benchmark::kMillisecond);

}  // namespace
