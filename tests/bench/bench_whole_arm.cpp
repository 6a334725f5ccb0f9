// The whole-arm planner plugins (rrt_connect, and ompl: OMPL's RRTConnect on
// the same checker and goal sets, the field's standard library beside ours)
// on the suite under
// assets/scenarios/whole_arm/, called as the engine calls it: the engine's
// WorldQuery (the fast checker), the scenario's robot and task, from the
// scenario's start. One benchmark per scenario, a new seed every iteration
// (16 seeds, cycled); counters: the median and p90 (thread CPU time) of planning +
// simplification (IK goal set, RRT-Connect, shortcuts), the success rate and
// vs_peer, the median over the peer planner's 0.2 ms (issue 15).
//   build/bench/bench_whole_arm --benchmark_counters_tabular=true
//   build/bench/bench_whole_arm --benchmark_filter=ompl   (one planner)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "vsnet/common/thread_cpu_time.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"

#include "bench_percentiles.h"

namespace {

using namespace vsnet;

const PluginRegistry& registry() {
  static const PluginRegistry r(PluginRegistry::default_search_path());
  return r;
}

std::vector<std::string> suite() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(VSNET_SOURCE_DIR) + "/assets/scenarios/whole_arm"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// [us] this thread's CPU time: the machine is shared, and wall-clock medians
// there measure the load as much as the planner
double thread_cpu_us() { return 1e6 * thread_cpu_seconds(); }

// [us] the peer's median planning + simplification time (issue 15)
constexpr double kPeerMedianUs = 200.0;

void BM_PlannerPlugin(benchmark::State& state, const std::string& planner, const std::string& file) {
  const Scenario scenario = load_scenario(file, "whole_arm");
  Simulation sim(scenario, registry());  // the engine's world query and start state
  const Eigen::Isometry3d base = to_isometry(scenario.robot.base);
  const Frame tool{sim.model().link_index(scenario.robot.tool.parent),
                   to_isometry({scenario.robot.tool.xyz, scenario.robot.tool.rpy})};
  const RobotView robot{sim.model(), base, tool};
  const TaskConfig& task = scenario.tasks.front();
  TaskSpec spec;
  spec.goal = to_isometry(task.goal);
  spec.position_tolerance = task.tolerance.position;
  spec.orientation_tolerance = task.tolerance.orientation;
  if (task.goal_kind == TaskConfig::GoalKind::Joints)  // the joint goal (trap_elbow_joint_goal)
    spec.goal_q = Eigen::Map<const Eigen::VectorXd>(task.goal_q.data(), static_cast<Eigen::Index>(task.goal_q.size()));
  const Eigen::AlignedBox3d bounds;
  const PlannerInput input{sim.state().tool, sim.state().q, robot, spec, bounds, sim.world()};
  const LoadedPlugin& plugin = registry().find_plugin(PluginKind::Planner, planner);
  std::vector<PluginInstance<Planner>> planners;
  for (int seed = 1; seed <= 16; ++seed)
    planners.push_back(registry().create_planner(
        planner, make_params(*plugin.info, {{"seed", std::to_string(seed)}})));
  std::vector<double> times_us;
  long long solved = 0, waypoints = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    Path path;
    const double t0 = thread_cpu_us();
    const PlanStatus status = planners[k++ % planners.size()]->plan(input, path);
    times_us.push_back(thread_cpu_us() - t0);
    solved += status == PlanStatus::Ok;
    waypoints += static_cast<long long>(path.joint_waypoints.size());
    benchmark::DoNotOptimize(path);
  }
  bench::set_percentile_counters(state, times_us);
  const double n = static_cast<double>(times_us.size());
  state.counters["solved_pct"] = 100.0 * solved / n;
  state.counters["waypoints"] = waypoints / n;
  state.counters["vs_peer"] = times_us[times_us.size() / 2] / kPeerMedianUs;
}

const bool registered = [] {
  for (const std::string planner : {"rrt_connect", "ompl"})
    for (const std::string& file : suite())
      benchmark::RegisterBenchmark(("BM_Planner/" + planner + "/" + std::filesystem::path(file).stem().string()).c_str(),
                                   BM_PlannerPlugin, planner, file)
          ->Iterations(160)
          ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
