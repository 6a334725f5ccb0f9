#pragma once
// The keyframed motion of an obstacle (a scenario's `motion` block): where it
// is at any time t, from keyframes {t, position, orientation}.

#include <vector>

#include <Eigen/Geometry>

namespace vsnet {

class ObstacleMotion {
 public:
  struct Key {
    double t = 0.0;                                           // [s] > 0, increasing
    Eigen::Vector3d position = Eigen::Vector3d::Zero();       // [m] world
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world <- obstacle
  };

  ObstacleMotion() = default;
  /// `start`: the pose at t = 0 (world <- obstacle frame); `keys` in strictly
  /// increasing time, each t > 0 (the scenario reader checks it).
  ObstacleMotion(const Eigen::Isometry3d& start, std::vector<Key> keys);

  /// world <- obstacle frame at t [s]: linear in position and slerped in
  /// orientation between neighbouring keys (the start is the key at 0); the
  /// start's before 0, the last key's after the last.
  Eigen::Isometry3d pose_at(double t) const;
  /// pose_at(t) * pose_at(0)^-1: what moves the obstacle's shapes, given in
  /// the world at their t = 0 pose, to where they are at t.
  Eigen::Isometry3d displacement(double t) const;
  /// [s] the last key's time (0 without keys): the obstacle rests after it.
  double end_time() const { return keys_.empty() ? 0.0 : keys_.back().t; }
  /// [m/s] linear speed bound of any point within `reach` [m] of the frame's
  /// origin over the segment containing t (for the SSM monitor: the person's
  /// measured speed).
  double point_speed(double t, double reach) const;

 private:
  Key start_;
  std::vector<Key> keys_;  // start_ first
};

}  // namespace vsnet
