// validate's reach check (feasibility.h) against an independent oracle: the
// tool pose of a random configuration within the joint limits (forward
// kinematics of the URDF model, not the IK's own) is reachable by
// construction and must never be refused as out of reach; a pose beyond any
// length of the arm must be.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "vsnet/model/robot_model.h"
#include "vsnet/runner/configuration_check.h"
#include "vsnet/runner/feasibility.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"

namespace {

using namespace vsnet;

// URDF roll-pitch-yaw of R (R = Rz(y) Ry(p) Rx(r)), away from pitch = +-pi/2.
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2))),
          std::atan2(R(1, 0), R(0, 0))};
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A scenario with no obstacles and no ground (only the reach and the arm's
// own self-collision pairs judge), its goal the pose (p, rpy).
Scenario scenario_with_goal(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy) {
  const std::string yaml =
      "name: reach\n"
      "robot: {initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]}\n"
      "world: {ground: false}\n"
      "task: {goal: {xyz: [" + number(p.x()) + ", " + number(p.y()) + ", " + number(p.z()) + "], rpy: [" +
      number(rpy.x()) + ", " + number(rpy.y()) + ", " + number(rpy.z()) + "]}, timeout: 5}\n";
  return parse_scenario(yaml, "reach.yaml");
}

std::string refusal(const Scenario& s) {
  try {
    check_feasible(s);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Feasibility, EveryPoseOfAConfigurationWithinTheLimitsIsWithinReach) {
  const Scenario probe = scenario_with_goal({0.5, 0.0, 0.5}, {M_PI, 0, 0});
  const RobotModel model = load_robot(probe);
  const Frame tool{model.link_index(probe.robot.tool.parent), to_isometry({probe.robot.tool.xyz, probe.robot.tool.rpy})};
  std::mt19937_64 rng(18);
  const std::vector<Obstacle> none;
  ConfigurationCheck verdict(probe, model, none);
  int checked = 0, free_configurations = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      const JointLimits& lim = model.limits()[static_cast<std::size_t>(i)];
      q[i] = std::uniform_real_distribution<double>(lim.lower + 0.01, lim.upper - 0.01)(rng);
    }
    const Eigen::Isometry3d pose = model.frame_pose(model.forward_kinematics(q), tool);
    const Eigen::Vector3d rpy = rpy_of(pose.linear());
    if (std::abs(std::abs(rpy.y()) - M_PI / 2) < 0.05) continue;  // rpy degenerate there
    ASSERT_TRUE(rpy_to_matrix(rpy).isApprox(pose.linear(), 1e-9));
    const std::string why = refusal(scenario_with_goal(pose.translation(), rpy));
    ++checked;
    EXPECT_EQ(why.find("within the arm's reach"), std::string::npos) << "q = " << q.transpose() << ": " << why;
    // a configuration free of self-contact is itself a free solution: the
    // pose must not be refused as "every solution has a contact" either
    if (verdict.contacts(q, 0.0).empty()) {
      ++free_configurations;
      EXPECT_EQ(why, "") << "q = " << q.transpose();
    }
  }
  EXPECT_GE(checked, 250);
  EXPECT_GE(free_configurations, 100);
}

TEST(Feasibility, APoseBeyondTheArmsLengthIsRefused) {
  // the shoulder (joint 2) is 0.333 m up; the arm and hand reach about
  // 0.316 + 0.384 + 0.088 + 0.107 + 0.1034 m < 1.1 m from it
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  for (int k = 0; k < 50; ++k) {
    Eigen::Vector3d direction(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d p = Eigen::Vector3d(0, 0, 0.333) + 1.1 * direction.normalized();
    const Eigen::Vector3d rpy(gauss(rng), 0.3 * gauss(rng), gauss(rng));
    const std::string why = refusal(scenario_with_goal(p, rpy));
    EXPECT_NE(why.find("task.goal: expected a tool pose within the arm's reach"), std::string::npos)
        << p.transpose() << ": " << why;
  }
}

}  // namespace
