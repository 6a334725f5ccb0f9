// Planner straight_line: corners in order, spacing, degenerate and bad input.
#include <cmath>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"

namespace vsnet {
namespace {

class StraightLineTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};

  Path plan(const test::PlannerCase& input, PlanStatus expected = PlanStatus::Ok,
            std::vector<std::pair<std::string, std::string>> params = {}) {
    auto planner = registry_.create_planner(
        "straight_line", registry_.make_params(PluginKind::Planner, "straight_line", params));
    Path path;
    EXPECT_EQ(test::plan(*planner, input, path), expected);
    return path;
  }
};

test::PlannerCase problem() {
  test::PlannerCase input;
  input.start_tool.translation() = Eigen::Vector3d(0.3, 0.0, 0.5);
  input.task.goal = make_pose({0.5, -0.3, 0.25}, {3.14159, 0, 0});
  input.task.via = {Eigen::Vector3d(0.3, 0.35, 0.55)};
  input.task.approach_direction = Eigen::Vector3d(0, 0, -2);  // not unit: normalised
  input.task.approach_distance = 0.1;
  return input;
}

// distance from p to segment ab
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + t * (b - a) - p).norm();
}

TEST_F(StraightLineTest, VisitsStartViaApproachPointAndGoalInOrder) {
  const test::PlannerCase input = problem();
  const Path path = plan(input);
  const Eigen::Vector3d start = input.start_tool.translation();
  const Eigen::Vector3d via = input.task.via[0];
  const Eigen::Vector3d a(0.5, -0.3, 0.35);
  const Eigen::Vector3d goal = input.task.goal.translation();
  ASSERT_GE(path.waypoints.size(), 4u);
  EXPECT_EQ(path.waypoints.front(), start);
  EXPECT_EQ(path.waypoints.back(), goal);

  // every corner is a waypoint, in order, and every waypoint lies on its leg
  const std::vector<Eigen::Vector3d> corners{start, via, a, goal};
  std::size_t leg = 0;
  for (const Eigen::Vector3d& w : path.waypoints) {
    while (leg + 1 < corners.size() - 1 && (w - corners[leg + 1]).norm() > 1e-12 &&
           segment_distance(w, corners[leg], corners[leg + 1]) > 1e-12) {
      ++leg;
    }
    EXPECT_LT(segment_distance(w, corners[leg], corners[leg + 1]), 1e-12);
  }
  for (const auto& corner : corners) {
    double nearest = 1e9;
    for (const auto& w : path.waypoints) nearest = std::min(nearest, (w - corner).norm());
    EXPECT_LT(nearest, 1e-12);
  }
  EXPECT_LT(path.goal_orientation.angularDistance(Eigen::Quaterniond(input.task.goal.rotation())), 1e-12);
}

TEST_F(StraightLineTest, WaypointsAreEvenlySpacedWithinTheSpacing) {
  for (double spacing : {0.02, 0.05, 0.3}) {
    const Path path = plan(problem(), PlanStatus::Ok, {{"spacing", std::to_string(spacing)}});
    for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
      const double d = (path.waypoints[i] - path.waypoints[i - 1]).norm();
      EXPECT_LE(d, spacing + 1e-12);
      EXPECT_GT(d, 1e-9);  // no duplicates
    }
  }
  // a 10 cm approach leg at 2 cm: exactly 5 pieces
  test::PlannerCase input;
  input.task.goal.translation() = Eigen::Vector3d(0, 0, 0);
  input.start_tool.translation() = Eigen::Vector3d(0, 0, 0.1);
  EXPECT_EQ(plan(input).waypoints.size(), 6u);
}

TEST_F(StraightLineTest, DegenerateTasks) {
  test::PlannerCase input;
  input.start_tool.translation() = Eigen::Vector3d(0.4, 0.1, 0.3);
  input.task.goal.translation() = Eigen::Vector3d(0.4, 0.1, 0.3);
  // start = goal: still two waypoints, both the goal
  Path path = plan(input);
  ASSERT_EQ(path.waypoints.size(), 2u);
  EXPECT_EQ(path.waypoints[0], path.waypoints[1]);
  // no approach distance: no approach point
  input.task.goal.translation() = Eigen::Vector3d(0.4, 0.1, 0.2);
  input.task.approach_distance = 0.0;
  path = plan(input, PlanStatus::Ok, {{"spacing", "1"}});
  EXPECT_EQ(path.waypoints.size(), 2u);
}

TEST_F(StraightLineTest, InvalidInput) {
  test::PlannerCase input = problem();
  input.task.approach_direction = Eigen::Vector3d::Zero();
  plan(input, PlanStatus::InvalidInput);
  input = problem();
  input.task.approach_distance = -0.1;
  plan(input, PlanStatus::InvalidInput);
  // non-finite inputs never reach a planner: PlannerInput's guarantee
  // (test_plugin_stage_checks.cpp)
}

}  // namespace
}  // namespace vsnet
