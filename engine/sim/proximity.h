#pragma once
// The engine's link-obstacle distances, computed once per evaluation for
// every consumer: the pairs whole-arm avoidance reads (every (link,
// obstacle) pair closer than a cutoff, with the closest points and the
// Jacobian of the link's point: ControllerInput::proximity) and every
// link's nearest obstacle at any distance (the clearance monitor's measure,
// ClearanceMonitor in monitors.h is this query without pairs).
//
// Exact: every obstacle's shapes (an octomap's voxel boxes too) sit in an
// AABB tree of their own, and the obstacles' root boxes in a tree above
// them; both are searched branch-and-bound per robot shape, a subtree pruned
// only when its box is no nearer than max(cutoff, the link's nearest so
// far): what is pruned can be neither a pair nor the link's nearest. Each
// (shape, obstacle) search starts at last evaluation's nearest shape of that
// obstacle. The result equals the brute force over every shape pair
// (tests/unit/test_proximity.cpp).
//
// The ground (the half space z <= 0, when the world has one) is a pair
// source too, with obstacle index obstacles.size() as in ContactMonitor:
// the hand and the forearm can reach the floor, and the floor is the one
// obstacle every scene has. Links whose height no joint can change (the
// base, and for the Panda link 1, which only turns about the vertical axis)
// get no ground pair: they stand on it or hang at a fixed height above it,
// and a damper there would be a constant row no command can satisfy. The
// per-link nearest excludes the ground, as the clearance monitor always has.
//
// The query keeps copies of what it needs from the model and the obstacles:
// they may be temporaries.

#include <algorithm>
#include <cstdint>
#include <limits>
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

  /// One link's nearest obstacle, at any distance (the ground excluded).
  struct LinkNearest {
    double distance = std::numeric_limits<double>::infinity();  // [m] signed, < 0 penetrating
    int obstacle = -1;                                          // -1: no obstacle has shapes
    Eigen::Vector3d point_robot = Eigen::Vector3d::Zero();      // [m] world
    Eigen::Vector3d point_obstacle = Eigen::Vector3d::Zero();   // [m] world
  };

  /// One tracked obstacle's nearest robot shape, at any distance.
  struct ObstacleNearest {
    double distance = std::numeric_limits<double>::infinity();  // [m] signed, < 0 penetrating
    int link = -1;                                              // -1: no shapes on either side
    Eigen::Vector3d point_robot = Eigen::Vector3d::Zero();      // [m] world
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();           // from the obstacle to the robot
  };

  /// `ground`: also report pairs with the plane z = 0 (obstacle index
  /// obstacles.size()).
  ProximityQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                 const std::vector<Obstacle>& obstacles, bool ground = false,
                 double cutoff = kDefaultCutoff);

  /// `root_poses`: every link in the robot's root frame (forward_kinematics).
  /// Fills `pairs` with one entry per (link, obstacle) within the cutoff, the
  /// link's nearest shape against the obstacle's nearest shape, sorted by
  /// distance (reusing the vector's storage), and per_link() in the same pass.
  void update(const Poses& root_poses, std::vector<ProximityPair>& pairs);
  /// per_link() alone: no pairs, no ground, no Jacobians. `world_frame`: the
  /// poses are already in the world frame (SimWorld::link_poses).
  void update_nearest(const Poses& poses, bool world_frame = false);
  /// Per URDF link (index as in the model), as of the last update.
  const std::vector<LinkNearest>& per_link() const { return per_link_; }
  /// From now on every update also finds, in the same pass, each movable
  /// obstacle's (Obstacle::movable) nearest robot shape at any distance:
  /// what speed and separation monitoring reads (SeparationMonitor).
  void track_movable();
  /// Per obstacle (index as given), as of the last update; entries of
  /// obstacles not tracked stay at +inf.
  const std::vector<ObstacleNearest>& per_obstacle() const { return per_obstacle_; }

  /// The same pairs by brute force over every shape pair (no tree, no warm
  /// start): the oracle for the tests, and the baseline for the benchmark.
  void update_brute_force(const Poses& root_poses, std::vector<ProximityPair>& pairs) const;

  /// Places a movable obstacle (Obstacle::movable) at `displacement` [world
  /// <- its t = 0 pose]; the next update sees it there. Static ones: ignored.
  void set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement);
  /// The net's estimate of a movable obstacle's motion (NEO's dampers count
  /// it): it was at `previous` [world <- its t = 0 pose] `dt` [s] before the
  /// pose of the last set_obstacle_pose. Its pairs then carry their obstacle
  /// point's velocity, the finite difference (point - where that point
  /// was) / dt (ProximityPair::obstacle_velocity). dt <= 0, or no call: at
  /// rest. Static ones: ignored.
  void set_obstacle_motion(int obstacle, const Eigen::Isometry3d& previous, double dt);

  /// Exact link-obstacle shape distances the last update computed (the
  /// ground's included; what the bounds skipped not): the cost of a pass.
  std::size_t last_evaluations() const { return evaluations_; }

  /// False when there is nothing a pair could come from (no obstacle, no ground).
  bool active() const { return !trees_.empty() || ground_; }
  double cutoff() const { return cutoff_; }
  /// [m] Clamped to (0, kDefaultCutoff]: the controller's influence distance.
  void set_cutoff(double cutoff) { cutoff_ = std::clamp(cutoff, 1e-6, kDefaultCutoff); }
  /// The obstacle index of ground pairs.
  int ground_index() const { return static_cast<int>(trees_.size()); }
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
    // a cylinder's enclosing capsule (its axis segment, its radius), world:
    // a lower bound on a capsule's distance to it, dearer to compute exactly
    bool bounded = false;
    Capsule enclosing;
  };
  struct Tree {
    int root = -1;  // in forest_; -1 for an obstacle without shapes
    int first = 0, count = 0;  // its range of items_
    bool movable = false;
    bool tracked = false;  // per_obstacle_ wanted: searched at any distance, not in top_
    int top_item = -1;  // its entry in top_items_
    Eigen::Isometry3d displacement = Eigen::Isometry3d::Identity();  // world <- its t = 0 pose
    // its points' velocity [m/s], v(p) = velocity_map p + velocity_offset (world)
    bool in_motion = false;
    Eigen::Matrix3d velocity_map = Eigen::Matrix3d::Zero();
    Eigen::Vector3d velocity_offset = Eigen::Vector3d::Zero();
  };
  // An obstacle's root box, in the tree over the obstacles.
  struct TopItem {
    Eigen::AlignedBox3d box;
    int obstacle = 0;
  };
  // What the Jacobian of a link point needs of each link.
  struct ChainLink {
    int parent = -1, joint = -1;
    bool prismatic = false;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  };
  // One robot shape in the world for this evaluation.
  struct Posed {
    Capsule capsule;
    Shape shape;  // world
    Eigen::AlignedBox3d box;
  };

  Posed pose_shape(const RobotShape& rs, const Eigen::Isometry3d& link_world) const;
  static void set_enclosing(Item& item);
  // The robot capsule `p` against a bounded (cylinder) item: false when its
  // enclosing capsule is already no nearer than `bound` (the exact distance
  // is not needed), else true with that distance in `result`.
  static bool cylinder_distance(const Posed& p, const Item& item, double bound, DistanceResult& result);
  DistanceResult distance(const RobotShape& rs, const Posed& p, const Shape& other) const;
  DistanceResult ground_distance(const RobotShape& rs, const Posed& p) const;
  void set_world_poses(const Poses& poses, bool world_frame) const;
  // The one search (world_ set): per_link_, and the pairs when `pairs` is given.
  void evaluate(std::vector<ProximityPair>* pairs);
  // Shape r against obstacle o below `bound`: the nearest item, -1 when none.
  int nearest_item(std::size_t r, int o, const Posed& p, double bound, DistanceResult& result);
  // Shape r against the tracked obstacles, before the search over the rest.
  void visit_tracked(std::size_t r, const Posed& p, double cutoff, std::vector<ProximityPair>* pairs,
                     std::size_t& count);
  // Records `d` for (link, obstacle) in pairs[0, count) if nearer than what is there.
  static void record(std::vector<ProximityPair>& pairs, std::size_t& count, int link, int obstacle,
                     const DistanceResult& d);
  void finish(std::vector<ProximityPair>& pairs, std::size_t count) const;

  int dof_ = 0;
  std::vector<ChainLink> chain_;  // per link
  Eigen::Isometry3d base_;
  bool ground_;
  double cutoff_;
  std::vector<RobotShape> robot_;
  std::vector<std::uint8_t> ground_link_;  // per link
  std::vector<Item> items_;   // every obstacle's shapes, grouped by obstacle
  AabbTree forest_;          // one tree per obstacle over its range of items_
  std::vector<Tree> trees_;   // per obstacle
  std::vector<TopItem> top_items_;  // the obstacles with shapes
  AabbTree top_;             // over top_items_, root top_root_
  int top_root_ = -1;
  bool top_stale_ = false;   // an obstacle moved: refit top_ before the next search
  std::vector<int> warm_;     // per (robot shape, obstacle): last nearest item, -1 none
  std::vector<LinkNearest> per_link_;
  std::vector<int> tracked_;  // the tracked obstacles with shapes
  std::vector<ObstacleNearest> per_obstacle_;
  std::size_t evaluations_ = 0;  // exact distances in the last evaluate()
  mutable Poses world_;  // scratch: every link in the world this evaluation
};

}  // namespace vsnet
