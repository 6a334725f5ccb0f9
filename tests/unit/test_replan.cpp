// The engine's one replan (runner/replan.h), used by the GUI and Python:
// from the current q clamped into the limits, with the tasks not yet
// reached, and refused when that start is inside an obstacle.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/replan.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"

namespace {

using namespace vsnet;

const std::string kSource = VSNET_SOURCE_DIR;

const PluginRegistry& registry() {
  static const PluginRegistry r(PluginRegistry::default_search_path());
  return r;
}

TEST(Replan, ContinuesFromTheClampedPoseWithTheTasksNotYetReached) {
  const Scenario file = load_scenario(kSource + "/tests/scenarios_good/tasks.yaml");
  ASSERT_EQ(file.tasks.size(), 2u);
  Simulation first(file, registry());
  while (!first.done() && first.task_index() == 0) first.step(50);
  ASSERT_EQ(first.task_index(), 1u) << first.result().message;
  first.step(100);  // on the way to the second goal: moving, not at rest

  const ReplanStart next = replan_start(first, 0, file);
  EXPECT_EQ(next.first_task, 1u);
  ASSERT_EQ(next.scenario.tasks.size(), 1u);
  EXPECT_EQ(next.scenario.tasks[0].goal.xyz, file.tasks[1].goal.xyz);
  const auto& limits = first.model().limits();
  ASSERT_EQ(next.scenario.robot.initial_q.size(), limits.size());
  for (std::size_t i = 0; i < limits.size(); ++i)
    EXPECT_EQ(next.scenario.robot.initial_q[i],
              std::clamp(first.state().q[static_cast<Eigen::Index>(i)], limits[i].lower, limits[i].upper));

  // the new run starts there, at rest, and reaches the second goal
  Simulation second(next.scenario, registry());
  EXPECT_EQ(start_collision(second), "");
  EXPECT_LT((second.state().q - first.state().q).norm(), 1e-9);
  EXPECT_EQ(second.state().dq.norm(), 0.0);
  second.run_to_end();
  ASSERT_TRUE(second.result().success()) << second.result().message;

  // a replan of that replan counts its tasks from the file's first: none left
  EXPECT_THROW(replan_start(second, next.first_task, file), ReplanError);
  const ReplanStart again = replan_start(second, next.first_task, file, AfterLastTask::RepeatLast);
  EXPECT_EQ(again.first_task, 1u);
  EXPECT_EQ(again.scenario.tasks.size(), 1u);
}

TEST(Replan, AStartInsideAnObstacleIsRefusedNamingLinkAndObstacle) {
  const Scenario file = load_scenario(kSource + "/assets/scenarios/default.yaml");
  Simulation running(file, registry());
  running.step(300);
  // the side box (0.2 x 0.2 x 0.3 m) moved so that its centre is the tool
  // point, inside the hand: a start in collision by construction
  Scenario edited = file;
  const Eigen::Vector3d tool = running.state().tool.translation();
  edited.world.obstacles.at(0).pose.xyz = {tool.x(), tool.y(), tool.z()};
  const ReplanStart next = replan_start(running, 0, edited);
  Simulation fresh(next.scenario, registry());
  try {
    check_replan_start(fresh);
    FAIL() << "a start inside side_box was accepted";
  } catch (const ReplanError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("replan: the start pose is in collision: panda_", 0), 0u) << what;
    EXPECT_NE(what.find(" is inside side_box by "), std::string::npos) << what;
  }
  // the same replan in the unedited world is free
  Simulation free_start(replan_start(running, 0, file).scenario, registry());
  EXPECT_NO_THROW(check_replan_start(free_start));
}

}  // namespace
