#pragma once
// Whole-arm collision checking for planning: the robot's collision capsules
// (the model ClearanceMonitor uses) against every obstacle, the ground and
// the robot itself, with a margin, for single configurations and for straight
// joint-space motions.
//
// Soundness. config_free(q, margin) never says "free" where the exact
// distance of a capsule (geometry/distance.h, the functions ClearanceMonitor
// evaluates) is below the margin: batch kernels (arm_kernels.h) bound every
// capsule x primitive distance from below, and every lane whose bound is not
// clear of the margin is decided by the exact scalar function. The answer is
// therefore the exact one, up to rounding (1e-9 m of slack is given to the
// bounds).
// motion_free(qa, qb, margin) is sound on the whole straight segment
// q(s) = qa + s (qb - qa), not at a resolution: a configuration whose
// capsule c has lower-bounded clearance d_c certifies every s' with
// |s' - s| * sum_i |qb_i - qa_i| reach(i, c) <= d_c - margin
// (ArmKinematics::reach: no capsule point moves farther), so the check
// samples the ends, then the middle of every part not yet covered by a
// certified interval, breadth first (a collision shows at a coarse
// resolution), until the intervals cover the segment. It gives up ("not free")
// where the clearance comes within `certify_tolerance_m` of the margin: a
// motion that close is not certified (a false "not free" there, never a
// false "free").
//
// Obstacles: primitives are checked densely by the batch kernels; a world of
// more than `dense_limit` shapes (OctoMap voxels) goes through an AABB tree
// with exact distances instead. The ground (z = 0) counts for config_free and
// motion_free when enabled, except for links that cannot move vertically
// (the base and links turned only about vertical axes, as SimWorld exempts
// them); clearance() excludes it, as ClearanceMonitor does.
//
// Robot shapes: the Panda's are all capsules (the URDF's cylinder + two end
// spheres). A robot cylinder or box is replaced by a capsule that contains it
// (LinkCapsule), so the verdicts stay sound but its clearance reads lower
// than ClearanceMonitor's GJK distance.
//
// Not thread-safe: a checker owns its scratch buffers (no allocation per
// query); use one per thread.

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/geometry/aabb_tree.h"
#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/planning/arm_kernels.h"
#include "vsnet/planning/arm_kinematics.h"
#include "vsnet/world/obstacle.h"

namespace vsnet::planning {

struct CheckerOptions {
  bool ground = true;          // keep the moving links above z = 0 (config_free, motion_free)
  bool self_collision = true;  // the self-collision pairs below
  /// Self-collision pairs by URDF link name; unset: Franka's own pairs
  /// (default_self_collision_pairs of sim/sim_world.h), none for other robots.
  std::optional<std::vector<std::pair<std::string, std::string>>> self_pairs;
  std::string kernel;                 // "", "scalar", "avx2", "avx512" (pick_kernels)
  double certify_tolerance_m = 2e-5;  // [m] motion_free gives up this close to the margin
  int dense_limit = 512;              // obstacle shapes checked densely; more: the AABB tree
  long long max_motion_samples = 200000;  // motion_free gives up after this many configurations
};

/// What is nearest to the robot at a configuration.
struct NearestPair {
  enum class Kind { None, Obstacle, Ground, Self };
  Kind kind = Kind::None;
  double distance = std::numeric_limits<double>::infinity();  // [m] signed, < 0 penetrating
  int link = -1;   // URDF link of the robot
  int other = -1;  // obstacle index, or the other link (Self); -1 for the ground
  std::string text;  // "panda_link5 / shelf_top", "panda_hand / ground", "" for None
};

struct CheckerStats {
  long long configurations = 0;  // forward kinematics evaluated
  long long exact_calls = 0;     // exact scalar distances after the batch bounds
  long long motion_checks = 0;
};

class ArmChecker {
 public:
  /// `base`: world <- the robot's root link. Throws std::invalid_argument for
  /// an unknown link in options.self_pairs.
  ArmChecker(const RobotModel& model, const Eigen::Isometry3d& base,
             const std::vector<Obstacle>& obstacles, const CheckerOptions& options = {});

  int dof() const { return kin_.dof(); }
  const ArmKinematics& kinematics() const { return kin_; }
  const char* kernel_name() const { return kernels_.name; }
  const CheckerStats& stats() const { return stats_; }
  int self_pair_count() const { return static_cast<int>(self_pairs_.size()); }

  /// Exact minimum signed distance [m] of the capsules to the obstacles (ground
  /// excluded, as ClearanceMonitor); +inf without obstacles, NaN for a q with
  /// a non-finite entry. q: dof() entries.
  double clearance(const double* q);
  double clearance(const Eigen::VectorXd& q) { return clearance(q.data()); }
  /// True when every capsule keeps at least `margin` [m] from every obstacle,
  /// from the ground (when enabled) and from its self-collision partners.
  /// False for a q (or margin) with a non-finite entry.
  bool config_free(const double* q, double margin);
  bool config_free(const Eigen::VectorXd& q, double margin) { return config_free(q.data(), margin); }
  /// True when config_free holds on the whole straight joint segment qa -> qb.
  bool motion_free(const double* qa, const double* qb, double margin);
  bool motion_free(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double margin) {
    return motion_free(qa.data(), qb.data(), margin);
  }
  /// The nearest pair over everything config_free checks (obstacles, ground, self).
  NearestPair nearest(const double* q);
  NearestPair nearest(const Eigen::VectorXd& q) { return nearest(q.data()); }
  /// nearest(q).text, e.g. "panda_link5 / shelf_top"; "" when nothing is near.
  std::string closest_pair(const Eigen::VectorXd& q) { return nearest(q.data()).text; }

  /// Places a movable obstacle (Obstacle::movable) at `displacement` [world
  /// <- its t = 0 pose], as the net sees it; static ones and unknown indices:
  /// ignored. Rewrites that obstacle's kernel lanes (dense mode) or refits
  /// the tree (more than dense_limit shapes): O(its shapes), no allocation.
  void set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement);

 private:
  struct Item {  // one obstacle shape (tree mode and exact fallbacks)
    Shape shape;  // world frame
    Eigen::AlignedBox3d box;
    int obstacle = 0;
    Eigen::Isometry3d start_pose = Eigen::Isometry3d::Identity();  // shape.pose at t = 0
  };
  struct SelfPair {
    int first = 0, second = 0;         // capsule indices, first < second
    int row = 0;                       // first's row in self_matrix_
    std::vector<double> reach;         // per joint: relative motion bound [m/rad]
  };
  struct Lanes;  // the obstacle lane arrays (arm_checker.cpp)

  void build_obstacle_lanes(const std::vector<Obstacle>& obstacles);
  // Writes slot k's kernel lanes (dense mode) from its item's shape and box.
  void write_slot(int k);
  double* writable(const double* column);  // a lane column of lane_storage_, writable
  void build_self_pairs(const RobotModel& model);
  void layout_lanes();
  void build_self_storage();
  void place(const double* q);  // forward kinematics into the capsule lanes
  bool finite(const double* q) const;
  Capsule capsule(int c) const;
  double exact(int c, int item) { ++stats_.exact_calls; return capsule_shape(capsule(c), items_[item].shape).distance; }
  double ground_distance(int c) const;
  // Fills matrix_ for the placed configuration (dense mode); lanes proven at
  // least `loose_above` [m] may hold that value instead of a tight bound.
  void bound_matrix(double loose_above);
  // Lower bound of capsule c's distance to the obstacles (from matrix_),
  // refined exactly below `refine_below`; +inf without obstacles. With
  // exact_min (matrix_ tight) it is the exact minimum and `item` its item.
  double capsule_obstacle_distance(int c, double refine_below, bool exact_min, int* item);
  bool obstacles_clear(double margin);
  bool self_clear(double margin);
  double self_distance(int p);  // exact
  // The certified half-width [fraction of the segment] around the placed
  // configuration; < 0 when it is not certified (too close, or colliding).
  double certified_step(double margin, const double* dq_abs);

  ArmKinematics kin_;
  CheckerOptions options_;
  Kernels kernels_;
  std::vector<std::string> link_names_, obstacle_names_;
  Poses poses_;
  CapsuleFrame frame_;
  int stride_ = 0;                    // capsule lanes (capsule count, padded)
  std::vector<int> lane_of_;          // capsule -> its lane
  int partner_start_ = 0;             // first lane of the self pairs' second members
  CapsuleLanes partner_lanes_;        // the lanes from partner_start_ (the self rows run over them)
  std::vector<double> capsule_storage_;
  CapsuleLanes capsule_lanes_;
  std::vector<double> group_bounds_;  // lo, then hi, x y z per group of kLaneBlock capsules
  std::vector<int> group_real_lanes_; // per group: its lanes [first, first + n) are capsules
  std::vector<double> inv_length2_;   // per capsule, constant (rigid links)
  std::vector<char> ground_checked_;  // per capsule
  std::vector<int> check_order_;      // capsules, distal first (they collide most)
  std::vector<int> ground_order_;     // the ground-checked ones of check_order_

  std::vector<Item> items_;
  bool dense_ = true;
  std::vector<double> lane_storage_;
  ObstacleLanes lanes_;
  std::vector<int> slot_item_;  // obstacle slot (kernel order) -> item
  std::vector<int> slot_of_item_;  // item -> its slot (dense mode)
  std::vector<std::vector<int>> items_of_;  // per obstacle: its items
  std::vector<char> movable_;   // per obstacle: Obstacle::movable
  std::vector<double> matrix_;  // bounds, slot-major: matrix_[slot * stride_ + capsule]
  AabbTree tree_;

  // self-collision: the pairs' first capsules as capsule obstacles (one row
  // each) against the capsule lanes
  std::vector<SelfPair> self_pairs_;
  std::vector<int> self_rows_;         // capsule of each row
  std::vector<double> self_storage_;
  ObstacleLanes self_lanes_;
  std::vector<double> self_matrix_;    // self_matrix_[row * partner lanes + lane - partner_start_]
  void self_bounds(double loose_above);
  double self_bound(int p) const {
    return self_matrix_[static_cast<std::size_t>(self_pairs_[p].row) * partner_lanes_.count +
                        lane_of_[self_pairs_[p].second] - partner_start_];
  }
  std::vector<std::pair<double, double>> intervals_;  // motion_free's uncovered parts (reused)
  CheckerStats stats_;
};

}  // namespace vsnet::planning
