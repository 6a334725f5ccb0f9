// Guidance los: the direction law (eq. 4.11), the speed from the distance
// field (4.3.1.3, linear and exponential), the curvature bound, the final
// approach, kappa(s) (eq. 4.13), the quaternion and Euler orientation errors,
// and an ideal kinematic tool flown along a straight and a curved relaxed
// B-spline.
#include <cmath>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/world/distance_field.h"

namespace vsnet {
namespace {

using V3 = Eigen::Vector3d;
using Raw = std::vector<std::pair<std::string, std::string>>;
constexpr double kPi = 3.14159265358979323846;

using XCurve = test::LineCurve;  // 1 m along +x from the origin

Eigen::Quaterniond rpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, V3::UnitZ()) * Eigen::AngleAxisd(pitch, V3::UnitY()) *
                            Eigen::AngleAxisd(roll, V3::UnitX()));
}

class LosTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};

  PluginInstance<Guidance> los(const Raw& params = {}) {
    return registry_.create_guidance("los", registry_.make_params(PluginKind::Guidance, "los", params));
  }
  test::BuiltTrajectory spline(const std::vector<V3>& waypoints) {
    test::BuiltTrajectory t{registry_.create_trajectory("relaxed_bspline")};
    Path path;
    path.waypoints = waypoints;
    EXPECT_EQ(t.build(path), PlanStatus::Ok);
    return t;
  }
  Reference at(const Curve& curve, const V3& p, const Raw& params = {},
               const Eigen::Quaterniond& goal = Eigen::Quaterniond::Identity(),
               const DistanceField* field = nullptr) {
    auto g = los(params);
    RobotState state;
    state.tool.translation() = p;
    return test::guide(*g, curve, state, goal, field);
  }
};

// A wall of occupied voxels at x = 0.005 m (the centres of the i = 0 layer).
DistanceField wall_field() {
  VoxelGrid grid(V3(0, 0, 0), V3(1, 0.2, 0.2), 0.01);
  for (int j = 0; j < grid.dims().y(); ++j)
    for (int k = 0; k < grid.dims().z(); ++k) grid.set_occupied(0, j, k);
  return DistanceField(std::move(grid));
}

TEST_F(LosTest, DirectionIsTheNormalisedSumOfCrossTrackAndTangent) {
  XCurve curve;
  const Reference on = at(curve, {0.5, 0, 0});
  EXPECT_TRUE(on.v_ref.isApprox(V3(0.15, 0, 0)));  // no field: v_max
  EXPECT_DOUBLE_EQ(on.s_star, 0.5);
  EXPECT_DOUBLE_EQ(on.progress, 0.5);
  EXPECT_TRUE(on.cross_track.isZero());

  // 5 cm off with c1 = 20 1/m: c1 v_e = (0, -1, 0), t = (1, 0, 0): 45 degrees back
  const Reference off = at(curve, {0.5, 0.05, 0});
  EXPECT_NEAR(off.v_ref.norm(), 0.15, 1e-12);
  EXPECT_TRUE(off.v_ref.normalized().isApprox(V3(1, -1, 0).normalized()));
  EXPECT_TRUE(off.cross_track.isApprox(V3(0, -0.05, 0)));
  const Reference weak = at(curve, {0.5, 0.05, 0}, {{"c1", "10"}});
  EXPECT_TRUE(weak.v_ref.normalized().isApprox(V3(1, -0.5, 0).normalized()));
}

TEST_F(LosTest, SpeedFromTheDistanceField) {
  XCurve curve;
  const DistanceField field = wall_field();
  // tool at voxel centres 2, 5, 12 cm from the wall's centres
  auto speed = [&](double d, const Raw& params = {}) {
    return at(curve, {0.005 + d, 0.105, 0.105}, params, Eigen::Quaterniond::Identity(), &field).v_ref.norm();
  };
  ASSERT_NEAR(field.distance(V3(0.055, 0.105, 0.105)), 0.05, 1e-12);
  EXPECT_NEAR(speed(0.05), 0.04 + 0.11 * 0.5, 1e-9);   // linear, half of d_safe
  EXPECT_NEAR(speed(0.02), 0.04 + 0.11 * 0.2, 1e-9);
  EXPECT_NEAR(speed(0.12), 0.15, 1e-12);                // beyond d_safe
  EXPECT_NEAR(speed(0.05, {{"d_safe", "0.2"}}), 0.04 + 0.11 * 0.25, 1e-9);
  // exponential: v_min + (v_max - v_min) (1 - e^{-k x}) / (1 - e^{-k}), x = d / d_safe
  const double k = 3.0, x = 0.5;
  EXPECT_NEAR(speed(0.05, {{"speed_profile", "exponential"}}),
              0.04 + 0.11 * (1 - std::exp(-k * x)) / (1 - std::exp(-k)), 1e-9);
  EXPECT_NEAR(speed(0.12, {{"speed_profile", "exponential"}}), 0.15, 1e-12);
  EXPECT_GT(speed(0.02, {{"speed_profile", "exponential"}}), speed(0.02));  // keeps speed longer
  // without a field: v_max
  EXPECT_NEAR(at(curve, {0.5, 0, 0}).v_ref.norm(), 0.15, 1e-12);

  // the profile itself, down to the obstacle
  auto g = los({{"speed_profile", "exponential"}});
  RobotState state;
  state.tool.translation() = V3(0.005, 0.105, 0.105);  // inside the wall
  EXPECT_NEAR(test::guide(*g, curve, state, Eigen::Quaterniond::Identity(), &field).v_ref.norm(), 0.04, 1e-12);
}

TEST_F(LosTest, SlowsDownOnTheFinalApproachAndStopsAtTheEnd) {
  XCurve curve;
  EXPECT_NEAR(at(curve, {0.95, 0, 0}).v_ref.x(), 0.15, 1e-12);
  EXPECT_NEAR(at(curve, {0.98, 0, 0}).v_ref.x(), 0.15 * 0.02 / 0.05, 1e-12);
  EXPECT_NEAR(at(curve, {0.999, 0, 0}).v_ref.x(), 0.15 * 0.001 / 0.05, 1e-12);
  EXPECT_EQ(at(curve, {1.0, 0, 0}).v_ref, V3::Zero());
  // past the end, it comes back rather than balancing 1/c1 beyond it
  const Reference past = at(curve, {1.01, 0.0, 0});
  EXPECT_LT(past.v_ref.x(), 0.0);
  EXPECT_NEAR(past.v_ref.norm(), 0.15 * 0.01 / 0.05, 1e-12);
  // beside the end: straight at it
  const Reference beside = at(curve, {1.0, 0.004, 0});
  EXPECT_TRUE(beside.v_ref.normalized().isApprox(V3(0, -1, 0)));
  // 5 mm before the end, half-way through the 1 cm blend: tangent and end direction mixed
  const Reference blending = at(curve, {0.995, 0.001, 0});
  const V3 to_end = V3(0.005, -0.001, 0).normalized();
  const V3 expected = (20.0 * V3(0, -0.001, 0) + (0.5 * V3::UnitX() + 0.5 * to_end).normalized()).normalized();
  EXPECT_TRUE(blending.v_ref.normalized().isApprox(expected, 1e-9));
}

TEST_F(LosTest, CurvatureAwareSpeed) {
  // a 90-degree bend of radius ~5 cm
  auto t = spline({{0, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0}, {0.3, 0.1, 0}, {0.3, 0.3, 0}});
  const Curve& c = t->curve();
  double kappa_max = 0.0, s_bend = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const double s = c.length() * i / 400.0;
    if (c.second_derivative(s).norm() > kappa_max) {
      kappa_max = c.second_derivative(s).norm();
      s_bend = s;
    }
  }
  ASSERT_GT(kappa_max, 5.0);
  const V3 p = c.position(s_bend);
  EXPECT_NEAR(at(c, p).v_ref.norm(), 0.15, 1e-9) << "off by default";
  const double bounded = at(c, p, {{"max_lateral_accel", "0.1"}}).v_ref.norm();
  EXPECT_NEAR(bounded, std::sqrt(0.1 / kappa_max), 0.02 * bounded);
  // it looks ahead: already slower before the bend
  const V3 before = c.position(s_bend - 0.04);
  EXPECT_LT(at(c, before, {{"max_lateral_accel", "0.1"}}).v_ref.norm(), 0.15);
  // and on the straight far from the bend, full speed
  EXPECT_NEAR(at(c, c.position(0.02), {{"max_lateral_accel", "0.1"}}).v_ref.norm(), 0.15, 1e-9);
}

TEST_F(LosTest, OrientationGainIsSqrtProgressOrConstant) {
  XCurve curve;
  const Eigen::Quaterniond goal(Eigen::AngleAxisd(0.3, V3::UnitZ()));
  EXPECT_TRUE(at(curve, {0.25, 0, 0}, {}, goal).w_ref.isApprox(V3(0, 0, 0.3 * std::sqrt(0.25))));
  EXPECT_TRUE(at(curve, {0.0, 0, 0}, {}, goal).w_ref.isZero()) << "kappa(0) = 0";
  EXPECT_TRUE(at(curve, {0.25, 0, 0}, {{"orientation_gain", "constant"}}, goal).w_ref.isApprox(V3(0, 0, 0.3)));
  EXPECT_TRUE(at(curve, {1.0, 0, 0}, {{"k_w", "2"}}, goal).w_ref.isApprox(V3(0, 0, 0.6)));
  EXPECT_TRUE(at(curve, {1.0, 0, 0}, {{"k_w", "10"}, {"w_max", "0.5"}}, goal).w_ref.isApprox(V3(0, 0, 0.5)));
  // world frame: the error is R_goal R_tool^T
  auto g = los({{"orientation_gain", "constant"}});
  RobotState state;
  state.tool.linear() = Eigen::AngleAxisd(0.2, V3::UnitY()).toRotationMatrix();
  const Eigen::Quaterniond goal2(Eigen::AngleAxisd(0.2, V3::UnitY()) * Eigen::AngleAxisd(0.1, V3::UnitZ()));
  const V3 expected = 0.1 * (Eigen::AngleAxisd(0.2, V3::UnitY()) * V3::UnitZ());
  EXPECT_TRUE(test::guide(*g, curve, state, goal2, nullptr).w_ref.isApprox(expected, 1e-9));
}

TEST_F(LosTest, EulerErrorJumpsByTwoPiAtTheRollWrapTheQuaternionErrorDoesNot) {
  // The goal is tool-down (roll pi, as in every pick scenario); the tool rolls
  // through it, from pi - 0.1 to pi + 0.1, where its measured roll wraps to -pi.
  XCurve curve;
  const Eigen::Quaterniond goal = rpy(kPi, 0.0, 0.0);
  auto fly_roll = [&](const std::string& error) {
    auto g = los({{"orientation_error", error}, {"orientation_gain", "constant"}, {"w_max", "100"}});
    std::vector<double> wx;
    for (int k = 0; k <= 200; ++k) {
      RobotState state;
      state.tool.translation() = V3(1.0, 0, 0);
      state.tool.linear() = rpy(kPi - 0.1 + 0.2 * k / 200.0, 0.0, 0.0).toRotationMatrix();
      wx.push_back(test::guide(*g, curve, state, goal, nullptr).w_ref.x());
    }
    return wx;
  };
  auto largest_jump = [](const std::vector<double>& w) {
    double jump = 0.0;
    for (std::size_t i = 1; i < w.size(); ++i) jump = std::max(jump, std::abs(w[i] - w[i - 1]));
    return jump;
  };
  const auto euler = fly_roll("euler");
  const auto quaternion = fly_roll("quaternion");
  EXPECT_NEAR(largest_jump(euler), 2 * kPi, 0.01) << "the thesis's Figure 5.13 discontinuity";
  EXPECT_LT(largest_jump(quaternion), 0.002) << "continuous: 0.001 rad per step";
  // both agree away from the wrap, and both shrink the error
  EXPECT_NEAR(euler.front(), 0.1, 1e-9);
  EXPECT_NEAR(quaternion.front(), 0.1, 1e-9);
  EXPECT_NEAR(quaternion.back(), -0.1, 1e-9);
  EXPECT_NEAR(euler.back(), -0.1 + 2 * kPi, 1e-9) << "drives the long way round";
}

// Flies an ideal kinematic tool: p += v_ref dt, R = exp(w_ref dt) R.
struct Flight {
  std::vector<Reference> refs;
  RobotState state;
  double max_cross_track_after = 0.0;  // [m] once converged
};
Flight fly(Guidance& g, const Curve& curve, RobotState state, const Eigen::Quaterniond& goal, double seconds,
           double settle = 2.0, double dt = 0.001) {
  Flight f;
  g.reset();
  for (int i = 0; i * dt < seconds; ++i) {
    state.t = i * dt;
    const Reference r = test::guide(g, curve, state, goal, nullptr);
    f.refs.push_back(r);
    if (state.t > settle && r.progress < 0.999)
      f.max_cross_track_after = std::max(f.max_cross_track_after, r.cross_track.norm());
    state.tool.translation() += r.v_ref * dt;
    const double angle = r.w_ref.norm() * dt;
    if (angle > 0)
      state.tool.linear() = Eigen::AngleAxisd(angle, r.w_ref.normalized()).toRotationMatrix() * state.tool.linear();
  }
  f.state = state;
  return f;
}

void expect_reached(const Flight& f, const Curve& curve, const Eigen::Quaterniond& goal) {
  const V3 end = curve.position(curve.length());
  EXPECT_LT((f.state.tool.translation() - end).norm(), 1e-3) << "within the 1 mm tolerance";
  EXPECT_LT(Eigen::Quaterniond(f.state.tool.rotation()).angularDistance(goal), 0.02);
  EXPECT_NEAR(f.refs.back().progress, 1.0, 1e-3);
  EXPECT_LT(f.refs.back().v_ref.norm(), 1e-4) << "held, not creeping";
  // no overshoot: once in the final approach the distance to the end only shrinks
  double prev = 1e9;
  bool approaching = false;
  for (const Reference& r : f.refs) {
    const double d = (curve.position(curve.length()) - (curve.position(r.s_star) - r.cross_track)).norm();
    if (d < 0.05) approaching = true;
    if (approaching) {
      ASSERT_LE(d, prev + 1e-9);
      prev = d;
    }
  }
}

TEST_F(LosTest, KinematicToolConvergesOnAStraightSplineAndReachesTheGoal) {
  auto t = spline({{0.3, 0.0, 0.5}, {0.4, -0.05, 0.45}, {0.5, -0.1, 0.4}, {0.6, -0.15, 0.35}});
  const Curve& c = t->curve();
  const Eigen::Quaterniond goal = rpy(kPi, 0.0, 0.3);
  RobotState start;
  start.tool.translation() = c.position(0.0) + V3(0.0, 0.03, 0.02);  // 3.6 cm off the start
  start.tool.linear() = rpy(kPi, 0.0, 0.0).toRotationMatrix();
  auto g = los();
  const Flight f = fly(*g, c, start, goal, 12.0, 2.0);
  // exponential convergence at the rate v_max c1 = 3 1/s: 3.6 cm -> 0.09 mm in 2 s
  EXPECT_LT(f.max_cross_track_after, 1.5e-4) << "converged onto the line within 2 s";
  expect_reached(f, c, goal);
  // the cross-track error decays monotonically from the start
  for (std::size_t i = 1; i < 800; ++i) ASSERT_LE(f.refs[i].cross_track.norm(), f.refs[i - 1].cross_track.norm() + 1e-9);
}

TEST_F(LosTest, KinematicToolConvergesOnACurvedSplineAndReachesTheGoal) {
  auto t = spline({{0.3, 0.0, 0.5}, {0.4, 0.05, 0.5}, {0.45, 0.1, 0.45}, {0.5, -0.1, 0.4},
                   {0.5, -0.2, 0.3}, {0.5, -0.2, 0.25}, {0.5, -0.2, 0.2}});
  const Curve& c = t->curve();
  const Eigen::Quaterniond goal = rpy(kPi, 0.0, -0.5);
  RobotState start;
  start.tool.translation() = c.position(0.0) + V3(-0.02, 0.0, 0.03);
  start.tool.linear() = rpy(kPi, 0.0, 0.0).toRotationMatrix();
  double kappa_max = 0.0;
  for (int i = 0; i <= 1000; ++i) kappa_max = std::max(kappa_max, c.second_derivative(c.length() * i / 1000.0).norm());
  auto g = los({{"lookahead", "0.005"}});
  const Flight f = fly(*g, c, start, goal, 15.0, 2.0);
  // An ideal point steered by eq. 4.11 settles where the cross-track term
  // balances the inward turn of the tangent a lookahead ahead:
  // c1 e = tan(kappa lookahead), e ~ kappa lookahead / c1, whatever the speed.
  const double lookahead = 0.005, c1 = 20.0;
  const double bound = std::tan(kappa_max * lookahead) / c1;
  std::printf("curved spline, L = %.3f m, max curvature %.1f 1/m: max cross-track after 2 s %.2f mm "
              "(LOS bound %.2f mm)\n",
              c.length(), kappa_max, 1e3 * f.max_cross_track_after, 1e3 * bound);
  EXPECT_LT(f.max_cross_track_after, 1.1 * bound + 1e-4);
  expect_reached(f, c, goal);
  // s* moves forward only (no branch flips)
  for (std::size_t i = 1; i < f.refs.size(); ++i) ASSERT_GE(f.refs[i].s_star, f.refs[i - 1].s_star - 1e-6);
  // without the lookahead an ideal point tracks exactly (the lookahead is for
  // a real arm that lags)
  auto no_lookahead = los();  // the default: s_ahead = s*
  EXPECT_LT(fly(*no_lookahead, c, start, goal, 15.0, 2.0).max_cross_track_after, 3e-4);
  // a lateral-acceleration bound: slower through the bends, still reaches the goal
  auto slow = los({{"max_lateral_accel", "0.05"}});
  const Flight fs = fly(*slow, c, start, goal, 25.0, 2.0);
  expect_reached(fs, c, goal);
  double max_lateral = 0.0;
  for (const Reference& r : fs.refs) {
    if (r.progress > 0.999) continue;
    max_lateral = std::max(max_lateral, r.v_ref.squaredNorm() * c.second_derivative(r.s_star).norm());
  }
  EXPECT_LT(max_lateral, 0.05 * 1.05);
  EXPECT_GT(fs.refs.size(), f.refs.size() - 1);  // same horizon-or-longer flight
}

TEST_F(LosTest, BruteForceSStarAgreesWithTheSearch) {
  auto t = spline({{0.3, 0.0, 0.5}, {0.4, 0.05, 0.5}, {0.45, 0.1, 0.45}, {0.5, -0.1, 0.4}, {0.5, -0.2, 0.3}});
  const Curve& c = t->curve();
  RobotState start;
  start.tool.translation() = c.position(0.0) + V3(0.0, 0.02, 0.0);
  auto search = los();
  auto brute = los({{"s_star", "brute_force"}, {"brute_force_step", "0.0002"}});
  const Flight f = fly(*search, c, start, Eigen::Quaterniond::Identity(), 6.0);
  // replay the same tool positions through the brute force
  brute->reset();
  double max_gap = 0.0;
  for (const Reference& r : f.refs) {
    RobotState s;
    s.tool.translation() = c.position(r.s_star) - r.cross_track;
    const Reference b = test::guide(*brute, c, s, Eigen::Quaterniond::Identity(), nullptr);
    max_gap = std::max(max_gap, std::abs(b.s_star - r.s_star));
  }
  EXPECT_LT(max_gap, 0.0002) << "within the brute force's own resolution";
}

TEST_F(LosTest, RefusesBadParameters) {
  EXPECT_ANY_THROW(los({{"v_min", "0.2"}}));
  EXPECT_THROW(registry_.make_params(PluginKind::Guidance, "los", {{"speed_profile", "cubic"}}), ParamError);
  EXPECT_THROW(registry_.make_params(PluginKind::Guidance, "los", {{"orientation_error", "rpy"}}), ParamError);
  EXPECT_THROW(registry_.make_params(PluginKind::Guidance, "los", {{"d_safe", "0"}}), ParamError);
  EXPECT_NO_THROW(los({{"v_min", "0.15"}}));
}

}  // namespace
}  // namespace vsnet
