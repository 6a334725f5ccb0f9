#pragma once
// The engine's WorldQuery (plugin_api.h) on the whole-arm checker
// (arm_checker.h): what planner plugins ask through the SDK.
//
// Why this back-end and not ClearanceWorldQuery (the clearance monitor's
// GJK distances): the checker gives the same exact capsule distances for
// the Panda (its shapes are capsules) about 50-100 times faster, its motion
// check is the sound certified-interval one, and config_free / motion_free
// also keep the moving links above the ground and apart from each other (the
// self-collision pairs the simulator checks), so a plan it certifies is
// free in every sense the run's contact monitor will test. clearance() and
// closest_pair() keep the WorldQuery meaning: clearance excludes the ground
// (as the clearance monitor does); closest_pair names the nearest pair of
// everything config_free checks ("panda_link5 / shelf_top",
// "panda_hand / ground", "panda_link7 / panda_link3"). In a moving world
// the checker follows the net's view of the movable obstacles
// (set_obstacle_pose), so the planners get the same back-end everywhere.

#include <memory>
#include <string>
#include <vector>

#include "vsnet/planning/arm_checker.h"
#include "vsnet/plugin/plugin_api.h"

namespace vsnet::planning {

class ArmWorldQuery final : public WorldQuery {
 public:
  /// Owns a checker of the robot at `base` (world <- root) among `obstacles`.
  ArmWorldQuery(const RobotModel& model, const Eigen::Isometry3d& base, const std::vector<Obstacle>& obstacles,
                const CheckerOptions& options = {});
  /// Answers with an existing checker (tests, benchmarks), which must outlive it.
  explicit ArmWorldQuery(ArmChecker& checker);

  double clearance(const Eigen::VectorXd& q) const override;
  bool config_free(const Eigen::VectorXd& q, double margin) const override;
  bool motion_free(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double margin) const override;
  std::string closest_pair(const Eigen::VectorXd& q) const override;

  ArmChecker& checker() const { return *checker_; }
  /// Places a movable obstacle where the net sees it (ArmChecker::set_obstacle_pose):
  /// the engine calls it for every new WorldView version of a moving world.
  void set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement) {
    checker_->set_obstacle_pose(obstacle, displacement);
  }

 private:
  bool sized(const Eigen::VectorXd& q) const { return q.size() == checker_->dof(); }

  std::unique_ptr<ArmChecker> owned_;
  ArmChecker* checker_;  // the checker's scratch buffers change on every query: one query at a time
};

}  // namespace vsnet::planning
