// Planner edt_astar: paths keep min_clearance, via points in order, the
// approach segment, straight paths in free space, failure statuses, random
// cluttered worlds, and the thesis 5.1 pair.

#include <gtest/gtest.h>

#include "stage_harness.h"

#include <random>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/world/occupancy.h"

namespace vsnet {
namespace {

constexpr double kClearance = 0.10;  // the plugin's default min_clearance [m]
// a raw grid edge kept where the line-of-sight check was stricter than the
// grid may dip below min_clearance by a fraction of a voxel (README)
constexpr double kEdgeDip = 0.01;  // [m] half a voxel

class EdtAstarTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};

  PlanStatus plan(const test::PlannerCase& input, Path& path,
                  std::vector<std::pair<std::string, std::string>> params = {}) {
    auto planner = registry_.create_planner("edt_astar", registry_.make_params(PluginKind::Planner, "edt_astar", params));
    return test::plan(*planner, input, path);
  }
};

DistanceField field_of(const std::vector<Shape>& shapes, bool ground = true) {
  OccupancySpec spec;
  spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3));
  spec.voxel_size = 0.02;
  spec.ground = ground;
  spec.robot_base = Eigen::Isometry3d::Identity();
  return DistanceField(build_occupancy(spec, {Obstacle{"o", shapes}}));
}

test::PlannerCase problem(const DistanceField& field, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     double approach = 0.1) {
  test::PlannerCase input;
  input.field = &field;
  input.start_tool.translation() = start;
  input.task.goal = make_pose(goal, {3.14159, 0, 0});
  input.task.approach_distance = approach;
  input.task.approach_direction = -Eigen::Vector3d::UnitZ();
  return input;
}

// smallest field distance along the path, excluding the approach segment
double path_clearance(const DistanceField& f, const Path& path, std::size_t skip_last) {
  double m = 1e9;
  for (std::size_t i = 0; i + 1 + skip_last < path.waypoints.size(); ++i) {
    const Eigen::Vector3d a = path.waypoints[i], b = path.waypoints[i + 1];
    for (int s = 0; s <= 40; ++s) m = std::min(m, f.distance(a + (b - a) * (s / 40.0)));
  }
  return m;
}

std::size_t approach_pieces(const Path& path, const Eigen::Vector3d& a) {
  for (std::size_t i = 0; i < path.waypoints.size(); ++i)
    if ((path.waypoints[i] - a).norm() < 1e-9) return path.waypoints.size() - 1 - i;
  return 0;
}

TEST_F(EdtAstarTest, FreeSpaceIsOneStraightLineThenTheApproach) {
  const DistanceField f = field_of({});
  const Eigen::Vector3d start(0.3, 0.3, 0.5), goal(0.5, -0.4, 0.3), a(0.5, -0.4, 0.4);
  Path path;
  ASSERT_EQ(plan(problem(f, start, goal), path), PlanStatus::Ok);
  EXPECT_EQ(path.waypoints.front(), start);
  EXPECT_EQ(path.waypoints.back(), goal);
  const std::size_t n_app = approach_pieces(path, a);
  ASSERT_GE(n_app, 2u);  // 0.1 m at spacing 0.05
  // every waypoint before A on the segment start-A (no staircase)
  for (std::size_t i = 0; i + n_app < path.waypoints.size(); ++i) {
    const Eigen::Vector3d p = path.waypoints[i];
    EXPECT_LT(((p - start).cross(a - start)).norm() / (a - start).norm(), 1e-9) << i;
  }
  // evenly spaced approach along -z
  for (std::size_t i = path.waypoints.size() - n_app; i < path.waypoints.size(); ++i) {
    const Eigen::Vector3d step = path.waypoints[i] - path.waypoints[i - 1];
    EXPECT_NEAR(step.norm(), 0.1 / n_app, 1e-12);
    EXPECT_NEAR(step.normalized().z(), -1.0, 1e-12);
  }
  for (std::size_t i = 1; i < path.waypoints.size(); ++i)
    EXPECT_LE((path.waypoints[i] - path.waypoints[i - 1]).norm(), 0.05 + 1e-9);
}

TEST_F(EdtAstarTest, GoesAroundAWallKeepingClearance) {
  // a wall across the straight line, open above z = 0.9
  const DistanceField f = field_of({Shape::box(Eigen::Vector3d(0.06, 1.2, 0.9), make_pose({0.45, 0.0, 0.45}, {0, 0, 0}))});
  const Eigen::Vector3d start(0.25, 0.0, 0.4), goal(0.7, 0.0, 0.3);
  Path path;
  ASSERT_EQ(plan(problem(f, start, goal), path), PlanStatus::Ok);
  const std::size_t n_app = approach_pieces(path, Eigen::Vector3d(0.7, 0.0, 0.4));
  EXPECT_GE(path_clearance(f, path, n_app), kClearance - kEdgeDip);
  double top = 0;
  for (const auto& p : path.waypoints) top = std::max(top, p.z());
  EXPECT_GT(top, 0.9);  // over the wall (or around its ends)
}

TEST_F(EdtAstarTest, ViaPointsInOrder) {
  const DistanceField f = field_of({});
  test::PlannerCase input = problem(f, {0.3, 0.3, 0.5}, {0.5, -0.4, 0.3});
  input.task.via = {Eigen::Vector3d(-0.3, 0.4, 0.6), Eigen::Vector3d(-0.2, -0.5, 0.5)};
  Path path;
  ASSERT_EQ(plan(input, path), PlanStatus::Ok);
  std::size_t at = 0;
  for (const auto& via : input.task.via) {
    bool found = false;
    for (; at < path.waypoints.size() && !found; ++at) found = (path.waypoints[at] - via).norm() < 1e-12;
    EXPECT_TRUE(found) << via.transpose();
  }
  EXPECT_GE(path_clearance(f, path, 2), kClearance - kEdgeDip);
}

TEST_F(EdtAstarTest, FailureStatuses) {
  const DistanceField f = field_of({Shape::box(Eigen::Vector3d(0.2, 0.2, 0.2), make_pose({0.5, 0.5, 0.5}, {0, 0, 0}))});
  Path path;
  // start in the box, close to it, outside the map
  EXPECT_EQ(plan(problem(f, {0.5, 0.5, 0.5}, {0.5, -0.4, 0.3}), path), PlanStatus::InvalidInput);
  EXPECT_EQ(plan(problem(f, {0.5, 0.5, 0.65}, {0.5, -0.4, 0.3}), path), PlanStatus::InvalidInput);
  EXPECT_EQ(plan(problem(f, {1.5, 0.0, 0.5}, {0.5, -0.4, 0.3}), path), PlanStatus::InvalidInput);
  // goal in the box; A within clearance of it
  EXPECT_EQ(plan(problem(f, {0.3, -0.3, 0.5}, {0.5, 0.5, 0.45}), path), PlanStatus::InvalidInput);
  EXPECT_EQ(plan(problem(f, {0.3, -0.3, 0.5}, {0.5, 0.5, 0.6}, 0.05), path), PlanStatus::InvalidInput);
  // no field
  test::PlannerCase none = problem(f, {0.3, -0.3, 0.5}, {0.5, -0.4, 0.3});
  none.field = nullptr;
  EXPECT_EQ(plan(none, path), PlanStatus::InvalidInput);
  // goal walled in: no path
  const DistanceField shut = field_of({Shape::box(Eigen::Vector3d(0.5, 0.5, 0.04), make_pose({0.5, -0.4, 0.62}, {0, 0, 0})),
                                       Shape::box(Eigen::Vector3d(0.04, 0.5, 0.62), make_pose({0.27, -0.4, 0.31}, {0, 0, 0})),
                                       Shape::box(Eigen::Vector3d(0.04, 0.5, 0.62), make_pose({0.73, -0.4, 0.31}, {0, 0, 0})),
                                       Shape::box(Eigen::Vector3d(0.5, 0.04, 0.62), make_pose({0.5, -0.63, 0.31}, {0, 0, 0})),
                                       Shape::box(Eigen::Vector3d(0.5, 0.04, 0.62), make_pose({0.5, -0.17, 0.31}, {0, 0, 0}))});
  EXPECT_EQ(plan(problem(shut, {-0.3, 0.3, 0.5}, {0.5, -0.4, 0.2}), path), PlanStatus::NoPath);
  // a tiny time limit on a long search
  EXPECT_EQ(plan(problem(shut, {-0.3, 0.3, 0.5}, {0.5, -0.4, 0.2}), path, {{"time_limit", "0.001"}, {"c", "0"}}),
            PlanStatus::NoPath);
}

TEST_F(EdtAstarTest, RandomClutterNeverCrashesAndKeepsClearance) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-0.9, 0.9), z(0.05, 1.2), size(0.05, 0.4), angle(-3, 3);
  int ok = 0;
  for (int world = 0; world < 12; ++world) {
    std::vector<Shape> shapes;
    for (int s = 0; s < 25; ++s) {
      const Eigen::Isometry3d pose = make_pose({x(rng), x(rng), z(rng)}, {angle(rng), angle(rng), angle(rng)});
      if (s % 3 == 0) shapes.push_back(Shape::cylinder(0.5 * size(rng), 2 * size(rng), pose));
      else if (s % 3 == 1) shapes.push_back(Shape::sphere(0.5 * size(rng), pose));
      else shapes.push_back(Shape::box(Eigen::Vector3d(size(rng), size(rng), size(rng)), pose));
    }
    const DistanceField f = field_of(shapes);
    for (int q = 0; q < 6; ++q) {
      Path path;
      const test::PlannerCase input = problem(f, {x(rng), x(rng), z(rng)}, {x(rng), x(rng), z(rng)}, q % 2 ? 0.1 : 0.0);
      const PlanStatus s = plan(input, path, {{"c", q % 3 == 0 ? "20" : "6.6666666666666667"}});
      if (s != PlanStatus::Ok) continue;
      ++ok;
      EXPECT_EQ(path.waypoints.front(), input.start_tool.translation());
      EXPECT_EQ(path.waypoints.back(), input.task.goal.translation());
      const std::size_t n_app = q % 2 ? approach_pieces(path, input.task.goal.translation() + Eigen::Vector3d(0, 0, 0.1)) : 0;
      EXPECT_GE(path_clearance(f, path, n_app), kClearance - 0.02) << world << "/" << q;
    }
  }
  EXPECT_GT(ok, 5);
}

// The 5.1 pair: the path of the scene without obstacles would hit the
// obstacles of the second; the second path differs and keeps clear.
TEST_F(EdtAstarTest, Thesis51Pair) {
  auto load = [](const char* name) { return load_scenario(std::string(VSNET_SOURCE_DIR "/assets/scenarios/") + name); };
  const Scenario s1 = load("thesis/5_1_1_no_obstacles.yaml"), s2 = load("thesis/5_1_2_obstacles.yaml");
  const DistanceField f1 = build_distance_field(s1, build_obstacles(s1));
  const DistanceField f2 = build_distance_field(s2, build_obstacles(s2));
  auto input = [](const Scenario& s, const DistanceField& f) {
    test::PlannerCase in;
    in.field = &f;
    in.start_tool.translation() = Eigen::Vector3d(0.3069, 0.0, 0.4869);  // the ready pose's tool
    const TaskConfig& t = s.tasks.front();
    in.task.goal = make_pose({t.goal.xyz[0], t.goal.xyz[1], t.goal.xyz[2]}, {t.goal.rpy[0], t.goal.rpy[1], t.goal.rpy[2]});
    in.task.approach_distance = t.approach.distance;
    in.task.approach_direction = Eigen::Vector3d(t.approach.direction[0], t.approach.direction[1], t.approach.direction[2]);
    return in;
  };
  Path p1, p2;
  ASSERT_EQ(plan(input(s1, f1), p1), PlanStatus::Ok);
  ASSERT_EQ(plan(input(s2, f2), p2), PlanStatus::Ok);
  const std::size_t app = 2;  // 0.10 m at 0.05
  EXPECT_LT(path_clearance(f2, p1, app), 0.09);  // the hand would touch the new obstacles
  EXPECT_GE(path_clearance(f2, p2, app), kClearance - kEdgeDip);
  EXPECT_GE(path_clearance(f1, p1, app), kClearance - kEdgeDip);
}

}  // namespace
}  // namespace vsnet
