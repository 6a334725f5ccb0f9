#pragma once
// The Panda fixtures shared by the monitor and SimWorld tests and the sim
// benchmark (tests/unit/test_monitor.cpp, test_sim_world.cpp,
// tests/bench/bench_sim.cpp): the robot, and the ready configuration.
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
