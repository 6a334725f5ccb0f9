// diagnose() on the ends the issue described (issue 18 item 2): a timeout
// whose position error is within tolerance hides an orientation error and a
// joint at its limit; a damper holds the arm short; each said in the clause
// and in the structured record.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vsnet/runner/diagnosis.h"

namespace {

using namespace vsnet;

std::vector<JointLimits> panda_like_limits() {
  std::vector<JointLimits> limits(7);
  for (JointLimits& l : limits) l.lower = -2.8973, l.upper = 2.8973;
  limits[3].lower = -3.0718, limits[3].upper = -0.0698;  // joint 4
  return limits;
}

// a model is needed only for the link names: one from a tiny URDF
RobotModel one_link_arm() {
  return RobotModel::parse_urdf(
      R"(<robot name="r"><link name="base"/><link name="arm"/>
         <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
           <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)",
      "r.urdf");
}

TEST(Diagnosis, OrientationOutOfToleranceWithAJointAtItsLimit) {
  const std::vector<JointLimits> limits = panda_like_limits();
  Eigen::VectorXd q(7);
  q << 0.1, -0.5, 0.2, -0.0798, 0.0, 1.5, 0.7;  // joint 4 0.01 rad below its upper limit
  RunEndState end;
  end.position_error_m = 0.00147, end.position_tolerance_m = 0.002;
  end.orientation_error_rad = 0.226, end.orientation_tolerance_rad = 0.02;
  end.q = &q;
  end.limits = &limits;
  const WhyRecord why = diagnose(end);
  EXPECT_TRUE(why.position_within);
  EXPECT_FALSE(why.orientation_within);
  EXPECT_TRUE(why.stalled);  // zero tool velocity
  EXPECT_EQ(why.joint_limit.joint, 4);
  EXPECT_EQ(why.joint_limit.side, "upper");
  EXPECT_NEAR(why.joint_limit.margin_rad, 0.01, 1e-12);
  EXPECT_TRUE(why.joint_limit.at_limit);
  EXPECT_FALSE(why.damper.present);
  EXPECT_EQ(why.summary,
            "orientation error 0.226 rad > 0.02 rad (position within, 1.47 mm); stalled; "
            "joint 4 0.0100 rad from its upper limit");
}

TEST(Diagnosis, TheNearestDamperPairByName) {
  const RobotModel model = one_link_arm();
  std::vector<Obstacle> obstacles(2);
  obstacles[0].name = "shelf";
  obstacles[1].name = "pole";
  std::vector<ProximityPair> pairs(2);
  pairs[0].link = model.link_index("arm"), pairs[0].obstacle = 1, pairs[0].distance = 0.05;
  pairs[1].link = model.link_index("arm"), pairs[1].obstacle = 0, pairs[1].distance = 0.2;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(1);
  RunEndState end;
  end.position_error_m = 0.0915, end.position_tolerance_m = 0.001;
  end.orientation_error_rad = 0.01, end.orientation_tolerance_rad = 0.02;
  end.tool_linear_velocity = Eigen::Vector3d(0.0, 0.0, 0.0123);
  end.q = &q;
  end.limits = &model.limits();
  end.pairs = &pairs;
  end.proximity_cutoff_m = 0.3;
  end.model = &model;
  end.obstacles = &obstacles;
  end.controller_status = ControlStatus::Degraded;
  end.controller_reason = "braking: the QP has no solution";
  const WhyRecord why = diagnose(end);
  ASSERT_TRUE(why.damper.present);
  EXPECT_EQ(why.damper.link, "arm");
  EXPECT_EQ(why.damper.obstacle, "pole");
  EXPECT_DOUBLE_EQ(why.damper.distance_m, 0.05);
  EXPECT_FALSE(why.stalled);
  EXPECT_FALSE(why.joint_limit.at_limit);  // 1 rad from either limit
  EXPECT_EQ(why.summary,
            "position error 91.5 mm > 1 mm (orientation within, 0.010 rad); moving at 12.3 mm/s; "
            "nearest damper pair arm / pole at 50.0 mm; controller degraded: braking: the QP has no solution");
}

// The ground's pair has the index after the last obstacle (ProximityQuery::ground_index).
TEST(Diagnosis, TheGroundPairIsNamedGround) {
  const RobotModel model = one_link_arm();
  std::vector<Obstacle> obstacles(2);
  obstacles[0].name = "shelf", obstacles[1].name = "pole";
  std::vector<ProximityPair> pairs(1);
  pairs[0].link = model.link_index("arm"), pairs[0].obstacle = 2, pairs[0].distance = 0.04;
  RunEndState end;
  end.pairs = &pairs;
  end.model = &model;
  end.obstacles = &obstacles;
  const WhyRecord why = diagnose(end);
  ASSERT_TRUE(why.damper.present);
  EXPECT_EQ(why.damper.obstacle, "ground");
}

TEST(Diagnosis, NothingMovedSaysNoErrorsOrSpeed) {
  RunEndState end;  // planning failed: no step, errors NaN
  end.position_error_m = end.orientation_error_rad = std::nan("");
  end.position_tolerance_m = 0.001, end.orientation_tolerance_rad = 0.02;
  const WhyRecord why = diagnose(end);
  EXPECT_TRUE(why.present);
  EXPECT_FALSE(why.position_within);
  EXPECT_TRUE(std::isnan(why.tool_speed_m_s));
  EXPECT_EQ(why.summary, "");
}

}  // namespace
