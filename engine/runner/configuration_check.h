#pragma once
// The run's collision verdict on one configuration, without dynamics: the
// robot placed at q, every moving obstacle at its true pose at t, then the
// two monitors a run judges contacts by (Bullet's narrowphase, and the exact
// clearance: a negative distance is a contact, ContactMonitor's
// add_clearance_contacts). `vsnet check` replays a trace through it and
// `vsnet validate` judges the start and the goal configurations with it, so
// both say what a run would.

#include <vector>

#include <Eigen/Core>

#include "vsnet/model/robot_model.h"
#include "vsnet/runner/moving_world.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/sim_world.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

class ConfigurationCheck {
 public:
  /// `model` and `obstacles` (build_obstacles(scenario)) must outlive it.
  ConfigurationCheck(const Scenario& scenario, const RobotModel& model, const std::vector<Obstacle>& obstacles);
  /// The contacts of configuration q at time t [s]: one per (link, other)
  /// pair, its deepest penetration. Valid until the next call.
  const std::vector<Contact>& contacts(const Eigen::VectorXd& q, double t);
  /// The minimum clearance of the configuration last checked.
  const Clearance& clearance() const { return clearance_.minimum(); }
  /// Whether contact c is with an obstacle that moves (not the ground, not self).
  bool with_moving_obstacle(const Contact& c) const;
  /// The scenario's moving obstacles, as this check places them.
  const MovingWorld& moving() const { return moving_; }

 private:
  const RobotModel& model_;
  SimWorld sim_;
  ContactMonitor contact_monitor_;
  ClearanceMonitor clearance_;
  MovingWorld moving_;
  Poses poses_;
  std::vector<Contact> found_;
};

}  // namespace vsnet
