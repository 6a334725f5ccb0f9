// Guidance waypoint_los (the thesis's obsolete appendix-A guidance): the
// A.1.1 direction towards the next waypoint and its blend inside the circle
// of acceptance, the A.2.2 orientation targets (yaw atan2(y, x) on the rough
// path, the goal's angles on the fine path) and their Euler wrap.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"

namespace vsnet {
namespace {

using XCurve = test::LineCurve;  // 1 m along +x from the origin: waypoints every 0.02 m

class WaypointLosTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};
  XCurve curve_;

  Reference at(const Eigen::Vector3d& p, const Eigen::Quaterniond& tool = Eigen::Quaterniond::Identity(),
               const Eigen::Quaterniond& goal = Eigen::Quaterniond::Identity(),
               std::vector<std::pair<std::string, std::string>> params = {}) {
    auto guidance = registry_.create_guidance(
        "waypoint_los", registry_.make_params(PluginKind::Guidance, "waypoint_los", params));
    RobotState state;
    state.tool.translation() = p;
    state.tool.linear() = tool.toRotationMatrix();
    return test::guide(*guidance, curve_, state, goal, nullptr);
  }
};

Eigen::Quaterniond yaw(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }

TEST_F(WaypointLosTest, OutsideTheCircleOfAcceptanceHeadsForTheNextWaypoint) {
  // closest waypoint x = 0.5, the reference is the next one, x = 0.52
  const Reference r = at({0.5, 0.05, 0.0});
  EXPECT_NEAR(r.v_ref.norm(), 0.3, 1e-12) << "v_max without an obstacle near";
  EXPECT_TRUE(r.v_ref.normalized().isApprox(Eigen::Vector3d(0.02, -0.05, 0).normalized(), 1e-9));
  EXPECT_NEAR(r.s_star, 0.5, 1e-12);
  EXPECT_TRUE(r.cross_track.isApprox(Eigen::Vector3d(0, -0.05, 0)));
}

TEST_F(WaypointLosTest, InsideTheCircleTheNextSegmentBlendsInLinearly) {
  // at the waypoint's centre c2 = 1: along the segment from n + 1 to n + 2
  EXPECT_TRUE(at({0.5, 0.0, 0.0}).v_ref.normalized().isApprox(Eigen::Vector3d::UnitX(), 1e-9));
  // half the radius off: c1 = c2 = 1/2 of the two unit directions
  const Eigen::Vector3d expected = 0.5 * Eigen::Vector3d(0.02, -0.01, 0).normalized() + 0.5 * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(at({0.5, 0.01, 0.0}).v_ref.normalized().isApprox(expected.normalized(), 1e-9));
}

TEST_F(WaypointLosTest, RoughPathYawFacesAwayFromTheBaseFinePathTheGoal) {
  // rough path: Theta_d = [0, 0, atan2(y, x)], whatever the goal
  const Reference rough = at({0.5, 0.2, 0.0}, Eigen::Quaterniond::Identity(), yaw(1.0));
  EXPECT_TRUE(rough.w_ref.isApprox(Eigen::Vector3d(0, 0, std::atan2(0.2, 0.5)), 1e-9));
  // fine path (0.05 m to go < fine_distance 0.1): the goal's angles
  const Reference fine = at({0.95, 0.0, 0.0}, Eigen::Quaterniond::Identity(), yaw(0.5));
  EXPECT_TRUE(fine.w_ref.isApprox(Eigen::Vector3d(0, 0, 0.5), 1e-9));
}

TEST_F(WaypointLosTest, TheEulerDifferenceWrapsAndTurnsTheLongWayRound) {
  // bearing atan2(-0.07, -0.5) = -3.0026, tool yaw 3.0: 0.28 rad apart the
  // short way, but the raw principal-range difference (the thesis's) is
  // -6.0: w_max the long way; the default wraps it: 0.28 rad/s the short way
  const Reference raw = at({-0.5, -0.07, 0.0}, yaw(3.0), Eigen::Quaterniond::Identity(), {{"euler_difference", "raw"}});
  EXPECT_NEAR(raw.w_ref.z(), -1.0, 1e-9);
  EXPECT_NEAR(raw.w_ref.head<2>().norm(), 0.0, 1e-9);
  const Reference wrapped = at({-0.5, -0.07, 0.0}, yaw(3.0));
  EXPECT_NEAR(wrapped.w_ref.z(), std::atan2(-0.07, -0.5) - 3.0 + 2 * M_PI, 1e-9);
}

TEST_F(WaypointLosTest, ArctanYawAsPrintedIsContinuousBehindTheBase) {
  // eq. A.9 as printed, arctan(y / x): behind the base (x < 0) the target is
  // the bearing turned by pi (the tool faces the base), and crossing the
  // robot's back (y from + to -) it passes through 0 where atan2 jumps by 2 pi
  const std::vector<std::pair<std::string, std::string>> arctan = {{"yaw_target", "arctan"}};
  const Reference left = at({-0.5, 0.01, 0.0}, Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), arctan);
  const Reference right = at({-0.5, -0.01, 0.0}, Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), arctan);
  EXPECT_NEAR(left.w_ref.z(), std::atan(0.01 / -0.5), 1e-12);
  EXPECT_NEAR(right.w_ref.z(), std::atan(-0.01 / -0.5), 1e-12);
  EXPECT_LT(std::abs(left.w_ref.z() - right.w_ref.z()), 0.05);
  // the default atan2 faces away: there the two targets are 2 pi apart (capped at w_max)
  EXPECT_NEAR(at({-0.5, 0.01, 0.0}).w_ref.z(), 1.0, 1e-12);
  EXPECT_NEAR(at({-0.5, -0.01, 0.0}).w_ref.z(), -1.0, 1e-12);
  // in front of the base the two agree
  const Reference front = at({0.5, 0.2, 0.0}, Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), arctan);
  EXPECT_NEAR(front.w_ref.z(), std::atan2(0.2, 0.5), 1e-12);
  // at the sides (x = 0) it is +-pi/2 by y's sign
  EXPECT_NEAR(at({0.0, 0.3, 0.0}, Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), arctan).w_ref.z(), 1.0,
              1e-12);  // pi/2 capped at w_max 1
}

}  // namespace
}  // namespace vsnet
