// Guidance pursuit: speed profile, direction, orientation law, Reference fields.
#include <cmath>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"

namespace vsnet {
namespace {

using XCurve = test::LineCurve;  // 1 m along +x from the origin

class PursuitTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};
  XCurve curve_;

  Reference at(const Eigen::Vector3d& p, const Eigen::Quaterniond& goal = Eigen::Quaterniond::Identity(),
               std::vector<std::pair<std::string, std::string>> params = {}) {
    auto guidance = registry_.create_guidance(
        "pursuit", registry_.make_params(PluginKind::Guidance, "pursuit", params));
    RobotState state;
    state.tool.translation() = p;
    return test::guide(*guidance, curve_, state, goal, nullptr);
  }
};

TEST_F(PursuitTest, CruisesAtVmaxTowardsTheLookaheadPoint) {
  const Reference r = at({0.5, 0.0, 0.0});
  EXPECT_TRUE(r.v_ref.isApprox(Eigen::Vector3d(0.15, 0, 0)));
  EXPECT_DOUBLE_EQ(r.s_star, 0.5);
  EXPECT_DOUBLE_EQ(r.progress, 0.5);
  EXPECT_TRUE(r.cross_track.isZero());

  // off the path by 5 cm with a 5 cm lookahead: 45 degrees back towards it
  const Reference off = at({0.5, 0.05, 0.0});
  EXPECT_NEAR(off.v_ref.norm(), 0.15, 1e-12);
  EXPECT_TRUE(off.v_ref.normalized().isApprox(Eigen::Vector3d(1, -1, 0).normalized()));
  EXPECT_TRUE(off.cross_track.isApprox(Eigen::Vector3d(0, -0.05, 0)));
}

TEST_F(PursuitTest, SlowsLinearlyInsideTheApproachRadiusAndStopsAtTheEnd) {
  EXPECT_NEAR(at({0.95, 0, 0}).v_ref.x(), 0.15, 1e-12);
  EXPECT_NEAR(at({0.98, 0, 0}).v_ref.x(), 0.15 * 0.02 / 0.05, 1e-12);
  EXPECT_NEAR(at({0.999, 0, 0}).v_ref.x(), 0.15 * 0.001 / 0.05, 1e-12);
  EXPECT_EQ(at({1.0, 0, 0}).v_ref, Eigen::Vector3d::Zero());
  EXPECT_NEAR(at({0.98, 0, 0}, Eigen::Quaterniond::Identity(), {{"v_max", "0.3"}, {"approach_radius", "0.1"}})
                  .v_ref.x(),
              0.3 * 0.02 / 0.1, 1e-12);
}

TEST_F(PursuitTest, RotatesTowardsTheGoalOrientationCapped) {
  const Eigen::Quaterniond goal(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(at({0.5, 0, 0}, goal).w_ref.isApprox(Eigen::Vector3d(0, 0, 0.3)));
  EXPECT_TRUE(at({0.5, 0, 0}, goal, {{"k_w", "2"}}).w_ref.isApprox(Eigen::Vector3d(0, 0, 0.6)));
  EXPECT_TRUE(at({0.5, 0, 0}, goal, {{"k_w", "10"}, {"w_max", "0.5"}}).w_ref.isApprox(Eigen::Vector3d(0, 0, 0.5)));
  // the short way round, whatever the quaternion's sign
  const Eigen::Quaterniond big(Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitX()));
  Eigen::Quaterniond flipped = big;
  flipped.coeffs() = -flipped.coeffs();
  EXPECT_TRUE(at({0.5, 0, 0}, flipped, {{"w_max", "10"}}).w_ref.isApprox(Eigen::Vector3d(-2.5, 0, 0)));
  // world frame: the error is R_goal R_tool^T
  auto guidance = registry_.create_guidance("pursuit");
  RobotState state;
  state.tool.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Quaterniond goal2(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d expected =
      0.1 * (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(test::guide(*guidance, curve_, state, goal2, nullptr).w_ref.isApprox(expected, 1e-9));
}

}  // namespace
}  // namespace vsnet
