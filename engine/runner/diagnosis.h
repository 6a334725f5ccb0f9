#pragma once
// Why a run that did not succeed ended where it did: result.json's "why",
// the summary line's clause, results.csv's `why` column. Decided at the end
// of the run from what the engine measured (the monitors, the last tick's
// controller output and proximity pairs, the joint limits), never from
// message text.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/runner/result.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

/// What the run's end looked like, as Simulation holds it.
struct RunEndState {
  int task = 1;  // 1-based: the task the run ended in
  double position_error_m = 0.0, orientation_error_rad = 0.0;         // NaN before the first step
  double position_tolerance_m = 0.0, orientation_tolerance_rad = 0.0;  // of that task
  Eigen::Vector3d tool_linear_velocity = Eigen::Vector3d::Zero();   // [m/s] world, measured
  Eigen::Vector3d tool_angular_velocity = Eigen::Vector3d::Zero();  // [rad/s]
  const Eigen::VectorXd* q = nullptr;  // [rad] measured, null before the robot was set up
  const std::vector<JointLimits>* limits = nullptr;
  /// The pairs the controller's dampers got on the last tick (nearest
  /// first; obstacle index obstacles.size() is the ground) and the
  /// controller's cutoff; empty / 0 when it asks for none; null when no
  /// controller ran (a run that ended in planning).
  const std::vector<ProximityPair>* pairs = nullptr;
  double proximity_cutoff_m = 0.0;
  const RobotModel* model = nullptr;                // names the pairs' links
  const std::vector<Obstacle>* obstacles = nullptr;  // and their obstacles
  ControlStatus controller_status = ControlStatus::Ok;
  std::string controller_reason;                    // its reason on the last tick
  const LimitViolation* first_violation = nullptr;  // the limit monitor's first, if any
  const ContactRecord* first_contact = nullptr;     // the run's first contact, if any
};

/// [rad] A joint within this of a position limit is "at" it: about 3 deg,
/// where the controllers' joint-limit terms push hardest (qp_soft's
/// exponential term c exp(-lambda margin) is at e^-0.4 of its peak with the
/// default lambda = 8 / rad) and a braking bound (dls, qp_soft's `braking`)
/// already slows the joint at the Panda's accelerations.
inline constexpr double kAtLimitRad = 0.05;
/// A tool slower than both counts as stalled: held, not merely slow
/// ([m/s], [rad/s]; 1 mm/s and 0.01 rad/s are far below any guidance's
/// commanded speed and far above Bullet's tracking noise at rest).
inline constexpr double kStalledLinear = 1e-3, kStalledAngular = 1e-2;

/// The diagnosis of a run that ended as `end` says (present = true).
WhyRecord diagnose(const RunEndState& end);

/// The short clause: what held the robot beyond the event the status and
/// message already name ("position error 91.5 mm > 1 mm, orientation within;
/// stalled; nearest damper pair panda_link4 / pole at 37.5 mm; ...").
std::string why_clause(const WhyRecord& why);

}  // namespace vsnet
