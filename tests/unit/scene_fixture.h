#pragma once
// Synthetic whole-arm scenes and the Panda's tool frame, shared by the
// planner tests and the checker/planner benchmarks (tests/unit/test_rrt_connect.cpp,
// test_panda_ik.cpp, tests/bench/bench_arm_check.cpp): one builder, so the
// benchmark's "the shelf of test_rrt_connect" is that shelf by construction.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vsnet/geometry/shapes.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/world/obstacle.h"

namespace scene_fixture {

/// A pose at (x, y, z) [m], unrotated.
inline Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

/// The heights [m] of a shelf's parts.
struct ShelfSize {
  double height;                // sides and back, standing on the ground
  double bottom, middle, top;   // the three boards' centres
};

/// A shelf in front of the robot (its opening facing the base): 0.3 m deep
/// (x 0.5-0.8) and 0.8 m wide, two 2 cm sides, three 2 cm boards and a back,
/// in the order left, right, bottom, middle, top, back.
inline std::vector<vsnet::Obstacle> shelf(const ShelfSize& size) {
  using vsnet::Shape;
  const double h = size.height;
  return {{"shelf_left", {Shape::box({0.3, 0.02, h}, at(0.65, 0.4, h / 2))}},
          {"shelf_right", {Shape::box({0.3, 0.02, h}, at(0.65, -0.4, h / 2))}},
          {"shelf_bottom", {Shape::box({0.3, 0.8, 0.02}, at(0.65, 0.0, size.bottom))}},
          {"shelf_middle", {Shape::box({0.3, 0.8, 0.02}, at(0.65, 0.0, size.middle))}},
          {"shelf_top", {Shape::box({0.3, 0.8, 0.02}, at(0.65, 0.0, size.top))}},
          {"shelf_back", {Shape::box({0.02, 0.8, h}, at(0.81, 0.0, h / 2))}}};
}

/// The planners' shelf: compartments 0.26-0.69 m and 0.71-1.04 m.
inline std::vector<vsnet::Obstacle> planner_shelf() { return shelf({1.1, 0.25, 0.7, 1.05}); }

/// The Panda hand's tool frame of assets/robots/panda.urdf scenarios: 10.34 cm
/// beyond panda_link8, turned -45 degrees about z.
inline vsnet::Frame hand_tcp(const vsnet::RobotModel& panda) {
  vsnet::Frame tool;
  tool.link = panda.link_index("panda_link8");
  tool.offset = vsnet::make_pose(Eigen::Vector3d(0, 0, 0.1034), Eigen::Vector3d(0, 0, -0.7854));
  return tool;
}

/// A horizontal tool pose at `position`: the tool's z along +x (into the shelf).
inline Eigen::Isometry3d facing_shelf(const Eigen::Vector3d& position) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = position;
  return pose;
}

}  // namespace scene_fixture
