// check_against_robot(): initial_q's length and joint limits, and the tool's
// parent link, against the bundled Panda; messages point at the scenario.

#include <gtest/gtest.h>

#include "error_text.h"

#include "vsnet/model/robot_model.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {
namespace {

const std::string kReady = "[0, -0.785, 0, -2.356, 0, 1.571, 0.785]";

std::string scenario(const std::string& q, const std::string& tool = "") {
  return "name: s\n"
         "robot:\n"
         "  initial_q: " + q + "\n" + tool +
         "task: {goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}}\n";
}

std::string check_error(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  const Scenario s = parse_scenario(yaml, "s.yaml", "", sets);
  const RobotModel robot = RobotModel::load_urdf(s.robot.urdf);
  return test::error_text<ScenarioError>([&] { check_against_robot(s, robot); });
}

TEST(ScenarioRobot, ReadyPoseOfThePandaPasses) {
  EXPECT_EQ(check_error(scenario(kReady)), "(no error)");
  EXPECT_EQ(check_error(scenario(kReady, "  tool: {parent: panda_hand, xyz: [0, 0, 0.1]}\n")),
            "(no error)");
}

TEST(ScenarioRobot, WrongLengthPointsAtInitialQ) {
  EXPECT_EQ(check_error(scenario("[0, 0, 0, -1.5, 0, 1.5]")),
            "s.yaml:3:14: robot.initial_q: expected 7 numbers (one per joint of panda), got 6");
}

TEST(ScenarioRobot, OutOfLimitsNamesJointAndLimit) {
  EXPECT_EQ(check_error(scenario("[0, -0.785, 0, 0.5, 0, 1.571, 0.785]")),
            "s.yaml:3:29: robot.initial_q[3]: expected panda_joint4 within [-3.0718, -0.0698] "
            "rad, got 0.5");
  EXPECT_EQ(check_error(scenario(kReady), {"robot.initial_q=[3, 0, 0, -1.5, 0, 1.5, 0]"}),
            "--set robot.initial_q=[3, 0, 0, -1.5, 0, 1.5, 0]: robot.initial_q[0]: expected "
            "panda_joint1 within [-2.8973, 2.8973] rad, got 3");
}

// A joint goal out of its limits is named the way the file names the task:
// `task.goal_q[i]` under a single `task:`, `tasks[k].goal_q[i]` in a list.
TEST(ScenarioRobot, JointGoalOutOfLimitsNamesTheTaskAsWritten) {
  const std::string head = "name: s\nrobot: {initial_q: " + kReady + "}\n";
  EXPECT_EQ(check_error(head + "task: {goal_q: [0, 0, 0, 1, 0, 1, 0]}\n"),
            "s.yaml:3:26: task.goal_q[3]: expected panda_joint4 within [-3.0718, -0.0698] rad, got 1");
  EXPECT_EQ(check_error(head + "tasks:\n  - {goal_q: [0, 0, 0, -1, 0, 1, 0]}\n  - {goal_q: [0, 0, 0, 1, 0, 1, 0]}\n"),
            "s.yaml:5:24: tasks[1].goal_q[3]: expected panda_joint4 within [-3.0718, -0.0698] rad, got 1");
}

TEST(ScenarioRobot, UnknownToolParentListsTheLinks) {
  const std::string got = check_error(scenario(kReady, "  tool: {parent: gripper}\n"));
  EXPECT_EQ(got.rfind("s.yaml:4:18: robot.tool.parent: expected a link of panda (panda_link0, ", 0),
            0u)
      << got;
  EXPECT_NE(got.find("panda_hand_tcp"), std::string::npos) << got;
  EXPECT_NE(got.find("), got \"gripper\""), std::string::npos) << got;
}

}  // namespace
}  // namespace vsnet
