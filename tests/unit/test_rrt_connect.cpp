// RRT-Connect on synthetic scenes: a shelf compartment, an arm trap; every
// edge of every returned path re-checked densely by the monitor's exact
// distances and by a scalar-kernel checker.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "vsnet/model/robot_model.h"
#include "vsnet/planning/arm_checker.h"
#include "vsnet/planning/panda_ik.h"
#include "vsnet/planning/arm_world_query.h"
#include "vsnet/planning/rrt_connect.h"
#include "vsnet/sim/monitors.h"

#include "panda_fixture.h"
#include "scene_fixture.h"

namespace vsnet::planning {
namespace {

using panda_fixture::ready;
using scene_fixture::at;

const RobotModel& panda() {
  static const RobotModel model = panda_fixture::panda();
  return model;
}

std::vector<Obstacle> shelf() { return scene_fixture::planner_shelf(); }

// Free IK solutions of a horizontal tool pose (z forward) at `position`.
std::vector<Eigen::VectorXd> goals_at(ArmChecker& checker, const Eigen::Vector3d& position, double margin) {
  const PandaIk ik(panda(), Eigen::Isometry3d::Identity(), scene_fixture::hand_tcp(panda()));
  std::vector<Eigen::VectorXd> goals;
  const std::vector<JointVector7> solutions = ik.solve(scene_fixture::facing_shelf(position));
  for (const JointVector7& q : solutions)
    if (checker.config_free(Eigen::VectorXd(q), margin)) goals.emplace_back(q);
  if (goals.empty() && !solutions.empty())
    std::cerr << solutions.size() << " IK solutions, all blocked, e.g. " << checker.closest_pair(Eigen::VectorXd(solutions[0]))
              << " " << checker.nearest(Eigen::VectorXd(solutions[0])).distance << "\n";
  return goals;
}

// Every edge sampled every 2 mrad: the monitor's exact obstacle distance and
// an independent scalar-kernel checker (ground, self pairs) both keep the margin.
void expect_path_free(const std::vector<Obstacle>& scene, const std::vector<Eigen::VectorXd>& path, double margin) {
  ClearanceMonitor monitor(panda(), Eigen::Isometry3d::Identity(), scene);
  CheckerOptions scalar;
  scalar.kernel = "scalar";
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), scene, scalar);
  for (std::size_t e = 1; e < path.size(); ++e) {
    EXPECT_TRUE(checker.motion_free(path[e - 1], path[e], margin)) << "edge " << e;
    const int samples = std::max(2, static_cast<int>((path[e] - path[e - 1]).norm() / 0.002));
    for (int k = 0; k <= samples; ++k) {
      const Eigen::VectorXd q = path[e - 1] + (static_cast<double>(k) / samples) * (path[e] - path[e - 1]);
      ASSERT_GE(monitor.update(panda().forward_kinematics(q)).distance, margin - 1e-9) << "edge " << e;
      ASSERT_TRUE(checker.config_free(q, margin - 1e-9)) << "edge " << e << ": " << checker.closest_pair(q);
    }
  }
}

TEST(RrtConnect, ReachesIntoAShelfCompartmentOnFreeEdges) {
  const std::vector<Obstacle> scene = shelf();
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), scene);
  const double margin = 0.005;
  const std::vector<Eigen::VectorXd> goals = goals_at(checker, Eigen::Vector3d(0.6, 0.0, 0.47), margin);
  ASSERT_FALSE(goals.empty());
  ArmWorldQuery planner_world(checker);
  RrtConnect planner(planner_world, panda().limits());
  for (unsigned long long seed = 1; seed <= 5; ++seed) {
    RrtOptions options;
    options.margin = margin;
    options.seed = seed;
    const RrtResult result = planner.plan(ready(), goals, options);
    ASSERT_EQ(result.status, RrtResult::Status::Solved) << result.message;
    EXPECT_EQ((result.path.front() - ready()).norm(), 0.0);
    EXPECT_EQ((result.path.back() - goals[result.goal_index]).norm(), 0.0);
    EXPECT_LE(result.length_rad, result.raw_length_rad + 1e-12);
    expect_path_free(scene, result.path, margin);
  }
}

TEST(RrtConnect, GoesAroundAnArmTrapTheStraightMotionHits) {
  Eigen::VectorXd start(7), goal(7);
  start << -2.0, 0.6, 0.0, -1.6, 0.0, 2.2, 0.8;
  goal << 2.0, 0.6, 0.0, -1.6, 0.0, 2.2, 0.8;
  // a ball where the elbow passes halfway
  const Eigen::VectorXd middle = 0.5 * (start + goal);
  const Poses poses = panda().forward_kinematics(middle);
  const Eigen::Vector3d elbow = poses[panda().link_index("panda_link4")].translation();
  const std::vector<Obstacle> scene = {{"trap", {Shape::sphere(0.1, at(elbow.x(), elbow.y(), elbow.z() + 0.05))}}};
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), scene);
  ASSERT_TRUE(checker.config_free(start, 0.01)) << checker.closest_pair(start) << " " << checker.nearest(start).distance;
  ASSERT_TRUE(checker.config_free(goal, 0.01));
  ASSERT_FALSE(checker.motion_free(start, goal, 0.01));
  ArmWorldQuery planner_world(checker);
  RrtConnect planner(planner_world, panda().limits());
  RrtOptions options;
  options.margin = 0.01;
  const RrtResult result = planner.plan(start, {goal}, options);
  ASSERT_EQ(result.status, RrtResult::Status::Solved) << result.message;
  EXPECT_GT(result.path.size(), 2u);
  expect_path_free(scene, result.path, 0.01);
}

TEST(RrtConnect, TheSameSeedGivesTheSamePath) {
  const std::vector<Obstacle> scene = shelf();
  ArmChecker first(panda(), Eigen::Isometry3d::Identity(), scene), second(panda(), Eigen::Isometry3d::Identity(), scene);
  const std::vector<Eigen::VectorXd> goals = goals_at(first, Eigen::Vector3d(0.55, 0.1, 0.85), 0.0);
  ASSERT_FALSE(goals.empty());
  RrtOptions options;
  options.seed = 42;
  ArmWorldQuery first_world(first), second_world(second);
  RrtConnect a(first_world, panda().limits()), b(second_world, panda().limits());
  const RrtResult ra = a.plan(ready(), goals, options), rb = b.plan(ready(), goals, options);
  ASSERT_EQ(ra.status, RrtResult::Status::Solved);
  ASSERT_EQ(ra.path.size(), rb.path.size());
  for (std::size_t i = 0; i < ra.path.size(); ++i) EXPECT_EQ((ra.path[i] - rb.path[i]).norm(), 0.0);
  EXPECT_EQ(ra.iterations, rb.iterations);
}

TEST(RrtConnect, AStartInCollisionIsNamed) {
  const std::vector<Obstacle> scene = {{"block", {Shape::box({0.2, 0.2, 0.2}, at(0.3, 0.0, 0.5))}}};
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), scene);
  ArmWorldQuery planner_world(checker);
  RrtConnect planner(planner_world, panda().limits());
  const RrtResult result = planner.plan(ready(), {ready()});
  EXPECT_EQ(result.status, RrtResult::Status::StartInCollision);
  EXPECT_EQ(result.message.rfind("start in collision: panda_", 0), 0u) << result.message;
  EXPECT_NE(result.message.find("/ block"), std::string::npos) << result.message;
}

TEST(RrtConnect, GoalsThatAllCollideAreRefusedBeforePlanning) {
  const std::vector<Obstacle> scene = {{"block", {Shape::box({0.2, 0.2, 0.2}, at(0.5, 0.0, 0.3))}}};
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), scene);
  Eigen::VectorXd into = ready();
  into[1] = 0.6;  // the hand down into the block
  into[3] = -1.6;
  ASSERT_FALSE(checker.config_free(into, 0.0));
  ArmWorldQuery planner_world(checker);
  RrtConnect planner(planner_world, panda().limits());
  const RrtResult result = planner.plan(ready(), {into});
  EXPECT_EQ(result.status, RrtResult::Status::NoFreeGoal);
  EXPECT_EQ(result.message.rfind("every goal configuration collides: panda_", 0), 0u) << result.message;
  EXPECT_EQ(result.iterations, 0);
}

}  // namespace
}  // namespace vsnet::planning
