#include "vsnet/runner/configuration_check.h"

#include <algorithm>

#include "vsnet/runner/setup.h"

namespace vsnet {
namespace {

SimOptions kinematic_options(const Scenario& scenario) {
  SimOptions options;
  options.ground = scenario.world.ground;
  return options;
}

}  // namespace

ConfigurationCheck::ConfigurationCheck(const Scenario& scenario, const RobotModel& model,
                                       const std::vector<Obstacle>& obstacles)
    : model_(model),
      sim_(model, to_isometry(scenario.robot.base), obstacles, kinematic_options(scenario)),
      contact_monitor_(sim_),
      clearance_(model, to_isometry(scenario.robot.base), obstacles),
      moving_(scenario) {}

const std::vector<Contact>& ConfigurationCheck::contacts(const Eigen::VectorXd& q, double t) {
  for (int index : moving_.moving()) {
    const Eigen::Isometry3d pose = moving_.displacement(index, t);
    sim_.set_obstacle_pose(index, pose);
    clearance_.set_obstacle_pose(index, pose);
  }
  model_.forward_kinematics(q, poses_);
  clearance_.update(poses_);
  found_ = contact_monitor_.check_configuration(q, t);
  add_clearance_contacts(t, clearance_, found_);
  return found_;
}

bool ConfigurationCheck::with_moving_obstacle(const Contact& c) const {
  const std::vector<int>& moving = moving_.moving();
  return !c.self && std::find(moving.begin(), moving.end(), c.obstacle_index) != moving.end();
}

}  // namespace vsnet
