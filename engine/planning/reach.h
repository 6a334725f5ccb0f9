#pragma once
// Reachability of a tool pose for the whole arm: every IK solution of the
// pose (the Panda's analytic IK, q7 swept), each checked by the whole-arm
// checker at a margin and given its nearest pair (obstacles, ground, self
// pairs) and that pair's exact distance. What `vsnet reach` prints and what
// a planner needs to know before it plans: is the pose out of reach, does
// every solution collide (and with what), how much room has the best one.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/planning/arm_checker.h"
#include "vsnet/planning/panda_ik.h"

namespace vsnet::planning {

struct ReachOptions {
  IkOptions ik;                 // q7 samples, joint-limit margin
  double margin = 0.002;        // [m] a solution is free at this clearance (rrt_connect's goal_margin)
  CheckerOptions checker;       // ground, self pairs, kernel
};

struct ReachSolution {
  JointVector7 q = JointVector7::Zero();  // [rad]
  bool free = false;            // config_free at the margin
  double clearance_m = 0.0;     // [m] exact distance of the nearest pair (signed: < 0 penetrating)
  std::string nearest;          // that pair, "panda_link5 / shelf_top", "panda_hand / ground"; "" if none
};

struct ReachReport {
  double margin = 0.0;                   // [m] as checked
  std::vector<ReachSolution> solutions;  // free ones first, then by clearance, largest first
  int free_count = 0;
  bool reachable() const { return !solutions.empty(); }
  bool collision_free() const { return free_count > 0; }
  /// One line: "reachable: 24 of 96 IK solutions free at margin 0.002 m, best
  /// clearance 0.0312 m (panda_hand / box_right)", "out of reach: no IK
  /// solution within the joint limits less 0.02 rad", "every IK solution
  /// collides: the least blocked, panda_link5 / shelf_top at -0.0040 m".
  std::string verdict(const IkOptions& ik) const;
};

/// The report for `goal` (world frame) of the tool `tool` of `model` at
/// `base` among `obstacles`. Throws std::invalid_argument when the model is
/// not a Panda's chain (PandaIk says what differs).
ReachReport reach(const RobotModel& model, const Eigen::Isometry3d& base, const Frame& tool,
                  const std::vector<Obstacle>& obstacles, const Eigen::Isometry3d& goal,
                  const ReachOptions& options = {});

/// The same for one configuration (a joint goal): free at the margin, its nearest pair.
ReachSolution check_configuration(ArmChecker& checker, const JointVector7& q, double margin);

}  // namespace vsnet::planning
