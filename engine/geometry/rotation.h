#pragma once
// Orientation error as the guidance stages and the runner's goal check use it.

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace vsnet {

/// The rotation vector (axis times angle, [rad], world frame) of
/// R_goal R_tool^T, the short way round: the rotation that takes the tool's
/// orientation to the goal's. Exact near zero and near pi (atan2, not acos).
inline Eigen::Vector3d rotation_vector_error(const Eigen::Quaterniond& goal, const Eigen::Quaterniond& tool) {
  Eigen::Quaterniond q = goal.normalized() * tool.normalized().conjugate();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double sin_half = q.vec().norm();
  if (sin_half < 1e-12) return 2.0 * q.vec();  // small angle: theta u ~ 2 q_vec
  return 2.0 * std::atan2(sin_half, q.w()) * q.vec() / sin_half;
}

/// Roll, pitch, yaw [rad] of R = Rz(yaw) Ry(pitch) Rx(roll); roll and yaw in
/// (-pi, pi], pitch in [-pi/2, pi/2]: the representation whose wrap the
/// thesis's Euler error inherits (the los plugin's euler error, waypoint_los).
inline Eigen::Vector3d roll_pitch_yaw(const Eigen::Matrix3d& R) {
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

}  // namespace vsnet
