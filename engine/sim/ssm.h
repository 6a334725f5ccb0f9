#pragma once
// Speed and separation monitoring (ISO/TS 15066:2016, clause 5.5.4): the
// separation S between the robot and each moving obstacle (each a body part
// of a person), the protective separation distance
//   S_p = S_h + S_r + S_s + C + Z_d + Z_r
// and the speed scale that keeps S >= S_p.
//
//   S_h = v_h (T_r + T_s)   the person, at ISO 13855's 1.6 m/s unless measured
//   S_r = v_r T_r           the robot's nearest point, at its speed towards
//                           the person, during the reaction time
//   S_s = v_r T_s           ... and while it brakes (a bound: the point's speed
//                           does not grow while every joint decelerates)
// T_r, the reaction time, is the net's: a camera frame is up to 1 / rate_hz
// old when it is taken into account, latency_s late, and the command follows
// one control tick later (see SsmParams::reaction_time). T_s, the stopping
// time, comes from the Panda's braking limits (panda-facts.md, FCI
// control-parameters-joint-panda.csv): a jerk-limited stop of joint i from
// dq_i takes |dq_i| / ddq_max_i + ddq_max_i / dddq_max_i (a trapezoidal
// deceleration profile, its ramps at the jerk limit), the arm the slowest joint.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/sim/proximity.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

struct SsmParams {
  double person_speed = 1.6;         // [m/s] v_h (ISO 13855, walking approach)
  double intrusion = 0.0;            // [m] C
  double sensor_uncertainty = 0.01;  // [m] Z_d
  double robot_uncertainty = 0.001;  // [m] Z_r (Panda repeatability is 0.1 mm)
  double reaction_time = 0.0;        // [s] T_r

  /// T_r of a net that sees the world through a camera of `rate_hz` frames
  /// per second and `latency_s`, and acts one control tick `dt` later.
  static double reaction_time_of(double rate_hz, double latency_s, double dt) {
    return 1.0 / rate_hz + latency_s + dt;
  }
  /// [m] S_p for a robot point moving at robot_speed [m/s] whose arm stops in stop_time [s].
  double protective_distance(double robot_speed, double stop_time) const {
    const double T = reaction_time + stop_time;
    return person_speed * T + robot_speed * reaction_time + robot_speed * stop_time + intrusion +
           sensor_uncertainty + robot_uncertainty;
  }
};

/// [s] T_s: the time the arm needs to stop from dq [rad/s] at its joints'
/// acceleration and jerk limits (0 at rest).
double stopping_time(const std::vector<JointLimits>& limits, const Eigen::VectorXd& dq);

/// The reference scale in [0, 1] for a separation `separation` [m]: 0 (stop)
/// up to S_p at rest plus `margin`, 1 from S_p at `full_speed` (the fastest
/// robot point at scale 1) plus margin, linear between; a robot whose points
/// move at most scale * full_speed then keeps S >= S_p.
double ssm_speed_scale(const SsmParams& params, double separation, double stop_time,
                       double full_speed, double margin);

/// The robot's distance to each moving obstacle (Obstacle::movable) and the
/// speed of its nearest point. Exact closed forms (capsule robot shapes),
/// GJK for any other robot shape: over every shape pair (update with the
/// obstacles' poses), or read from a ProximityQuery pass that computed them
/// already (update with its per_obstacle: the run's truth monitor).
class SeparationMonitor {
 public:
  struct Entry {
    int obstacle = -1;  // index in the world's obstacles
    double distance = 0.0;  // [m] signed, < 0 penetrating
    int link = -1;          // the nearest robot link
    Eigen::Vector3d point_robot = Eigen::Vector3d::Zero();  // [m] world
    /// [m/s] v_r: the speed of point_robot (as fixed on its link) towards
    /// the obstacle, >= 0 (ISO/TS 15066: the robot's speed in the direction
    /// of the person; moving away counts as 0)
    double robot_speed = 0.0;
  };

  SeparationMonitor(const RobotModel& model, const Eigen::Isometry3d& base,
                    const std::vector<Obstacle>& obstacles);
  /// `root_poses` of the links (forward_kinematics), dq [rad/s], and where the
  /// obstacles are (`poses[i].pose`: world <- obstacle i's t = 0 pose).
  const std::vector<Entry>& update(const Poses& root_poses, const Eigen::VectorXd& dq,
                                   const std::vector<ObstaclePose>& poses);
  /// The same from distances already computed at these poses: `nearest`
  /// per obstacle (ProximityQuery::per_obstacle of a query that tracks the
  /// movable obstacles, ClearanceMonitor's at the truth), so that the
  /// monitor computes no distance of its own.
  const std::vector<Entry>& update(const Poses& root_poses, const Eigen::VectorXd& dq,
                                   const std::vector<ProximityQuery::ObstacleNearest>& nearest);
  const std::vector<Entry>& entries() const { return entries_; }
  /// The entry nearest to the robot (distance +inf when there is none).
  const Entry& nearest() const { return nearest_; }

 private:
  void set_world(const Poses& root_poses);
  // [m/s] >= 0: the speed towards the obstacle (unit `towards`) of `point` fixed on `link`.
  double point_speed(int link, const Eigen::Vector3d& point, const Eigen::Vector3d& towards,
                     const Eigen::VectorXd& dq) const;

  const RobotModel& model_;
  Eigen::Isometry3d base_;
  const std::vector<Obstacle>& obstacles_;
  std::vector<Entry> entries_;
  Entry nearest_;
  Poses world_;  // scratch: the links in the world
};

}  // namespace vsnet
