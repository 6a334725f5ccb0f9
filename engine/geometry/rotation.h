#pragma once
// Orientation error as the guidance stages and the runner's goal check use it.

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

}  // namespace vsnet
