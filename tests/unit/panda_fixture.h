#pragma once
// The Panda fixtures shared by the tests and benchmarks (the monitors,
// SimWorld, the whole-arm checker, IK, RRT-Connect): the robot, and the ready
// configuration.
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "vsnet/model/robot_model.h"

namespace panda_fixture {

/// The Panda of assets/robots/panda.urdf.
inline vsnet::RobotModel panda() {
  return vsnet::RobotModel::load_urdf(std::string(VSNET_SOURCE_DIR) + "/assets/robots/panda.urdf");
}

/// The Panda's usual ready configuration [rad] (hand pointing down, every
/// joint well inside its limits).
inline Eigen::VectorXd ready() {
  Eigen::VectorXd q(7);
  q << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  return q;
}

}  // namespace panda_fixture
