#pragma once
// The engine's proximity service for whole-arm avoidance: every (link,
// obstacle) pair closer than a cutoff, with the closest points and the
// Jacobian of the link's point (ControllerInput::proximity).
//
// Exact: every obstacle's shapes (an octomap's voxel boxes too) sit in an
// AABB tree searched branch-and-bound per robot shape, a subtree pruned
// only when its box is no nearer than the best distance so far (starting at
// the cutoff, and at last tick's nearest shape of that obstacle). The result
// equals the brute force over every shape pair (tests/unit/test_proximity.cpp).
//
// The ground (the half space z <= 0, when the world has one) is a pair
// source too, with obstacle index obstacles.size() as in ContactMonitor:
// the hand and the forearm can reach the floor, and the floor is the one
// obstacle every scene has. Links whose height no joint can change (the
// base, and for the Panda link 1, which only turns about the vertical axis)
// get no ground pair: they stand on it or hang at a fixed height above it,
// and a damper there would be a constant row no command can satisfy.

#include <cstdint>
#include <algorithm>
#include <vector>

#include <Eigen/Geometry>

#include "vsnet/geometry/aabb_tree.h"
#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

class ProximityQuery {
 public:
  /// The default cutoff is wider than any damper's influence distance (NEO
  /// uses 0.3 m); controllers filter the pairs by their own.
  static constexpr double kDefaultCutoff = 0.5;  // [m]

  /// `ground`: also report pairs with the plane z = 0 (obstacle index
  /// obstacles.size()).
  ProximityQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                 const std::vector<Obstacle>& obstacles, bool ground = false,
                 double cutoff = kDefaultCutoff);

  /// `root_poses`: every link in the robot's root frame (forward_kinematics).
  /// Fills `pairs` with one entry per (link, obstacle) within the cutoff, the
  /// link's nearest shape against the obstacle's nearest shape, sorted by
  /// distance; reuses the vector's storage.
  void update(const Poses& root_poses, std::vector<ProximityPair>& pairs);

  /// The same pairs by brute force over every shape pair (no tree, no warm
  /// start): the oracle for the tests, and the baseline for the benchmark.
  void update_brute_force(const Poses& root_poses, std::vector<ProximityPair>& pairs) const;

  /// Places a movable obstacle (Obstacle::movable) at `displacement` [world
  /// <- its t = 0 pose], as the net last saw it; static ones: ignored.
  void set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement);

  /// False when there is nothing a pair could come from (no obstacle, no ground).
  bool active() const { return !obstacles_.empty() || ground_; }
  double cutoff() const { return cutoff_; }
  /// [m] Clamped to (0, kDefaultCutoff]: the controller's influence distance.
  void set_cutoff(double cutoff) { cutoff_ = std::clamp(cutoff, 1e-6, kDefaultCutoff); }
  /// The obstacle index of ground pairs.
  int ground_index() const { return static_cast<int>(obstacles_.size()); }
  /// Whether `link` gets ground pairs (its height can change).
  bool ground_link(int link) const { return ground_link_[link] != 0; }

 private:
  struct RobotShape {
    int link = 0;
    Shape shape;  // link frame
    bool capsule = true;  // a capsule or sphere: closed forms; else GJK
  };
  struct Item {
    Shape shape;  // world
    Eigen::AlignedBox3d box;
    Eigen::Isometry3d start_pose = Eigen::Isometry3d::Identity();  // shape.pose at t = 0
  };
  struct Tree {
    int root = -1;  // in forest_; -1 for an obstacle without shapes
    int first = 0;  // its range of items_
  };
  // One robot shape in the world for this tick.
  struct Posed {
    Capsule capsule;
    Shape shape;  // world
    Eigen::AlignedBox3d box;
  };

  Posed pose_shape(const RobotShape& rs, const Eigen::Isometry3d& link_world) const;
  DistanceResult distance(const RobotShape& rs, const Posed& p, const Shape& other) const;
  DistanceResult ground_distance(const RobotShape& rs, const Posed& p) const;
  // Records `d` for (link, obstacle) in pairs[0, count) if nearer than what is there.
  static void record(std::vector<ProximityPair>& pairs, std::size_t& count, int link, int obstacle,
                     const DistanceResult& d);
  void finish(const Poses& root_poses, std::vector<ProximityPair>& pairs, std::size_t count) const;

  const RobotModel& model_;
  Eigen::Isometry3d base_;
  const std::vector<Obstacle>& obstacles_;
  bool ground_;
  double cutoff_;
  std::vector<RobotShape> robot_;
  std::vector<std::uint8_t> ground_link_;  // per link
  std::vector<Item> items_;   // every obstacle's shapes, grouped by obstacle
  AabbTree forest_;          // one tree per obstacle over its range of items_
  std::vector<Tree> trees_;   // per obstacle
  std::vector<int> warm_;     // per (robot shape, obstacle): last nearest item, -1 none
  mutable Poses world_;  // scratch: every link in the world this tick
};

}  // namespace vsnet
