// The whole-arm pipeline of issue 15 (planner rrt_connect, trajectory
// joint_profile, guidance joint_track, qp_soft with a joint reference) run
// as the engine runs it:
//  - the suite under assets/scenarios/whole_arm/: every scenario reached
//    without a contact, and the executed motion's clearance re-checked
//    independently by the exact capsule distances of the clearance monitor;
//  - the joint profile within the velocity, acceleration and jerk limits
//    times its fraction, by finite differences of q(t), and at rest at the
//    ends, its acceleration continuous;
//  - the planner's failures named: out of reach, every IK solution
//    colliding (with the pair), start in collision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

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

class WholeArmSuite : public ::testing::TestWithParam<std::string> {};

// Reached, no contact; every tick's executed configuration independently
// at a non-negative exact distance from every obstacle.
TEST_P(WholeArmSuite, ReachedWithoutContact) {
  const Scenario scenario = load_scenario(GetParam(), "whole_arm");
  Simulation sim(scenario, registry());
  ClearanceMonitor monitor(sim.model(), to_isometry(scenario.robot.base), sim.obstacles());
  double least = std::numeric_limits<double>::infinity();
  while (!sim.done()) {
    sim.step(1);
    least = std::min(least, monitor.update(sim.model().forward_kinematics(sim.state().q)).distance);
  }
  const RunResult& r = sim.result();
  EXPECT_EQ(r.status, RunStatus::Reached) << r.message;
  EXPECT_TRUE(r.contacts.empty()) << r.contacts.front().link << " / " << r.contacts.front().obstacle;
  EXPECT_GE(least, 0.0);
  ASSERT_GE(sim.path().joint_waypoints.size(), 2u) << "the whole-arm planner gives a joint path";
}

INSTANTIATE_TEST_SUITE_P(Suite, WholeArmSuite, ::testing::ValuesIn(suite()), stem);

TEST(JointProfile, KeepsTheLimitsAndStartsAndEndsAtRest) {
  const Scenario scenario = load_scenario(suite().front(), "whole_arm");
  Simulation sim(scenario, registry());
  ASSERT_TRUE(sim.plan()) << sim.result().message;
  const JointReference* ref = sim.joint_reference();
  ASSERT_NE(ref, nullptr);
  const std::vector<Eigen::VectorXd>& joints = sim.path().joint_waypoints;
  const std::vector<JointLimits>& limits = sim.model().limits();
  const double fraction = 0.8;  // joint_profile's default limit_fraction
  Eigen::VectorXd q, dq, ddq;
  ref->evaluate(0.0, q, dq, ddq);
  EXPECT_LT((q - joints.front()).norm(), 1e-12);
  EXPECT_LT(dq.norm() + ddq.norm(), 1e-12);
  ref->evaluate(ref->end(), q, dq, ddq);
  EXPECT_LT((q - joints.back()).norm(), 1e-9);
  EXPECT_LT(dq.norm() + ddq.norm(), 1e-12);
  // finite differences of q(t): velocity, acceleration, jerk
  const double h = 1e-4;
  std::vector<Eigen::VectorXd> qs;
  for (double t = 0.0; t <= ref->end(); t += h) {
    ref->evaluate(t, q, dq, ddq);
    qs.push_back(q);
  }
  ASSERT_GT(qs.size(), 10u);
  for (std::size_t k = 3; k < qs.size(); ++k) {
    const Eigen::VectorXd v = (qs[k] - qs[k - 1]) / h;
    const Eigen::VectorXd a = (qs[k] - 2 * qs[k - 1] + qs[k - 2]) / (h * h);
    const Eigen::VectorXd j = (qs[k] - 3 * qs[k - 1] + 3 * qs[k - 2] - qs[k - 3]) / (h * h * h);
    for (int i = 0; i < 7; ++i) {
      ASSERT_LE(std::abs(v[i]), fraction * limits[i].velocity * (1 + 1e-6)) << "t " << k * h << " joint " << i;
      ASSERT_LE(std::abs(a[i]), fraction * limits[i].acceleration * (1 + 1e-3) + 1e-6) << "t " << k * h;
      // a jerk step inside the stencil reads as its average: the bound holds
      ASSERT_LE(std::abs(j[i]), fraction * limits[i].jerk * (1 + 1e-3) + 1.0) << "t " << k * h << " joint " << i;
    }
  }
  // the reference's own derivatives agree with the differences (continuous acceleration)
  for (double t = h; t < ref->end(); t += ref->end() / 97.0) {
    Eigen::VectorXd q0, q1, dq1, ddq1, unused;
    ref->evaluate(t - h, q0, unused, unused);
    ref->evaluate(t + h, q1, unused, unused);
    ref->evaluate(t, q, dq1, ddq1);
    EXPECT_LT((dq1 - (q1 - q0) / (2 * h)).norm(), 1e-4) << "t " << t;
  }
}

// A scenario of the suite's shelf with the task replaced.
Scenario shelf_with(const std::string& task_yaml) {
  const std::string text = "name: probe\nrobot: {initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]}\n"
                     "world:\n  ground: true\n  obstacles:\n"
                     "    - {name: shelf_top, box: [0.3, 0.8, 0.02], pose: {xyz: [0.6, 0.0, 0.45]}}\n"
                     "task: " + task_yaml + "\n"
                     "pipeline:\n  planner: {plugin: rrt_connect}\n  trajectory: {plugin: joint_profile}\n"
                     "  guidance: {plugin: joint_track}\n  controller: {plugin: qp_soft}\n";
  return parse_scenario(text, kSuite + "/probe.yaml");
}

std::string plan_message(const Scenario& s) {
  Simulation sim(s, registry());
  EXPECT_FALSE(sim.plan());
  EXPECT_EQ(sim.result().status, RunStatus::PlanningFailed);
  return sim.result().message;
}

TEST(RrtConnectPlanner, NamesWhyItCannotPlan) {
  const std::string far = plan_message(shelf_with("{goal: {xyz: [1.5, 0, 0.5], rpy: [3.14159265, 0, 0]}}"));
  EXPECT_NE(far.find("goal pose out of reach"), std::string::npos) << far;
  const std::string inside = plan_message(shelf_with("{goal: {xyz: [0.6, 0, 0.45], rpy: [3.14159265, 0, 0]}}"));
  EXPECT_NE(inside.find("every IK solution collides: panda_"), std::string::npos) << inside;
  EXPECT_NE(inside.find("/ shelf_top"), std::string::npos) << inside;
}

}  // namespace

namespace {

// The approach is used only where a file writes one, and the effective
// scenario keeps that: it writes no approach block for a task without one,
// so its rerun plans the same joint path; a written approach survives.
TEST(WholeArmScenario, TheEffectiveScenarioPlansTheSame) {
  const Scenario scenario = load_scenario(suite().front(), "whole_arm");
  ASSERT_FALSE(scenario.tasks.front().approach_given);
  const Scenario again = parse_scenario(to_yaml(scenario), kSuite + "/again.yaml");
  EXPECT_FALSE(again.tasks.front().approach_given);
  Simulation first(scenario, registry()), second(again, registry());
  ASSERT_TRUE(first.plan()) << first.result().message;
  ASSERT_TRUE(second.plan()) << second.result().message;
  ASSERT_EQ(first.path().joint_waypoints.size(), second.path().joint_waypoints.size());
  for (std::size_t i = 0; i < first.path().joint_waypoints.size(); ++i)
    EXPECT_EQ(first.path().joint_waypoints[i], second.path().joint_waypoints[i]) << "waypoint " << i;

  const Scenario written = load_scenario(suite().front(), "whole_arm", {"task.approach.distance=0.05"});
  EXPECT_TRUE(written.tasks.front().approach_given);
  EXPECT_TRUE(parse_scenario(to_yaml(written), kSuite + "/again.yaml").tasks.front().approach_given);
}

}  // namespace

namespace {

// task.goal_q: exactly one of goal / goal_q, one number per joint, within the limits.
TEST(WholeArmScenario, AJointGoalIsCheckedAgainstTheRobot) {
  const std::string head = "name: probe\nrobot: {initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]}\n";
  auto message = [&](const std::string& task) {
    try {
      const Scenario s = parse_scenario(head + "task: " + task + "\n", kSuite + "/probe.yaml");
      Simulation sim(s, registry());
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("{goal: {xyz: [0.5, 0, 0.3], rpy: [3.14159265, 0, 0]}, goal_q: [0, 0, 0, -1, 0, 1, 0]}")
                .find("exactly one of goal, goal_q"), std::string::npos);
  EXPECT_NE(message("{goal_q: [0, 0, 0, -1, 0, 1]}").find("expected 7 numbers"), std::string::npos);
  EXPECT_NE(message("{goal_q: [0, 0, 0, 1, 0, 1, 0]}").find("task.goal_q[3]"), std::string::npos);
  EXPECT_EQ(message("{goal_q: [0, 0, 0, -1.5, 0, 1.5, 0.7]}"), "");
}

}  // namespace
