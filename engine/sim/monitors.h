#pragma once
// The three monitors run every tick: contacts (from Bullet's narrowphase),
// clearance (closed-form distances of the robot's capsules to every
// obstacle, ProximityQuery's) and the Panda's limit reflex (thesis 1.4.1).

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/geometry/aabb_tree.h"
#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/sim/proximity.h"
#include "vsnet/sim/sim_world.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

// ----------------------------------------------------------------- contacts

struct Contact {
  double t = 0.0;           // [s]
  std::string link;         // the robot's URDF link owning the touching shape
  std::string obstacle;     // obstacle name, "ground", or the other link (self)
  double depth = 0.0;       // [m] deepest penetration of this pair this tick, > 0
  bool self = false;        // robot-robot
  int link_index = -1;      // URDF link
  int obstacle_index = -1;  // obstacle index (ground: obstacles.size()), or the other link (self)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] world, on the robot at the deepest point
};

/// Every contact of the robot with an obstacle, the ground or itself (only
/// the listed self-collision pairs) whose Bullet contact distance is < 0,
/// one entry per (link, other) pair with its deepest point.
class ContactMonitor {
 public:
  explicit ContactMonitor(SimWorld& sim);
  /// Reads the contact manifolds of the last step (or set_configuration).
  const std::vector<Contact>& update(double t);
  /// Places the robot at q kinematically (SimWorld::set_configuration: no
  /// dynamics) and reports its contacts; for re-checking recorded
  /// trajectories. Moves the simulated robot.
  const std::vector<Contact>& check_configuration(const Eigen::VectorXd& q, double t = 0.0);
  const std::vector<Contact>& contacts() const { return contacts_; }
  /// Ticks that had at least one contact, and the first such contact.
  long long contact_ticks() const { return contact_ticks_; }
  const std::optional<Contact>& first() const { return first_; }

 private:
  void add(double t, int link, int other, bool self, int other_link, double depth,
           const Eigen::Vector3d& position);
  SimWorld& sim_;
  std::vector<Contact> contacts_;
  std::size_t count_ = 0;
  long long contact_ticks_ = 0;
  std::optional<Contact> first_;
};

// ---------------------------------------------------------------- clearance

struct Clearance {
  double distance = std::numeric_limits<double>::infinity();  // [m] signed, < 0 penetrating
  std::string link;      // URDF link
  std::string obstacle;  // obstacle name
  int link_index = -1;
  int obstacle_index = -1;
  Eigen::Vector3d point_robot = Eigen::Vector3d::Zero();     // [m] world
  Eigen::Vector3d point_obstacle = Eigen::Vector3d::Zero();  // [m] world
};

/// The minimum distance of every robot collision shape to every obstacle
/// (the ground excluded: the base stands on it), per link and overall.
/// Exact: ProximityQuery's per-link nearest (proximity.h: an AABB tree per
/// obstacle under one over the obstacles, searched branch-and-bound, each
/// shape starting from last tick's nearest shape of each obstacle).
///
/// The same evaluation can also give the dampers' link-obstacle pairs
/// (update with pairs): a run whose controller reads the pairs at the poses
/// the monitor measured (a static world) computes each distance once a tick.
class ClearanceMonitor {
 public:
  /// `ground`: the pairs of update(poses, pairs) include the ground (the
  /// clearance never does); `cutoff` [m]: theirs (ProximityQuery::set_cutoff).
  ClearanceMonitor(const RobotModel& model, const Eigen::Isometry3d& base,
                   const std::vector<Obstacle>& obstacles, bool ground = false,
                   double cutoff = ProximityQuery::kDefaultCutoff);
  /// `poses`: every link in the robot's root frame (RobotModel::forward_kinematics).
  const Clearance& update(const Poses& poses);
  /// Same, and the link-obstacle pairs within the cutoff at these poses
  /// (ProximityQuery::update), from the same distances.
  const Clearance& update(const Poses& poses, std::vector<ProximityPair>& pairs);
  /// Same, with link poses already in the world frame (SimWorld::link_poses).
  const Clearance& update_world(const Poses& world_poses);
  /// Places a movable obstacle (Obstacle::movable) at `displacement` [world
  /// <- its t = 0 pose]; the next update sees it there. Static ones: ignored.
  void set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement);
  /// Each movable obstacle's nearest robot shape from the same evaluation
  /// (ProximityQuery::track_movable): speed and separation monitoring's
  /// distances at the poses this monitor measures.
  void track_movable() { query_.track_movable(); }
  const std::vector<ProximityQuery::ObstacleNearest>& per_obstacle() const { return query_.per_obstacle(); }
  /// Exact distances the last update computed (ProximityQuery::last_evaluations).
  std::size_t last_evaluations() const { return query_.last_evaluations(); }
  /// The pairs' cutoff (ProximityQuery::set_cutoff).
  void set_cutoff(double cutoff) { query_.set_cutoff(cutoff); }
  /// False when no pair could come from anywhere (no obstacle, no ground).
  bool pairs_possible() const { return query_.active(); }
  const Clearance& minimum() const { return minimum_; }
  /// Per URDF link (index as in the model): its minimum; links without
  /// collision shapes keep an infinite distance.
  const std::vector<Clearance>& per_link() const { return per_link_; }

 private:
  // per_link_ and minimum_ from the query's per-link nearest
  const Clearance& collect();

  ProximityQuery query_;
  std::vector<std::string> obstacle_names_;
  std::vector<Clearance> per_link_;
  Clearance minimum_;
};

/// Adds to `contacts` every link whose exact clearance (the monitor's last
/// update) is negative where `contacts` has no entry for that link and
/// obstacle. Bullet rounds box and cylinder edges by their collision margin
/// (1 mm), so its narrowphase misses shallow penetrations at edges and
/// corners (seen in random scenes: 0.3-0.7 mm on panda_link7); a
/// collision-free claim must hold against the exact distances too.
void add_clearance_contacts(double t, const ClearanceMonitor& clearance, std::vector<Contact>& contacts);

// ------------------------------------------------------------------- limits

enum class LimitKind { Position = 0, Velocity = 1, Acceleration = 2, Jerk = 3 };
const char* to_string(LimitKind kind);

struct LimitViolation {
  double t = 0.0;     // [s]
  int joint = 0;      // 0-based
  LimitKind kind = LimitKind::Position;
  double value = 0.0;  // [rad], [rad/s], [rad/s^2] or [rad/s^3]
  double limit = 0.0;  // the bound it crossed, same unit
};

/// The Panda's reflex: the commanded joint velocities, their finite
/// difference acceleration and jerk over dt, and the measured positions,
/// against the joint limits. The history starts at rest (earlier commands 0).
/// A measured position past a limit counts when the previous command moved
/// that joint outward, or when it is past by more than kPositionDrift.
inline constexpr double kPositionDrift = 1e-4;  // [rad] constraint softness forgiven
class LimitMonitor {
 public:
  /// `relative_tolerance` forgives rounding in the finite differences: a
  /// value counts when |value| > limit * (1 + tolerance).
  LimitMonitor(const std::vector<JointLimits>& limits, double dt,
               double relative_tolerance = 1e-9);
  /// One tick: measured q [rad], the command about to be executed [rad/s].
  /// Returns how many (joint, kind) violations this tick had.
  int update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq_cmd);
  /// Back to rest history, counts zero.
  void reset();
  /// Violations so far, indexed by LimitKind.
  const std::array<long long, 4>& counts() const { return counts_; }
  long long total() const { return counts_[0] + counts_[1] + counts_[2] + counts_[3]; }
  const std::optional<LimitViolation>& first_violation() const { return first_; }
  /// e.g. "limit violation at t=1.234 s: joint 4 velocity 2.2 > 2.175 rad/s"; "" if none.
  std::string first_violation_text() const;
  const Eigen::VectorXd& acceleration() const { return acc_; }  // [rad/s^2] last tick
  const Eigen::VectorXd& jerk() const { return jerk_; }         // [rad/s^3] last tick

 private:
  std::vector<JointLimits> limits_;
  double dt_;
  double tolerance_;
  Eigen::VectorXd prev_cmd_, prev_acc_, acc_, jerk_;
  std::array<long long, 4> counts_{0, 0, 0, 0};
  std::optional<LimitViolation> first_;
};

}  // namespace vsnet
