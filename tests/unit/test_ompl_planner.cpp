// The `ompl` planner plugin (OMPL's geometric planners on vsnet's whole-arm
// checker) as the engine calls it, against independent checks:
//  - on every scene of assets/scenarios/whole_arm/ (the `ompl` variant) it
//    plans, like rrt_connect, and every edge of its joint path, sampled every
//    2 mrad, keeps goal_margin under the clearance monitor's exact capsule
//    distances and under a scalar-kernel checker (ground, self pairs);
//  - other OMPL planners by name on a shelf scene, the same checks;
//  - a start in collision refused with the pair named, a budget too small
//    named; the same seed gives the same path;
//  - no planner's data left allocated after a plan (LazyPRM's roadmap).
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "vsnet/planning/arm_checker.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/sim/monitors.h"
#include "whole_arm_suite.h"

namespace {

using namespace vsnet;
namespace fs = std::filesystem;

using namespace whole_arm_suite;  // kSuite, registry(), suite(), stem()
constexpr double kGoalMargin = 0.002;  // [m] the plugins' default goal_margin: the least any configuration keeps

// Every edge sampled every 2 mrad: the monitor's exact obstacle distance and
// a scalar-kernel checker (obstacles, ground, self pairs) keep the margin.
void expect_path_free(const Simulation& sim, const std::vector<Eigen::VectorXd>& path, double margin) {
  const Eigen::Isometry3d base = to_isometry(sim.scenario().robot.base);
  ClearanceMonitor monitor(sim.model(), base, sim.obstacles());
  planning::CheckerOptions scalar;
  scalar.kernel = "scalar";
  planning::ArmChecker checker(sim.model(), base, sim.obstacles(), scalar);
  for (std::size_t e = 1; e < path.size(); ++e) {
    const int samples = std::max(2, static_cast<int>((path[e] - path[e - 1]).norm() / 0.002));
    for (int k = 0; k <= samples; ++k) {
      const Eigen::VectorXd q = path[e - 1] + (static_cast<double>(k) / samples) * (path[e] - path[e - 1]);
      ASSERT_GE(monitor.update(sim.model().forward_kinematics(q)).distance, margin - 1e-9) << "edge " << e;
      ASSERT_TRUE(checker.config_free(q, margin - 1e-9)) << "edge " << e << ": " << checker.closest_pair(q);
    }
  }
}

class OmplSuite : public ::testing::TestWithParam<std::string> {};

TEST_P(OmplSuite, PlansWhereRrtConnectPlansOnCertifiedEdges) {
  const Scenario ours = load_scenario(GetParam(), "whole_arm");
  Simulation reference(ours, registry());
  ASSERT_TRUE(reference.plan()) << reference.result().message;

  const Scenario scenario = load_scenario(GetParam(), "ompl");
  ASSERT_EQ(scenario.pipeline.planner.plugin, "ompl");
  Simulation sim(scenario, registry());
  ASSERT_TRUE(sim.plan()) << sim.result().message;
  const std::vector<Eigen::VectorXd>& path = sim.path().joint_waypoints;
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ((path.front() - sim.state().q).norm(), 0.0) << "the path starts at the measured configuration";
  expect_path_free(sim, path, kGoalMargin);
}

INSTANTIATE_TEST_SUITE_P(Suite, OmplSuite, ::testing::ValuesIn(suite()), stem);

// A scene of the suite with the ompl planner and the planner's parameters set.
Scenario suite_scene(const std::string& name, const std::vector<std::string>& sets) {
  return load_scenario(kSuite + "/" + name + ".yaml", "ompl", sets);
}

// A shelf board above the goal, the tool pointing down under it.
Scenario shelf_with(const std::string& planner_params, const std::string& extra_obstacle = "") {
  const std::string text =
      "name: probe\nrobot: {initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]}\n"
      "world:\n  ground: true\n  obstacles:\n"
      "    - {name: shelf_top, box: [0.3, 0.8, 0.02], pose: {xyz: [0.6, 0.0, 0.45]}}\n" +
      extra_obstacle +
      "task: {goal: {xyz: [0.55, -0.1, 0.3], rpy: [3.14159265, 0, 0]}}\n"
      "pipeline:\n  planner: {plugin: ompl, params: " + planner_params + "}\n  trajectory: {plugin: joint_profile}\n"
      "  guidance: {plugin: joint_track}\n  controller: {plugin: qp_soft}\n";
  return parse_scenario(text, kSuite + "/probe.yaml");
}

TEST(OmplPlanner, OtherPlannersByNameGiveCertifiedPaths) {
  // the elbow trap: a straight joint motion hits the ball
  for (const std::string planner : {"RRT", "KPIECE1", "BITstar", "LazyPRM", "EST"}) {
    SCOPED_TRACE(planner);
    Simulation sim(suite_scene("trap_elbow", {"pipeline.planner.params.planner=" + planner}), registry());
    ASSERT_TRUE(sim.plan()) << sim.result().message;
    expect_path_free(sim, sim.path().joint_waypoints, kGoalMargin);
  }
}

// LazyPRM's destructor (OMPL 1.5.2) frees nothing of its roadmap; the
// plugin clears every planner before it goes. Measured here with glibc's
// heap statistics (the sanitized build's LSan catches it on its own, and its
// allocator is not glibc's): after a first plan has made the one-time
// allocations, two more plans leave the heap as it was, within 32 KB, where a
// roadmap left behind is some 180 KB a plan.
#if !defined(__SANITIZE_ADDRESS__)
TEST(OmplPlanner, APlanLeavesNoRoadmapAllocated) {
  const Scenario scenario = suite_scene("trap_elbow", {"pipeline.planner.params.planner=LazyPRM"});
  const auto plan_once = [&] {
    Simulation sim(scenario, registry());
    ASSERT_TRUE(sim.plan()) << sim.result().message;
  };
  plan_once();
  const long long before = static_cast<long long>(mallinfo2().uordblks);
  plan_once();
  plan_once();
  const long long grown = static_cast<long long>(mallinfo2().uordblks) - before;
  EXPECT_LT(grown, 32 * 1024) << "bytes still allocated after two LazyPRM plans";
}
#endif

TEST(OmplPlanner, ABudgetTooSmallIsNamed) {
  // the cage needs a search (no IK goal is a straight motion away); one iteration is not enough
  Simulation sim(suite_scene("cage", {"pipeline.planner.params.max_iterations=1"}), registry());
  EXPECT_FALSE(sim.plan());
  EXPECT_EQ(sim.result().status, RunStatus::PlanningFailed);
  EXPECT_NE(sim.result().message.find("no path within 1 iterations (OMPL RRTConnect"), std::string::npos)
      << sim.result().message;
}

TEST(OmplPlanner, AnUnknownPlannerIsRefused) {
  EXPECT_ANY_THROW(Simulation(shelf_with("{planner: RRTsharpest}"), registry()));
}

TEST(OmplPlanner, AStartInCollisionIsNamed) {
  // a block through the ready pose's forearm
  Simulation sim(shelf_with("{}", "    - {name: block, box: [0.2, 0.2, 0.2], pose: {xyz: [0.3, 0.0, 0.5]}}\n"),
                 registry());
  EXPECT_FALSE(sim.plan());
  EXPECT_EQ(sim.result().status, RunStatus::PlanningFailed);
  EXPECT_NE(sim.result().message.find("start in collision: panda_"), std::string::npos) << sim.result().message;
  EXPECT_NE(sim.result().message.find("/ block"), std::string::npos) << sim.result().message;
}

TEST(OmplPlanner, TheSameSeedGivesTheSamePath) {
  for (const std::string seed : {"3", "11"}) {
    const std::vector<std::string> sets = {"pipeline.planner.params.seed=" + seed};
    Simulation first(suite_scene("cage", sets), registry()), second(suite_scene("cage", sets), registry());
    ASSERT_TRUE(first.plan()) << first.result().message;
    ASSERT_TRUE(second.plan()) << second.result().message;
    const std::vector<Eigen::VectorXd>&a = first.path().joint_waypoints, &b = second.path().joint_waypoints;
    ASSERT_EQ(a.size(), b.size()) << "seed " << seed;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "seed " << seed << " waypoint " << i;
  }
}

}  // namespace
