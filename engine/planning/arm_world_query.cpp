#include "vsnet/planning/arm_world_query.h"

#include <cmath>
#include <limits>

namespace vsnet::planning {

ArmWorldQuery::ArmWorldQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                             const std::vector<Obstacle>& obstacles, const CheckerOptions& options)
    : owned_(std::make_unique<ArmChecker>(model, base, obstacles, options)), checker_(owned_.get()) {}

ArmWorldQuery::ArmWorldQuery(ArmChecker& checker) : checker_(&checker) {}

// A configuration of the wrong size is never free (and has no clearance):
// the WorldQuery promises no exception on the planner's hot path.
double ArmWorldQuery::clearance(const Eigen::VectorXd& q) const {
  return sized(q) ? checker_->clearance(q) : std::numeric_limits<double>::quiet_NaN();
}

bool ArmWorldQuery::config_free(const Eigen::VectorXd& q, double margin) const {
  return sized(q) && checker_->config_free(q, margin);
}

bool ArmWorldQuery::motion_free(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double margin) const {
  return sized(qa) && sized(qb) && checker_->motion_free(qa, qb, margin);
}

std::string ArmWorldQuery::closest_pair(const Eigen::VectorXd& q) const {
  return sized(q) ? checker_->closest_pair(q) : "";
}

}  // namespace vsnet::planning
