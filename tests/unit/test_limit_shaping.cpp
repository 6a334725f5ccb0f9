// The shared limit shaping (engine/model/limit_shaping.h) against its own
// definitions: the hard-stop interval and its priority over the acceleration
// and jerk limits, and what smooth_interval gives when its two bounds
// conflict (after a forced stop, and after the reserve was used).
#include <cmath>

#include <gtest/gtest.h>

#include "vsnet/model/limit_shaping.h"

namespace vsnet {
namespace {

constexpr double kDt = 1e-3;  // [s]

// Panda joint 1 (panda-facts.md)
JointLimits joint1() {
  return {.lower = -2.8973, .upper = 2.8973, .velocity = 2.175, .acceleration = 15.0, .jerk = 7500.0};
}

TEST(LimitShaping, KeepInsidePositionLimitsOnlyChangesCommandsThatPassALimit) {
  const JointLimits lim = joint1();
  // inside with room: any command within the velocity limit is left as it is
  for (double command : {-2.0, -0.3, 0.0, 0.7, 2.175}) {
    EXPECT_EQ(keep_inside_position_limits(command, lim, 0.1, kDt), command);
  }
  // 0.5 mrad below the upper limit: at most 0.5 rad/s outward, any inward
  const double q = lim.upper - 5e-4;
  EXPECT_EQ(keep_inside_position_limits(1.0, lim, q, kDt), (lim.upper - q) / kDt);
  EXPECT_LE(q + keep_inside_position_limits(1.0, lim, q, kDt) * kDt, lim.upper);
  EXPECT_EQ(keep_inside_position_limits(-1.0, lim, q, kDt), -1.0);
  // exactly on a limit: nothing outward
  EXPECT_EQ(keep_inside_position_limits(0.4, lim, lim.lower + 0.0, kDt), 0.4);
  EXPECT_EQ(keep_inside_position_limits(-0.4, lim, lim.lower, kDt), 0.0);
  // past a limit (Bullet's soft limit drifts a few micro-radians): back inside
  const double past = lim.upper + 3e-6;
  EXPECT_NEAR(keep_inside_position_limits(0.0, lim, past, kDt), -3e-6 / kDt, 1e-9);
  // past by more than velocity * dt: back at the velocity limit
  EXPECT_EQ(keep_inside_position_limits(0.0, lim, lim.upper + 0.01, kDt), -lim.velocity);
  // an unbounded joint has no stop
  JointLimits free = lim;
  free.lower = -std::numeric_limits<double>::infinity();
  free.upper = std::numeric_limits<double>::infinity();
  EXPECT_EQ(keep_inside_position_limits(1.9, free, 1e6, kDt), 1.9);
}

// A joint at 1 rad/s, 0.5 mrad from its limit, cannot stop there within its
// acceleration and jerk limits: joint_box (what dls and jacobian_transpose
// shape with) would carry it past, keep_inside_position_limits stops it on
// the limit, and after that the joint stays at rest on it: the acceleration
// interval (smooth_interval's answer to the conflict the stop leaves) keeps
// the velocity continuous instead of carrying on the stop's 500 rad/s^2
// and flinging the joint back off the limit.
TEST(LimitShaping, AStopForcedByAPositionLimitStaysStopped) {
  const JointLimits lim = joint1();
  double q = lim.upper - 5e-4, prev = 1.0, prevprev = 1.0;
  int overrides = 0;
  for (int k = 0; k < 200; ++k) {
    const JointBox b = joint_box(lim, lim.upper - q, q - lim.lower, prev, prevprev, kDt, 0.95);
    const double shaped = b.box.clamp(0.5);  // the reference keeps pushing outward
    const double command = keep_inside_position_limits(shaped, lim, q, kDt);
    if (command != shaped) ++overrides;
    if (k == 0) {
      EXPECT_GT(q + shaped * kDt, lim.upper) << "the case must need the override";
      EXPECT_NEAR(command, 0.5, 1e-9);
    } else {
      // at rest on the limit, or moving off it no faster than the
      // acceleration limit allows from rest
      EXPECT_LE(std::abs(command), k * lim.acceleration * kDt + 1e-12) << "tick " << k;
    }
    EXPECT_LE(q + command * kDt, lim.upper + 1e-15) << "tick " << k;
    q += command * kDt;
    prevprev = prev;
    prev = command;
  }
  EXPECT_GE(overrides, 1);
  EXPECT_NEAR(q, lim.upper, 1e-12);
}

// The conflict's answers, each judged by the limits' definitions.
TEST(LimitShaping, SmoothIntervalWhenItsBoundsConflict) {
  const JointLimits lim{.lower = -3, .upper = 3, .velocity = 2, .acceleration = 20, .jerk = 1000};
  bool conflict = true;
  // legal history, no conflict: acceleration and jerk intervals intersected
  CommandInterval s = smooth_interval(lim, 0.5, 0.49, kDt, 1.0, conflict);
  EXPECT_FALSE(conflict);
  EXPECT_DOUBLE_EQ(s.lo, std::max(0.5 - 20 * kDt, 0.51 - 1000 * kDt * kDt));
  EXPECT_DOUBLE_EQ(s.hi, std::min(0.5 + 20 * kDt, 0.51 + 1000 * kDt * kDt));
  // the previous command used the full acceleration (the reserve); at half
  // the limits the bounds conflict, the full limits still hold together
  const double prevprev = 0.5, prev = prevprev + 20 * kDt;
  s = smooth_interval(lim, prev, prevprev, kDt, 0.5, conflict);
  EXPECT_TRUE(conflict);
  ASSERT_FALSE(s.empty());
  for (double x : {s.lo, s.hi}) {
    EXPECT_LE(std::abs(x - prev), lim.acceleration * kDt * (1 + 1e-12));
    EXPECT_LE(std::abs(x - 2 * prev + prevprev), lim.jerk * kDt * kDt * (1 + 1e-12));
  }
  // after a forced stop (1 rad/s to 0.2 rad/s in one tick): the acceleration interval
  s = smooth_interval(lim, 0.2, 1.0, kDt, 1.0, conflict);
  EXPECT_TRUE(conflict);
  EXPECT_DOUBLE_EQ(s.lo, 0.2 - 20 * kDt);
  EXPECT_DOUBLE_EQ(s.hi, 0.2 + 20 * kDt);
}

}  // namespace
}  // namespace vsnet
